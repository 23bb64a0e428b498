"""Exact halfspace (Tukey) depth.

depth(z; X) = min over closed halfspaces H with z on the boundary of |H ∩ X| (points equal to z
count, multiplicities count). Returned as an integer count, not a fraction.

Algorithms (all exact for float64 input: every orientation decision is an exact determinant sign,
see ``_predicates``):

* d = 1: min(#{x <= z}, #{x >= z}).
* d = 2: angular sweep, O(n log n) per query (Rousseeuw & Ruts, AS 307): sort the directions
  p - z by a float pseudo-angle, verify the order with exact comparisons in O(n) (exact merge
  sort when the verification fails), then a two-pointer sweep for the fullest half-open half-circle.
* d >= 3: recursion over great spheres. With F(V) = min over generic directions u of
  #{v in V: u·v > 0} (V the non-zero vectors p - z), every cell of the arrangement {v^⊥} has a
  facet on some v_k^⊥, so F(V) = min_k [min(#same_k, #opposite_k) + F(proj_k(V \\ V_k))], where
  V_k are the vectors parallel to v_k and proj_k projects onto v_k^⊥. Projections are never
  formed: all predicates are determinants with the fixed vectors as leading rows. depth =
  #{p = z} + F(V). Cost O(n^{d-1} log n) per query.

Points and queries are rescaled together by a power of two (exact, ``_scaling.scale_exact``) so
that every coordinate has magnitude < 1; the predicates are exact for any such input, tiny and
subnormal coordinates included. Input whose magnitudes span too far for an exact scaling (about
2**1021) raises ``DegenerateInputError``.
"""

from __future__ import annotations

import itertools

import numpy as np
from numba import njit

from .._validate import as_points
from ..errors import ParameterError
from ._predicates import PERMS, det_sign, orient2d
from ._scaling import SCALE_FAILED, pow2_exponent_with, scale_exact, scale_rows


def _prepare(points, queries) -> tuple[np.ndarray, np.ndarray]:
    pts = as_points(points, "points")
    d = pts.shape[1]
    q = np.asarray(queries, dtype=np.float64)
    if q.ndim == 1:
        q = q[None, :]
    q = as_points(q, "queries", dim=d)
    (P, Q), _ = scale_exact(pts, q, name="points")
    return P, Q


# ----------------------------------------------------------------------------------------------
# d = 2
# ----------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _half2(dx, dy):
    return 0 if (dy > 0.0 or (dy == 0.0 and dx > 0.0)) else 1


@njit(cache=True, inline="always")
def _pseudo_angle(dx, dy):
    """A cheap increasing function of the angle of (dx, dy) in [0, 2π), with values in [0, 4)
    ("diamond angle"). Only used to pre-sort; the order is then verified exactly."""
    if dy >= 0.0:
        if dx >= 0.0:
            return dy / (dx + dy)
        return 1.0 - dx / (dy - dx)
    if dx < 0.0:
        return 2.0 - dy / (-dx - dy)
    return 3.0 + dx / (dx - dy)


@njit(cache=True)
def _cmp2(i, j, px, py, zx, zy, half):
    hi = half[i]
    hj = half[j]
    if hi != hj:
        return -1 if hi < hj else 1
    o = orient2d(px[i], py[i], px[j], py[j], zx, zy)
    return -o


@njit(cache=True)
def _merge_sort2(idx, m, px, py, zx, zy, half):
    buf = np.empty(m, dtype=np.int64)
    width = 1
    src = idx
    dst = buf
    while width < m:
        lo = 0
        while lo < m:
            mid = min(lo + width, m)
            hi = min(lo + 2 * width, m)
            a = lo
            b = mid
            k = lo
            while a < mid and b < hi:
                if _cmp2(src[b], src[a], px, py, zx, zy, half) < 0:
                    dst[k] = src[b]
                    b += 1
                else:
                    dst[k] = src[a]
                    a += 1
                k += 1
            while a < mid:
                dst[k] = src[a]
                a += 1
                k += 1
            while b < hi:
                dst[k] = src[b]
                b += 1
                k += 1
            lo += 2 * width
        src, dst = dst, src
        width *= 2
    if src is not idx:
        idx[:m] = src[:m]


@njit(cache=True)
def _merge_sort_keys(key, idx, m):
    """Sort key[:m] ascending in place, carrying idx[:m] (bottom-up merge sort; numba's
    argsort is several times slower at n ~ 1000)."""
    kb = np.empty(m)
    ib = np.empty(m, dtype=np.int64)
    src_k, src_i, dst_k, dst_i = key, idx, kb, ib
    width = 1
    while width < m:
        lo = 0
        while lo < m:
            mid = min(lo + width, m)
            hi = min(lo + 2 * width, m)
            a = lo
            b = mid
            k = lo
            while a < mid and b < hi:
                if src_k[b] < src_k[a]:
                    dst_k[k] = src_k[b]
                    dst_i[k] = src_i[b]
                    b += 1
                else:
                    dst_k[k] = src_k[a]
                    dst_i[k] = src_i[a]
                    a += 1
                k += 1
            while a < mid:
                dst_k[k] = src_k[a]
                dst_i[k] = src_i[a]
                a += 1
                k += 1
            while b < hi:
                dst_k[k] = src_k[b]
                dst_i[k] = src_i[b]
                b += 1
                k += 1
            lo += 2 * width
        src_k, dst_k = dst_k, src_k
        src_i, dst_i = dst_i, src_i
        width *= 2
    if src_k is not key:
        key[:m] = src_k[:m]
        idx[:m] = src_i[:m]


@njit(cache=True)
def _depth2d_one(px, py, zx, zy, idx, ang, half):
    n = px.shape[0]
    m = 0
    neq = 0
    for i in range(n):
        dx = px[i] - zx
        dy = py[i] - zy
        if dx == 0.0 and dy == 0.0:
            neq += 1
            continue
        half[i] = _half2(dx, dy)
        a = _pseudo_angle(dx, dy)
        idx[m] = i
        ang[m] = a
        m += 1
    if m == 0:
        return neq
    sidx = idx  # sort idx[:m] in place by float angle (insertion sort: m is small here)
    if m <= 32:
        for a in range(1, m):
            va = ang[a]
            ia = idx[a]
            b = a - 1
            while b >= 0 and ang[b] > va:
                ang[b + 1] = ang[b]
                idx[b + 1] = idx[b]
                b -= 1
            ang[b + 1] = va
            idx[b + 1] = ia
    else:
        _merge_sort_keys(ang, idx, m)
    ok = True
    for k in range(m - 1):
        if _cmp2(sidx[k], sidx[k + 1], px, py, zx, zy, half) > 0:
            ok = False
            break
    if not ok:
        _merge_sort2(sidx, m, px, py, zx, zy, half)
    # groups of equal direction
    rep = np.empty(m, dtype=np.int64)
    pre = np.zeros(2 * m + 1, dtype=np.int64)
    g = 0
    size = 0
    for k in range(m):
        if k > 0 and _cmp2(sidx[k - 1], sidx[k], px, py, zx, zy, half) != 0:
            pre[g + 1] = size
            g += 1
            size = 0
        if size == 0:
            rep[g] = sidx[k]
        size += 1
    pre[g + 1] = size
    ng = g + 1
    for k in range(ng):
        pre[k + 1] += pre[k]
    for k in range(ng):
        pre[ng + k + 1] = pre[ng + k] + (pre[k + 1] - pre[k])
    best = 0
    b = 0
    for a in range(ng):
        if b < a + 1:
            b = a + 1
        ra = rep[a]
        while b < a + ng:
            rb = rep[b % ng]
            if orient2d(px[ra], py[ra], px[rb], py[rb], zx, zy) > 0:
                b += 1
            else:
                break
        w = pre[b] - pre[a]
        if w > best:
            best = w
    return neq + (m - best)


@njit(cache=True)
def _depth2d(P, Q):
    n = P.shape[0]
    px = np.ascontiguousarray(P[:, 0])
    py = np.ascontiguousarray(P[:, 1])
    out = np.empty(Q.shape[0], dtype=np.int64)
    idx = np.empty(n, dtype=np.int64)
    ang = np.empty(n)
    half = np.empty(n, dtype=np.int64)
    for q in range(Q.shape[0]):
        out[q] = _depth2d_one(px, py, Q[q, 0], Q[q, 1], idx, ang, half)
    return out


# ----------------------------------------------------------------------------------------------
# d >= 3: recursion over great spheres, predicates as d x d determinants with fixed leading rows
# ----------------------------------------------------------------------------------------------


@njit(cache=True)
def _set_data_row(A, B, r, P, i, z):
    A[r, :] = P[i]
    B[r, :] = z


@njit(cache=True)
def _set_unit_row(A, B, r, j):
    A[r, :] = 0.0
    A[r, j] = 1.0
    B[r, :] = 0.0


@njit(cache=True)
def _sweep_level(A, B, s, P, z, C, nc, perms, psigns):
    """F over the 2-D plane span(S)^⊥ (S = the first s rows of A - B, s = d - 2)."""
    d = P.shape[1]
    if nc == 0:
        return 0
    r0 = C[0]
    # auxiliary unit vector e_j with det[S, v_r0, e_j] != 0
    jref = -1
    sref = 0
    for j in range(d):
        _set_data_row(A, B, s, P, r0, z)
        _set_unit_row(A, B, s + 1, j)
        sg = det_sign(A, B, d, perms, psigns)
        if sg != 0:
            jref = j
            sref = sg
            break
    half = np.empty(nc, dtype=np.int64)
    for k in range(nc):
        i = C[k]
        _set_data_row(A, B, s, P, r0, z)
        _set_data_row(A, B, s + 1, P, i, z)
        c = det_sign(A, B, d, perms, psigns)
        if c > 0:
            half[k] = 0
        elif c < 0:
            half[k] = 1
        else:
            _set_data_row(A, B, s, P, i, z)
            _set_unit_row(A, B, s + 1, jref)
            half[k] = 0 if det_sign(A, B, d, perms, psigns) == sref else 1
    # exact merge sort of positions 0..nc-1
    order = np.arange(nc)
    buf = np.empty(nc, dtype=np.int64)
    width = 1
    while width < nc:
        lo = 0
        while lo < nc:
            mid = min(lo + width, nc)
            hi = min(lo + 2 * width, nc)
            a = lo
            b = mid
            k = lo
            while a < mid and b < hi:
                pa = order[a]
                pb = order[b]
                if half[pb] != half[pa]:
                    take_b = half[pb] < half[pa]
                else:
                    _set_data_row(A, B, s, P, C[pb], z)
                    _set_data_row(A, B, s + 1, P, C[pa], z)
                    take_b = det_sign(A, B, d, perms, psigns) > 0
                if take_b:
                    buf[k] = pb
                    b += 1
                else:
                    buf[k] = pa
                    a += 1
                k += 1
            while a < mid:
                buf[k] = order[a]
                a += 1
                k += 1
            while b < hi:
                buf[k] = order[b]
                b += 1
                k += 1
            lo += 2 * width
        order[:] = buf[:]
        width *= 2
    rep = np.empty(nc, dtype=np.int64)
    pre = np.zeros(2 * nc + 1, dtype=np.int64)
    g = 0
    size = 0
    for k in range(nc):
        if k > 0:
            pa = order[k - 1]
            pb = order[k]
            same = half[pa] == half[pb]
            if same:
                _set_data_row(A, B, s, P, C[pa], z)
                _set_data_row(A, B, s + 1, P, C[pb], z)
                same = det_sign(A, B, d, perms, psigns) == 0
            if not same:
                pre[g + 1] = size
                g += 1
                size = 0
        if size == 0:
            rep[g] = C[order[k]]
        size += 1
    pre[g + 1] = size
    ng = g + 1
    for k in range(ng):
        pre[k + 1] += pre[k]
    for k in range(ng):
        pre[ng + k + 1] = pre[ng + k] + (pre[k + 1] - pre[k])
    best = 0
    b = 0
    for a in range(ng):
        if b < a + 1:
            b = a + 1
        while b < a + ng:
            _set_data_row(A, B, s, P, rep[a], z)
            _set_data_row(A, B, s + 1, P, rep[b % ng], z)
            if det_sign(A, B, d, perms, psigns) > 0:
                b += 1
            else:
                break
        w = pre[b] - pre[a]
        if w > best:
            best = w
    return nc - best


@njit(cache=True)
def _split_parallel(A, B, s, P, z, C, nc, k, combos_full, combos_dir, perms, psigns, inP, same):
    """Mark C-positions in span(S ∪ {v_k}) (inP) and whether they point like v_k (same)."""
    d = P.shape[1]
    kk = C[k]
    # reference E' (d - s - 1 unit vectors) with det[S, v_k, E'] != 0
    eref = -1
    sref = 0
    for e in range(combos_dir.shape[0]):
        _set_data_row(A, B, s, P, kk, z)
        for t in range(combos_dir.shape[1]):
            _set_unit_row(A, B, s + 1 + t, combos_dir[e, t])
        sg = det_sign(A, B, d, perms, psigns)
        if sg != 0:
            eref = e
            sref = sg
            break
    for q in range(nc):
        i = C[q]
        par = True
        for e in range(combos_full.shape[0]):
            _set_data_row(A, B, s, P, kk, z)
            _set_data_row(A, B, s + 1, P, i, z)
            for t in range(combos_full.shape[1]):
                _set_unit_row(A, B, s + 2 + t, combos_full[e, t])
            if det_sign(A, B, d, perms, psigns) != 0:
                par = False
                break
        inP[q] = par
        if par:
            _set_data_row(A, B, s, P, i, z)
            for t in range(combos_dir.shape[1]):
                _set_unit_row(A, B, s + 1 + t, combos_dir[eref, t])
            same[q] = det_sign(A, B, d, perms, psigns) == sref
        else:
            same[q] = False


@njit(cache=True)
def _level3(A, B, s, P, z, C, nc, cf, cd, perms, psigns):
    """F over a 3-D subspace span(S)^⊥ (s = d - 3)."""
    if nc == 0:
        return 0
    best = nc
    inP = np.empty(nc, dtype=np.bool_)
    same = np.empty(nc, dtype=np.bool_)
    done = np.zeros(nc, dtype=np.bool_)
    sub = np.empty(nc, dtype=np.int64)
    SA = A[:s].copy()
    SB = B[:s].copy()
    for k in range(nc):
        if done[k]:
            continue
        _split_parallel(A, B, s, P, z, C, nc, k, cf, cd, perms, psigns, inP, same)
        nsame = 0
        npar = 0
        ns = 0
        for q in range(nc):
            if inP[q]:
                npar += 1
                if same[q]:
                    nsame += 1
                    done[q] = True
            else:
                sub[ns] = C[q]
                ns += 1
        _set_data_row(A, B, s, P, C[k], z)
        v = min(nsame, npar - nsame) + _sweep_level(A, B, s + 1, P, z, sub, ns, perms, psigns)
        A[:s] = SA
        B[:s] = SB
        if v < best:
            best = v
    return best


@njit(cache=True)
def _level4(A, B, P, z, C, nc, cf4, cd4, cf3, cd3, perms, psigns):
    """F over R^4 (s = 0)."""
    if nc == 0:
        return 0
    best = nc
    inP = np.empty(nc, dtype=np.bool_)
    same = np.empty(nc, dtype=np.bool_)
    done = np.zeros(nc, dtype=np.bool_)
    sub = np.empty(nc, dtype=np.int64)
    for k in range(nc):
        if done[k]:
            continue
        _split_parallel(A, B, 0, P, z, C, nc, k, cf4, cd4, perms, psigns, inP, same)
        nsame = 0
        npar = 0
        ns = 0
        for q in range(nc):
            if inP[q]:
                npar += 1
                if same[q]:
                    nsame += 1
                    done[q] = True
            else:
                sub[ns] = C[q]
                ns += 1
        _set_data_row(A, B, 0, P, C[k], z)
        v = min(nsame, npar - nsame) + _level3(
            A, B, 1, P, z, sub[:ns].copy(), ns, cf3, cd3, perms, psigns
        )
        if v < best:
            best = v
    return best


@njit(cache=True)
def _depth_nd(P, Q, cf_top, cd_top, cf_3, cd_3, perms, psigns):
    n, d = P.shape
    out = np.empty(Q.shape[0], dtype=np.int64)
    A = np.zeros((d, d))
    B = np.zeros((d, d))
    C = np.empty(n, dtype=np.int64)
    for q in range(Q.shape[0]):
        z = Q[q].copy()
        nc = 0
        neq = 0
        for i in range(n):
            eq = True
            for c in range(d):
                if P[i, c] != z[c]:
                    eq = False
                    break
            if eq:
                neq += 1
            else:
                C[nc] = i
                nc += 1
        if d == 3:
            f = _level3(A, B, 0, P, z, C[:nc].copy(), nc, cf_top, cd_top, perms, psigns)
        else:
            f = _level4(A, B, P, z, C[:nc].copy(), nc, cf_top, cd_top, cf_3, cd_3, perms, psigns)
        out[q] = neq + f
    return out


def _combos(d: int, k: int) -> np.ndarray:
    c = list(itertools.combinations(range(d), k))
    if not c or k == 0:
        return np.zeros((1, 0), dtype=np.int64)
    return np.array(c, dtype=np.int64)


def halfspace_depth(points, queries) -> np.ndarray:
    """Exact Tukey depth of each query w.r.t. ``points``, as integer counts.

    points: (n, d) array (the paper's point set, e.g. the received states of N_i^in(t)).
    queries: (m, d) or (d,) array. Returns an int64 array of shape (m,).
    Closed halfspaces; points equal to a query count; multiplicities count. Supports d <= 4.
    """
    P, Q = _prepare(points, queries)
    d = P.shape[1]
    if d == 1:
        x = P[:, 0]
        return np.array(
            [min(int(np.sum(x <= z)), int(np.sum(x >= z))) for z in Q[:, 0]], dtype=np.int64
        )
    if d == 2:
        return _depth2d(P, Q)
    if d > 4:
        raise ParameterError("points", f"exact depth is implemented for d <= 4; got d={d}")
    perms, psigns = PERMS[d]
    if d == 3:
        return _depth_nd(
            P, Q, _combos(3, 1), _combos(3, 2), _combos(3, 1), _combos(3, 2), perms, psigns
        )
    # d == 4: top level s=0 -> E sizes: full d-s-2 = 2, dir d-s-1 = 3; level3 at s=1: 1 and 2
    return _depth_nd(
        P, Q, _combos(4, 2), _combos(4, 3), _combos(4, 1), _combos(4, 2), perms, psigns
    )


# numba-callable exact depth of one query for d = 3 (used by batched 3-D centerpoint kernels)
_CF3 = _combos(3, 1)
_CD3 = _combos(3, 2)
_PERMS3, _PSIGNS3 = PERMS[3]


@njit(cache=True)
def depth3d_one(P, z, cf, cd, perms, psigns):
    """Exact Tukey depth of z (3,) w.r.t. P (m, 3) inside numba code.

    Pass ``cf=_CF3, cd=_CD3, perms=_PERMS3, psigns=_PSIGNS3`` (module constants, copied). Input
    must be pre-scaled together (``_scaling``: every coordinate of magnitude <= 1); use
    ``depth3d_raw`` for raw coordinates.
    """
    Q = np.empty((1, 3))
    Q[0] = z
    return _depth_nd(P, Q, cf, cd, cf, cd, perms, psigns)[0]


@njit(cache=True)
def depth3d_raw(buf, m, z):
    """Exact Tukey depth of z (3,) w.r.t. buf[:m] (raw coordinates, scaled here with the shared
    guard); ``SCALE_FAILED`` (-2) for non-finite or unscalable input."""
    e = pow2_exponent_with(buf, m, z)
    P = np.empty((m, 3))
    Z = np.empty((1, 3))
    Z[0] = z
    Zs = np.empty((1, 3))
    if not (scale_rows(buf, m, e, P) and scale_rows(Z, 1, e, Zs)):
        return SCALE_FAILED
    return depth3d_one(P, Zs[0], _CF3.copy(), _CD3.copy(), _PERMS3.copy(), _PSIGNS3.copy())


@njit(cache=True)
def depth2d_one(P, zx, zy):
    """Exact Tukey depth of (zx, zy) w.r.t. P (m, 2) inside numba code (raw coordinates: scaled
    here with the shared guard); ``SCALE_FAILED`` (-2) for non-finite or unscalable input."""
    m = P.shape[0]
    Z = np.empty((1, 2))
    Z[0, 0] = zx
    Z[0, 1] = zy
    e = pow2_exponent_with(P, m, Z[0])
    S = np.empty((m, 2))
    Zs = np.empty((1, 2))
    if not (scale_rows(P, m, e, S) and scale_rows(Z, 1, e, Zs)):
        return SCALE_FAILED
    px = np.ascontiguousarray(S[:, 0])
    py = np.ascontiguousarray(S[:, 1])
    return _depth2d_one(
        px,
        py,
        Zs[0, 0],
        Zs[0, 1],
        np.empty(m, dtype=np.int64),
        np.empty(m),
        np.empty(m, dtype=np.int64),
    )
