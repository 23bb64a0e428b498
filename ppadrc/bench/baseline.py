"""A plain LP-per-call exact centerpoint: the baseline the fast kernels are measured against.

For a set X of n points in R^d and k = ceil(n/(d+1)), the depth region D_k is the intersection
of the closed halfspaces that contain at least n - k + 1 points; for points in general position
it suffices to take the halfspaces whose boundary passes through d data points (Rousseeuw & Ruts).
The baseline enumerates all C(n, d) such hyperplanes, keeps both closed sides that hold at least
n - k + 1 points, and solves ONE scipy ``linprog`` (HiGHS) for the Chebyshev centre of their
intersection: maximize r subject to a_i . z + r <= b_i (unit normals a_i), 0 <= r <= 1.

It is deliberately simple: side counts use floating-point signs (the d defining points count
on the hyperplane), so it is meant for sets in general position (the benchmark runs it on
Gaussian sets). It makes no exactness claim: the benchmark evaluates the exact depth of every
point it returns (``halfspace_depth``) and reports any shortfall beside the timing.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.optimize import linprog

from ..errors import DegenerateInputError


def lp_centerpoint(points: np.ndarray) -> np.ndarray:
    """Chebyshev centre of D_ceil(n/(d+1)) of ``points`` (n, d), n > d, by one LP (see module
    docstring). Raises DegenerateInputError when the LP finds no point."""
    x = np.asarray(points, dtype=np.float64)
    n, d = x.shape
    k = math.ceil(n / (d + 1))
    need = n - k + 1
    rows, rhs = [], []
    for idx in itertools.combinations(range(n), d):
        base = x[idx[0]]
        if d == 1:
            a = np.array([1.0])
        else:
            diff = x[list(idx[1:])] - base
            _, sv, vt = np.linalg.svd(diff, full_matrices=True)
            if sv.size < d - 1 or sv[-1] <= 1e-12 * max(sv[0], 1e-300):
                continue  # defining points not affinely independent
            a = vt[-1]
        b = float(a @ base)
        s = x @ a - b
        on = np.zeros(n, dtype=bool)
        on[list(idx)] = True
        le = int(np.sum((s <= 0) | on))
        ge = int(np.sum((s >= 0) | on))
        if le >= need:
            rows.append(a)
            rhs.append(b)
        if ge >= need:
            rows.append(-a)
            rhs.append(-b)
    c = np.zeros(d + 1)
    c[-1] = -1.0
    bounds = [(None, None)] * d + [(0.0, 1.0)]
    if rows:
        a_ub = np.hstack([np.asarray(rows), np.ones((len(rows), 1))])
        res = linprog(c, A_ub=a_ub, b_ub=np.asarray(rhs), bounds=bounds, method="highs")
    else:
        res = linprog(c, bounds=bounds, method="highs")
    if res.status != 0 or res.x is None:
        raise DegenerateInputError(f"LP baseline found no point of D_{k}: {res.message}")
    return np.asarray(res.x[:d], dtype=np.float64)
