"""The depth-region constraint system shared by the exact centerpoint algorithms (numba).

For a finite multiset X of n points whose affine hull is R^d, the depth region
D_k = {z : depth(z; X) >= k} is the intersection, over the hyperplanes H through d affinely
independent points of X, of the closed sides of H whose opposite *open* side holds at most
k - 1 points of X (``exact`` module docstring). ``_hyperplanes`` enumerates those hyperplanes
with exact open-side counts; ``_region_depth_one`` reads the exact Tukey depth of a query off
that table: depth(z) = min over the hyperplanes H not through z of the number of points in the
open side of H that contains z. ``_region_depth_one_dd`` does the same for a query given as an
unevaluated sum c + delta of two doubles (exact: ``det_sign_sum2``), which certifies points of
depth regions thinner than the float64 grid.

All inputs must be pre-scaled together (``_scaling``: coordinates of magnitude <= 1).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._predicates import det_sign, det_sign_sum2, orient2d, orient3_filter


@njit(cache=True)
def _orient3_exact(P, i, j, l, q, A, B, perms, psigns):
    for c in range(3):
        A[0, c] = P[j, c]
        A[1, c] = P[l, c]
        A[2, c] = P[q, c]
        B[0, c] = P[i, c]
        B[1, c] = P[i, c]
        B[2, c] = P[i, c]
    return det_sign(A, B, 3, perms, psigns)


@njit(cache=True)
def _side4(P, c, q, A, B, perms, psigns):
    """Exact sign of det[P_c1 - P_c0; P_c2 - P_c0; P_c3 - P_c0; P_q - P_c0] (d = 4)."""
    for r in range(3):
        for j in range(4):
            A[r, j] = P[c[r + 1], j]
            B[r, j] = P[c[0], j]
    for j in range(4):
        A[3, j] = P[q, j]
        B[3, j] = P[c[0], j]
    return det_sign(A, B, 4, perms, psigns)


@njit(cache=True)
def _normal(P, d, c, out):
    """Float normal n, a positive multiple of the vector with n . w = det[P_c1 - P_c0; ...; w]
    (generalised cross product of the difference rows, each scaled by a power of two first so
    that tiny clusters do not underflow)."""
    if d == 2:
        out[0] = -(P[c[1], 1] - P[c[0], 1])
        out[1] = P[c[1], 0] - P[c[0], 0]
        return
    V = np.empty((d - 1, d))
    for r in range(d - 1):
        mx = 0.0
        for j in range(d):
            V[r, j] = P[c[r + 1], j] - P[c[0], j]
            mx = max(mx, abs(V[r, j]))
        if mx > 0.0:  # each row scaled by a power of two: same direction, no underflow
            ex = math.frexp(mx)[1]
            for j in range(d):
                V[r, j] = math.ldexp(V[r, j], -ex)
    if d == 3:
        out[0] = V[0, 1] * V[1, 2] - V[0, 2] * V[1, 1]
        out[1] = V[0, 2] * V[1, 0] - V[0, 0] * V[1, 2]
        out[2] = V[0, 0] * V[1, 1] - V[0, 1] * V[1, 0]
        return
    # d == 4: n_j = (-1)^(3+j) det(V without column j)
    for j in range(4):
        cols = np.empty(3, dtype=np.int64)
        t = 0
        for cc in range(4):
            if cc != j:
                cols[t] = cc
                t += 1
        a0, a1, a2 = cols[0], cols[1], cols[2]
        m = (
            V[0, a0] * (V[1, a1] * V[2, a2] - V[1, a2] * V[2, a1])
            - V[0, a1] * (V[1, a0] * V[2, a2] - V[1, a2] * V[2, a0])
            + V[0, a2] * (V[1, a0] * V[2, a1] - V[1, a1] * V[2, a0])
        )
        out[j] = -m if (3 + j) % 2 else m


@njit(cache=True, inline="always")
def _equals_one_of(P, c, d, q):
    for a in range(d):
        same = True
        for j in range(d):
            if P[c[a], j] != P[q, j]:
                same = False
                break
        if same:
            return True
    return False


@njit(cache=True)
def _subset_independent(P, d, c, A3, B3, perms3, psigns3):
    """Exact test that the d points P[c] are affinely independent (some (d-1)-minor of their
    difference matrix is non-zero); cheap rejection of duplicates first. Dependent subsets
    would otherwise send every side test to the slow exact path (all signs are zero)."""
    for a in range(d):
        for b in range(a + 1, d):
            same = True
            for j in range(d):
                if P[c[a], j] != P[c[b], j]:
                    same = False
                    break
            if same:
                return False
    if d == 2:
        return True
    for drop in range(d):
        if d == 3:
            u = 1 if drop == 0 else 0
            v = 1 if drop == 2 else 2
            if orient2d(P[c[1], u], P[c[1], v], P[c[2], u], P[c[2], v], P[c[0], u], P[c[0], v]):
                return True
        else:
            cols = np.empty(3, dtype=np.int64)
            t = 0
            for j in range(4):
                if j != drop:
                    cols[t] = j
                    t += 1
            x, y, z = cols[0], cols[1], cols[2]
            s = orient3_filter(
                P[c[1], x] - P[c[0], x],
                P[c[1], y] - P[c[0], y],
                P[c[1], z] - P[c[0], z],
                P[c[2], x] - P[c[0], x],
                P[c[2], y] - P[c[0], y],
                P[c[2], z] - P[c[0], z],
                P[c[3], x] - P[c[0], x],
                P[c[3], y] - P[c[0], y],
                P[c[3], z] - P[c[0], z],
            )
            if s == 2:
                for r in range(3):
                    for k in range(3):
                        A3[r, k] = P[c[r + 1], cols[k]]
                        B3[r, k] = P[c[0], cols[k]]
                s = det_sign(A3, B3, 3, perms3, psigns3)
            if s != 0:
                return True
    return False


@njit(cache=True)
def _hyperplanes(P, perms, psigns, perms3, psigns3):
    """All hyperplanes through d-subsets of P (n, d), d in 2..4, with exact open-side counts.

    Returns (idx (H, d), unit normals (H, d), offsets (H,), pos (H,), neg (H,)): the plane is
    {x : normal . x = offset}; pos / neg count the points strictly on the +normal / -normal side.
    Subsets whose points are affinely dependent are skipped (exact test). A normal that is 0
    (float cancellation for nearly dependent points) marks a row the LPs must skip; the counts
    are exact either way.
    ``perms3, psigns3`` are the 3 x 3 tables of ``PERMS[3]`` (used for d = 4).
    """
    n, d = P.shape
    if n < d:
        return (
            np.empty((0, d), dtype=np.int64),
            np.empty((0, d)),
            np.empty(0),
            np.empty(0, dtype=np.int64),
            np.empty(0, dtype=np.int64),
        )
    total = 1
    for t in range(d):
        total = total * (n - t) // (t + 1)
    idx = np.empty((total, d), dtype=np.int64)
    nrm = np.empty((total, d))
    off = np.empty(total)
    pos = np.empty(total, dtype=np.int64)
    neg = np.empty(total, dtype=np.int64)
    c = np.arange(d)
    A = np.zeros((d, d))
    B = np.zeros((d, d))
    nv = np.empty(d)
    A3 = np.zeros((3, 3))
    B3 = np.zeros((3, 3))
    h = 0
    while True:
        p = 0
        q_ = 0
        indep = _subset_independent(P, d, c, A3, B3, perms3, psigns3)
        for q in range(n if indep else 0):
            inside = False
            for r in range(d):
                if c[r] == q:
                    inside = True
                    break
            if inside:
                continue
            # (hot loop: no array-passing helper on the fast path, numba would refcount them)
            if d >= 3 and _equals_one_of(P, c, d, q):  # a copy of a defining point: on H
                s = 0
            elif d == 2:
                s = orient2d(P[c[1], 0], P[c[1], 1], P[q, 0], P[q, 1], P[c[0], 0], P[c[0], 1])
            elif d == 3:
                i0, i1, i2 = c[0], c[1], c[2]
                s = orient3_filter(
                    P[i1, 0] - P[i0, 0],
                    P[i1, 1] - P[i0, 1],
                    P[i1, 2] - P[i0, 2],
                    P[i2, 0] - P[i0, 0],
                    P[i2, 1] - P[i0, 1],
                    P[i2, 2] - P[i0, 2],
                    P[q, 0] - P[i0, 0],
                    P[q, 1] - P[i0, 1],
                    P[q, 2] - P[i0, 2],
                )
                if s == 2:
                    s = _orient3_exact(P, i0, i1, i2, q, A, B, perms, psigns)
            else:
                s = _side4(P, c, q, A, B, perms, psigns)
            if s > 0:
                p += 1
            elif s < 0:
                q_ += 1
        if p + q_ > 0:
            # every such hyperplane enters the table (the region depth needs all of them); a
            # float normal that vanished (nearly dependent points) is stored as 0 and such
            # rows are left out of the LPs
            _normal(P, d, c, nv)
            mx = 0.0
            for j in range(d):
                mx = max(mx, abs(nv[j]))
            nn = 0.0
            if mx > 0.0 and np.isfinite(mx):
                ex = math.frexp(mx)[1]
                for j in range(d):
                    nv[j] = math.ldexp(nv[j], -ex)
                    nn += nv[j] * nv[j]
                nn = math.sqrt(nn)
            o = 0.0
            for j in range(d):
                nrm[h, j] = nv[j] / nn if nn > 0.0 else 0.0
                o += nrm[h, j] * P[c[0], j]
                idx[h, j] = c[j]
            off[h] = o
            pos[h] = p
            neg[h] = q_
            h += 1
        i = d - 1
        while i >= 0 and c[i] == n - d + i:
            i -= 1
        if i < 0:
            break
        c[i] += 1
        for j in range(i + 1, d):
            c[j] = c[j - 1] + 1
    return idx[:h].copy(), nrm[:h].copy(), off[:h].copy(), pos[:h].copy(), neg[:h].copy()


@njit(cache=True)
def _orient3_exact_pt(P, i, j, l, z, A, B, perms, psigns):
    for c in range(3):
        A[0, c] = P[j, c]
        A[1, c] = P[l, c]
        A[2, c] = z[c]
        B[0, c] = P[i, c]
        B[1, c] = P[i, c]
        B[2, c] = P[i, c]
    return det_sign(A, B, 3, perms, psigns)


@njit(cache=True)
def _region_depth_one(P, idx, pos, neg, nh, z, A, B, perms, psigns):
    """Exact Tukey depth of z w.r.t. a full-dimensional P from its hyperplane table.

    depth(z) = min over the hyperplanes H through d affinely independent data points with z not
    on H of the number of data points in the open side of H that contains z. (z is in D_k iff it
    lies in every closed side whose opposite open side holds <= k-1 points, see the module
    docstring.) ``idx, pos, neg`` as returned by ``_hyperplanes`` (first nh rows); the side of z
    is an exact determinant sign. P and z must be pre-scaled together (max |coord| <= 1).
    """
    n, d = P.shape
    best = n
    for h in range(nh):
        i0 = idx[h, 0]
        i1 = idx[h, 1]
        if d == 2:
            s = orient2d(P[i1, 0], P[i1, 1], z[0], z[1], P[i0, 0], P[i0, 1])
        elif d == 3:
            i2 = idx[h, 2]
            s = orient3_filter(
                P[i1, 0] - P[i0, 0],
                P[i1, 1] - P[i0, 1],
                P[i1, 2] - P[i0, 2],
                P[i2, 0] - P[i0, 0],
                P[i2, 1] - P[i0, 1],
                P[i2, 2] - P[i0, 2],
                z[0] - P[i0, 0],
                z[1] - P[i0, 1],
                z[2] - P[i0, 2],
            )
            if s == 2:
                s = _orient3_exact_pt(P, i0, i1, i2, z, A, B, perms, psigns)
        else:
            for r in range(d - 1):
                for j in range(d):
                    A[r, j] = P[idx[h, r + 1], j]
                    B[r, j] = P[i0, j]
            for j in range(d):
                A[d - 1, j] = z[j]
                B[d - 1, j] = P[i0, j]
            s = det_sign(A, B, d, perms, psigns)
        if s > 0:
            if pos[h] < best:
                best = pos[h]
        elif s < 0:
            if neg[h] < best:
                best = neg[h]
    return best


@njit(cache=True)
def _region_depth(P, idx, pos, neg, Z, perms, psigns):
    """``_region_depth_one`` for each row of Z (m, d)."""
    d = P.shape[1]
    A = np.zeros((d, d))
    B = np.zeros((d, d))
    out = np.empty(Z.shape[0], dtype=np.int64)
    z = np.empty(d)
    for t in range(Z.shape[0]):
        for j in range(d):
            z[j] = Z[t, j]
        out[t] = _region_depth_one(P, idx, pos, neg, idx.shape[0], z, A, B, perms, psigns)
    return out


@njit(cache=True)
def _region_depth_one_dd(P, idx, pos, neg, nh, zc, zd, A, B, A2, B2, perms, psigns):
    """``_region_depth_one`` for the query z = zc + zd (exact sum of two 3-vectors of doubles;
    d = 3). A, B, A2, B2 are 3 x 3 scratch arrays."""
    n = P.shape[0]
    best = n
    for h in range(nh):
        i0 = idx[h, 0]
        i1 = idx[h, 1]
        i2 = idx[h, 2]
        for c in range(3):
            A[0, c] = P[i1, c]
            A[1, c] = P[i2, c]
            A[2, c] = zc[c]
            B[0, c] = P[i0, c]
            B[1, c] = P[i0, c]
            B[2, c] = P[i0, c]
            A2[0, c] = P[i1, c]
            A2[1, c] = P[i2, c]
            A2[2, c] = zd[c]
            B2[0, c] = P[i0, c]
            B2[1, c] = P[i0, c]
            B2[2, c] = 0.0
        s = det_sign_sum2(A, B, A2, B2, 3, perms, psigns)
        if s > 0:
            if pos[h] < best:
                best = pos[h]
        elif s < 0:
            if neg[h] < best:
                best = neg[h]
    return best
