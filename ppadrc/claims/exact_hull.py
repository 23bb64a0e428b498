"""Convex-combination weights with an exact certificate of non-membership (for Lemma 1)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.optimize import linprog


def _separation(Y: np.ndarray, s: np.ndarray) -> list[float] | None:
    """A direction w with w·s > max_j w·y_j, verified in exact rational arithmetic on the
    float inputs, or None."""
    k, d = Y.shape
    c0 = Y.mean(axis=0)
    sc = max(float(np.abs(Y - c0).max()), float(np.abs(s - c0).max()), 1e-300)
    Yn, sn = (Y - c0) / sc, (s - c0) / sc
    # variables (w, t): maximise w·s - t  s.t.  w·y_j - t <= 0, -1 <= w <= 1
    c = np.concatenate([-sn, [1.0]])
    A = np.hstack([Yn, -np.ones((k, 1))])
    res = linprog(c, A_ub=A, b_ub=np.zeros(k), bounds=[(-1, 1)] * d + [(None, None)])
    if res.status != 0 or -res.fun <= 0:
        return None
    w = res.x[:d]
    wf = [Fraction(float(v)) for v in w]
    ws = sum(a * Fraction(float(b)) for a, b in zip(wf, s))
    wy = max(sum(a * Fraction(float(b)) for a, b in zip(wf, y)) for y in Y)
    return [float(v) for v in w] if ws > wy else None


def convex_weights_margin(Y: np.ndarray, s: np.ndarray) -> tuple[float, list[float] | None]:
    """(τ, certificate): τ = max over convex weights a with Σ a_j y_j = s of min_j a_j (LP; > 0
    iff s is in the relative interior of conv(Y), up to LP accuracy), or -inf when no convex
    combination exists; certificate: a separating direction verified exactly, else None."""
    Y = np.asarray(Y, dtype=np.float64)
    s = np.asarray(s, dtype=np.float64)
    k, d = Y.shape
    sep = _separation(Y, s)
    if sep is not None:
        return -np.inf, sep
    c0 = Y.mean(axis=0)
    sc = max(float(np.abs(Y - c0).max()), 1e-300)
    Yn, sn = (Y - c0) / sc, (s - c0) / sc
    # variables (a, τ): maximise τ  s.t.  Yn^T a = sn, Σ a = 1, τ - a_j <= 0
    c = np.zeros(k + 1)
    c[-1] = -1.0
    A_eq = np.zeros((d + 1, k + 1))
    A_eq[:d, :k] = Yn.T
    A_eq[d, :k] = 1.0
    b_eq = np.concatenate([sn, [1.0]])
    A_ub = np.hstack([-np.eye(k), np.ones((k, 1))])
    res = linprog(
        c,
        A_ub=A_ub,
        b_ub=np.zeros(k),
        A_eq=A_eq,
        b_eq=b_eq,
        bounds=[(0, 1)] * k + [(None, 1.0 / k)],
    )
    if res.status != 0:
        return 0.0, None  # on the boundary to LP accuracy, not certified outside
    return float(res.x[-1]), None


def _exact_hyperplane(V: list[list[Fraction]]) -> tuple[list[Fraction], Fraction] | None:
    """(n, c) with n·v = c for the d affinely independent points V (exact), or None."""
    d = len(V[0])
    rows = [[V[i][k] - V[0][k] for k in range(d)] for i in range(1, d)]
    # null space of the (d-1) x d matrix by exact Gaussian elimination
    m = [r[:] for r in rows]
    piv_cols, r = [], 0
    for c in range(d):
        p = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        inv = 1 / m[r][c]
        m[r] = [v * inv for v in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r])]
        piv_cols.append(c)
        r += 1
    free = [c for c in range(d) if c not in piv_cols]
    if len(free) != 1:
        return None
    n = [Fraction(0)] * d
    n[free[0]] = Fraction(1)
    for i, c in enumerate(piv_cols):
        n[c] = -m[i][free[0]]
    return n, sum(a * b for a, b in zip(n, V[0]))


def boundary_certificate(Y: np.ndarray, s: np.ndarray) -> dict | None:
    """An exact certificate that s lies on the relative boundary of conv(Y) (so some convex
    weight a_j must be 0): a facet hyperplane n·x = c of a full-dimensional conv(Y), verified in
    rational arithmetic, with n·s = c, n·y <= c for all y, and n·y < c for some y. None if no
    such facet is found (s interior, or the hull is lower-dimensional)."""
    from scipy.spatial import ConvexHull, QhullError

    Y = np.asarray(Y, dtype=np.float64)
    k, d = Y.shape
    if k <= d:
        return None
    try:
        hull = ConvexHull(Y)
    except (QhullError, ValueError):
        return None
    Yq = [[Fraction(float(v)) for v in y] for y in Y]
    sq = [Fraction(float(v)) for v in s]
    for simplex in hull.simplices:
        hp = _exact_hyperplane([Yq[j] for j in simplex])
        if hp is None:
            continue
        n, c = hp
        if sum(a * b for a, b in zip(n, sq)) != c:
            continue
        vals = [sum(a * b for a, b in zip(n, y)) for y in Yq]
        if all(v <= c for v in vals) or all(v >= c for v in vals):
            strict = [j for j, v in enumerate(vals) if v != c]
            if strict:
                return {
                    "facet": [int(j) for j in simplex],
                    "zero_weight_points": strict,
                    "normal": [str(a) for a in n],
                }
    return None
