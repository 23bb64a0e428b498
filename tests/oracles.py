"""Slow, independent exact oracles (Python Fractions) used only by the tests."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np


def _frac_rows(points, z):
    zf = [c if isinstance(c, Fraction) else Fraction(float(c)) for c in z]
    rows = []
    neq = 0
    for p in points:
        v = [Fraction(float(c)) - zc for c, zc in zip(p, zf)]
        if all(c == 0 for c in v):
            neq += 1
        else:
            rows.append(v)
    return rows, neq


def depth_2d_oracle(points, z) -> int:
    """Exact 2-D Tukey depth of z (floats or Fractions), any position, O(n^2): every cell (open
    arc of directions) has an endpoint u = ±perp(v_i); the cells next to it count the strict
    side plus the points collinear with v_i that rotate in (same or opposite ones)."""
    V, neq = _frac_rows(points, z)
    if not V:
        return neq
    best = len(V)
    for vi in V:
        for sgn in (1, -1):
            u = (-vi[1] * sgn, vi[0] * sgn)
            pos = 0
            same = 0
            opp = 0
            for w in V:
                t = u[0] * w[0] + u[1] * w[1]
                if t > 0:
                    pos += 1
                elif t == 0:
                    if w[0] * vi[0] + w[1] * vi[1] > 0:
                        same += 1
                    else:
                        opp += 1
            best = min(best, pos + same, pos + opp)
    return neq + best


def _det(m):
    n = len(m)
    if n == 1:
        return m[0][0]
    total = Fraction(0)
    for c in range(n):
        if m[0][c] == 0:
            continue
        minor = [row[:c] + row[c + 1 :] for row in m[1:]]
        total += (-1) ** c * m[0][c] * _det(minor)
    return total


def _normal(vecs, d):
    """Generalised cross product of d-1 vectors in R^d (exact)."""
    return [(-1) ** j * _det([v[:j] + v[j + 1 :] for v in vecs]) for j in range(d)]


def depth_general_position_oracle(points, z) -> int:
    """Exact depth assuming general position of {z} ∪ points: n_eq + min over (d-1)-subsets S of
    min(#strictly above, #strictly below) the hyperplane through z and S (references.md).

    Returns None when the input is not in general position (the formula does not apply)."""
    d = len(z)
    V, neq = _frac_rows(points, z)
    if len(V) < d - 1:
        return None
    best = len(V)
    for S in itertools.combinations(range(len(V)), d - 1):
        u = _normal([V[i] for i in S], d)
        if all(c == 0 for c in u):
            return None
        pos = neg = 0
        for k, w in enumerate(V):
            if k in S:
                continue
            t = sum(a * b for a, b in zip(u, w))
            if t > 0:
                pos += 1
            elif t < 0:
                neg += 1
            else:
                return None
        best = min(best, pos, neg)
    return neq + best


def closed_count(points, z, u) -> int:
    """#points in the closed halfspace {x: u·(x - z) >= 0} (exact)."""
    V, neq = _frac_rows(points, z)
    uf = [Fraction(float(c)) if not isinstance(c, Fraction) else c for c in u]
    return neq + sum(1 for w in V if sum(a * b for a, b in zip(uf, w)) >= 0)


def depth_random_directions_upper(points, z, rng, k=200) -> int:
    """Upper bound on the depth: min closed count over k random directions."""
    d = len(z)
    best = len(points)
    for _ in range(k):
        u = rng.normal(size=d)
        best = min(best, closed_count(points, z, u))
    return best


def as_np(x):
    return np.asarray(x, dtype=np.float64)


def _cross3(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _min_open_count_2d(V) -> int:
    """min over generic directions u of #{v in V: u.v > 0} for non-zero 2-D vectors (exact):
    the minimum of the closed counts over the directions ±perp(v_i) and their neighbours, as in
    ``depth_2d_oracle`` for the query 0."""
    if not V:
        return 0
    best = len(V)
    for vi in V:
        for sgn in (1, -1):
            u = (-vi[1] * sgn, vi[0] * sgn)
            pos = same = opp = 0
            for w in V:
                t = u[0] * w[0] + u[1] * w[1]
                if t > 0:
                    pos += 1
                elif t == 0:
                    if w[0] * vi[0] + w[1] * vi[1] > 0:
                        same += 1
                    else:
                        opp += 1
            best = min(best, pos + same, pos + opp)
    return best


def depth_3d_oracle(points, z) -> int:
    """Exact 3-D Tukey depth of z (floats or Fractions), any position (duplicates, coplanar and
    collinear subsets), O(n^4) in Fractions.

    depth = #{p = z} + min over open cells C of the arrangement of the planes v^⊥ (v = p - z) on
    the sphere of #{v : u.v > 0} (u in C): moving a closed halfspace's normal into an adjacent
    open cell never increases its count. Every open cell has a vertex w = ±(v_i x v_j) (unless all
    v are parallel); the cells around w count #{v : w.v > 0} plus, for the vectors V_0 with
    w.v = 0, the 2-D minimum over the directions in w^⊥ (coordinates in the basis v_i, w x v_i)."""
    V, neq = _frac_rows(points, z)
    if not V:
        return neq
    best = None
    for i in range(len(V)):
        for j in range(i + 1, len(V)):
            n = _cross3(V[i], V[j])
            if not any(n):
                continue
            for w in (n, [-c for c in n]):
                pos = sum(1 for v in V if _dot(w, v) > 0)
                e2 = _cross3(w, V[i])
                V0 = [(_dot(v, V[i]), _dot(v, e2)) for v in V if _dot(w, v) == 0]
                c = pos + _min_open_count_2d(V0)
                best = c if best is None else min(best, c)
    if best is None:  # all v parallel to V[0]: open cells are u.v0 > 0 or < 0
        same = sum(1 for v in V if _dot(v, V[0]) > 0)
        best = min(same, len(V) - same)
    return neq + best


def depth_oracle(points, z) -> int:
    """Exact Tukey depth in d = 1, 2, 3 (any position; floats or Fractions)."""
    d = len(z)
    if d == 1:
        zf = z[0] if isinstance(z[0], Fraction) else Fraction(float(z[0]))
        xs = [Fraction(float(p[0])) for p in points]
        return min(sum(1 for x in xs if x <= zf), sum(1 for x in xs if x >= zf))
    if d == 2:
        return depth_2d_oracle(points, z)
    if d == 3:
        return depth_3d_oracle(points, z)
    raise ValueError("depth_oracle: d <= 3")
