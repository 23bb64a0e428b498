"""Exact rational points of depth regions: the last-resort certificate of the per-set kernels.

When a depth region D_k of a received set holds no floating-point point and the double-double
certificate of the LP centre fails too (the region is a sliver of a sliver, or a single point
such as the crossing of two lines), the kernels still need a rigorous bound on the distance from
the point they return to D_k (``kernels``; the rounding-level case of the dynamics). This module
finds an exact rational point v of D_k and returns the correctly rounded double z = fl(v) with
an upper bound on |z - v|.

Method, for a full-dimensional set X of m points in R^d (d = 2, 3) given as doubles: coordinates
become integers by a common power of two (exact: every double is an integer times a power of
two). For every d-subset of affinely independent points the hyperplane through it is built with
integer coefficients and the points strictly on either side are counted exactly; D_k is the
intersection of the closed sides whose opposite open side holds <= k - 1 points (``exact``
module docstring). D_k is non-empty (centerpoint theorem) and bounded, so it has a vertex: the
intersection of d constraint hyperplanes with independent normals. Candidate vertices are the
intersections of d of the constraints nearest to a hint point (the float LP centre), then of all
constraints (up to ``MAX_SYSTEMS`` systems); each is solved exactly (Cramer's rule over the
integers) and tested exactly against every constraint. All arithmetic is exact (Python ints).
Returns None when X is not full-dimensional or no vertex was found within the budget.

The numba side (``_rational_or_box``, called by the kernels through ``objmode``) falls back to
the centre of the bounding box of the m - k + 1 points nearest the median when no vertex is
found: D_k lies in the hull of any m - k + 1 of the points, so the distance from that centre to
the box's farthest corner bounds the distance to D_k. ``two_sum_err`` and ``norm_up`` give the
rounding errors and the rounded-up norms of the double-double certificates.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
from numba import njit, objmode

MAX_SYSTEMS = 20_000  # linear systems tried before giving up (O(#constraints^d) otherwise)
_NEAREST = {2: 16, 3: 12}  # constraints nearest to the hint tried first


def _to_ints(P: np.ndarray, hint: np.ndarray) -> tuple[list[list[int]], list[Fraction], int]:
    vals = [float(v) for v in P.ravel()] + [float(v) for v in hint]
    shift = 0
    for v in vals:
        if v != 0.0:
            den = v.as_integer_ratio()[1]
            shift = max(shift, den.bit_length() - 1)
    d = P.shape[1]
    X = [[int(Fraction(float(c)) * (1 << shift)) for c in p] for p in P]
    H = [Fraction(float(c)) * (1 << shift) for c in hint[:d]]
    return X, H, shift


def _det(M: list[list[int]]) -> int:
    n = len(M)
    if n == 1:
        return M[0][0]
    if n == 2:
        return M[0][0] * M[1][1] - M[0][1] * M[1][0]
    return (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )


def _normal(X: list[list[int]], S: tuple[int, ...]) -> list[int]:
    p0 = X[S[0]]
    V = [[a - b for a, b in zip(X[i], p0)] for i in S[1:]]
    if len(p0) == 2:
        return [-V[0][1], V[0][0]]
    (ax, ay, az), (bx, by, bz) = V
    return [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx]


def constraints(X: list[list[int]], k: int) -> list[tuple[list[int], int]] | None:
    """Half-spaces n . x >= beta (integer n, beta) cutting out D_k; None if X is not
    full-dimensional."""
    m = len(X)
    d = len(X[0])
    out: dict[tuple, tuple[list[int], int]] = {}
    full = False
    for S in itertools.combinations(range(m), d):
        n = _normal(X, S)
        if not any(n):
            continue
        beta = sum(a * b for a, b in zip(n, X[S[0]]))
        pos = neg = 0
        for q in range(m):
            t = sum(a * b for a, b in zip(n, X[q])) - beta
            if t > 0:
                pos += 1
            elif t < 0:
                neg += 1
        if pos + neg == 0:
            continue
        full = True
        g = math.gcd(*n, beta)
        n = [a // g for a in n]
        beta //= g
        if neg <= k - 1:
            out[(*n, beta)] = (n, beta)
        if pos <= k - 1:
            nn = [-a for a in n]
            out[(*nn, -beta)] = (nn, -beta)
    if not full:
        return None
    return list(out.values())


def region_vertex(P: np.ndarray, k: int, hint: np.ndarray) -> list[Fraction] | None:
    """An exact vertex of D_k (coordinates as Fractions, in the units of P) nearest to ``hint``
    among the candidates tried, or None (module docstring)."""
    m, d = P.shape
    if d not in (2, 3) or m < d + 1:
        return None
    X, H, shift = _to_ints(np.asarray(P, dtype=np.float64), np.asarray(hint, dtype=np.float64))
    cons = constraints(X, k)
    if not cons:
        return None

    def dist(c):  # squared distance (units of P) from the hint to the hyperplane, rounded
        n, beta = c
        r = sum(a * h for a, h in zip(n, H)) - beta
        return float(Fraction(r) ** 2 / (sum(a * a for a in n) << (2 * shift)))

    order = sorted(range(len(cons)), key=lambda i: dist(cons[i]))
    tried: set[tuple[int, ...]] = set()
    best: tuple[Fraction, list[Fraction]] | None = None
    budget = MAX_SYSTEMS
    for pool in (order[: _NEAREST[d]], order):
        for T in itertools.combinations(pool, d):
            key = tuple(sorted(T))
            if key in tried:
                continue
            tried.add(key)
            budget -= 1
            if budget < 0:
                break
            N = [cons[i][0] for i in T]
            D0 = _det(N)
            if D0 == 0:
                continue
            b = [cons[i][1] for i in T]
            num = []
            for j in range(d):
                Mj = [row[:j] + [bb] + row[j + 1 :] for row, bb in zip(N, b)]
                num.append(_det(Mj))
            if D0 < 0:
                D0 = -D0
                num = [-v for v in num]
            # exact membership: n . (num / D0) >= beta  <=>  n . num >= beta * D0
            if all(sum(a * v for a, v in zip(n, num)) >= beta * D0 for n, beta in cons):
                v = [Fraction(x, D0 << shift) for x in num]
                dd = sum((vc - Fraction(h) / (1 << shift)) ** 2 for vc, h in zip(v, H))
                if best is None or dd < best[0]:
                    best = (dd, v)
        if best is not None or budget < 0:
            break
    return None if best is None else best[1]


def rounded_vertex(P: np.ndarray, k: int, hint: np.ndarray, z: np.ndarray) -> float:
    """z = fl(v) for the vertex v of ``region_vertex`` (written into z); returns an upper bound
    on |z - v| (Euclidean), or -1.0 when no vertex was found (z untouched)."""
    v = region_vertex(P, k, hint)
    if v is None:
        return -1.0
    d2 = Fraction(0)
    for c, vc in enumerate(v):
        z[c] = float(vc)  # correctly rounded
        d2 += (Fraction(float(z[c])) - vc) ** 2
    if d2 == 0:
        return 0.0
    # float(d2) is within a relative 2**-53 (or an absolute 2**-1074); sqrt rounds once more
    return math.sqrt(float(d2) * (1.0 + 2.0**-50) + 5e-324) * (1.0 + 2.0**-50)


# ----------------------------------------------------------------------------------------------
# numba side
# ----------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def two_sum_err(a, b):
    """(fl(a + b), exact error): a + b = s + err exactly (Knuth; error-free, underflow too)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@njit(cache=True)
def norm_up(v0, v1, v2):
    """An upper bound on sqrt(v0^2 + v1^2 + v2^2), safe from under/overflow."""
    mx = max(abs(v0), abs(v1), abs(v2))
    if mx == 0.0:
        return 0.0
    a = v0 / mx
    b = v1 / mx
    c = v2 / mx
    # the sum is >= 1 and each step errs by <= eps relatively (underflowed squares are < 2**-2000)
    return mx * math.sqrt(a * a + b * b + c * c) * (1.0 + 2.0**-48)


@njit(cache=True)
def _box_centre_bound(P, m, k, z):
    """z = centre of the bounding box of the m - k + 1 points of P (m x d, d = 2, 3) nearest the
    coordinate-wise median; returns an upper bound on the distance from z to any point of that
    box, hence to D_k (which lies in the hull of any m - k + 1 of the points)."""
    d = P.shape[1]
    med = np.empty(d)
    for c in range(d):
        med[c] = np.median(P[:m, c])
    dist = np.empty(m)
    for q in range(m):
        dq = 0.0
        for c in range(d):
            dq = max(dq, abs(P[q, c] - med[c]))
        dist[q] = dq
    order = np.argsort(dist)
    w = np.zeros(3)
    for c in range(d):
        lo = P[order[0], c]
        hi = lo
        for q in range(m - k + 1):
            lo = min(lo, P[order[q], c])
            hi = max(hi, P[order[q], c])
        z[c] = 0.5 * (lo + hi)
        # each subtraction errs by <= eps relatively (exact if subnormal)
        w[c] = max(z[c] - lo, hi - z[c]) * (1.0 + 2.0**-52)
    return norm_up(w[0], w[1], w[2])


@njit(cache=True)
def _rational_or_box(P, m, k, hint, z):
    """Last resorts of the rounding-level case (d = 2, 3; P scaled): the correctly rounded exact
    rational vertex of D_k nearest the hint (``_certify``, Python ints through objmode) with the
    exact distance rounded up, else ``_box_centre_bound`` (3-D) / the box of the nearest m - k + 1
    points (2-D). Writes the point into z; returns the distance bound."""
    d = P.shape[1]
    h = np.empty(d)
    med = np.empty(d)
    for c in range(d):
        med[c] = np.median(P[:m, c])
        h[c] = hint[c] if np.isfinite(hint[c]) else med[c]
    Pm = P[:m].copy()
    zq = np.empty(d)
    with objmode(b="float64"):
        b = rounded_vertex(Pm, k, h, zq)
    if b >= 0.0:
        z[:d] = zq
        return b
    return _box_centre_bound(P, m, k, z)
