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

# filter constants of the fast path (see "d = 3, 4: ... fast path" below): the ``det_sign`` bound
_FAST_BOUND = {3: (4.0 * 3 + 2.0 * 6 + 4.0) * 2.0**-53, 4: (4.0 * 4 + 2.0 * 24 + 4.0) * 2.0**-53}
_UFLOW_F = 2.0**-1000
# most iterations of the float search for a separating direction (``_separator_bound``)
SEP_ITERS_MAX = 200
# fewest direction groups on a great circle for which ``_max_window`` replaces the two-pointer
WINDOW_CERT_MIN = 64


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
        for q in range(m):  # element copies: a slice assignment compiles a formatted error
            idx[q] = src[q]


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
        for q in range(m):  # element copies: a slice assignment compiles a formatted error
            key[q] = src_k[q]
            idx[q] = src_i[q]


@njit(cache=True)
def _depth2d_one(px, py, zx, zy, idx, ang, half):
    n = px.shape[0]
    m = np.int64(0)  # not the literal 0: numba would also compile callees for Literal[int](0)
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
    return _depth_nd_fast(P, Q, *_combo_tables(d), perms, psigns, _FAST_BOUND[d])


def _combo_tables(d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Unit-row combinations of the recursion: (full, dir) at the top level and at the 3-D
    level. d = 3: top = the 3-D level (s = 0: 1 and 2 unit rows); d = 4: top s = 0 takes 2 and
    3 unit rows, the 3-D level (s = 1) 1 and 2."""
    if d == 3:
        return _combos(3, 1), _combos(3, 2), _combos(3, 1), _combos(3, 2)
    return _combos(4, 2), _combos(4, 3), _combos(4, 1), _combos(4, 2)


def _halfspace_depth_reference(points, queries) -> np.ndarray:
    """The unfiltered recursion (every sign through ``det_sign``), d = 3, 4: the reference the
    fast path is tested against (same exact decisions, same values)."""
    P, Q = _prepare(points, queries)
    d = P.shape[1]
    if d not in (3, 4):
        raise ParameterError("points", f"the reference recursion is for d = 3, 4; got d={d}")
    perms, psigns = PERMS[d]
    return _depth_nd(P, Q, *_combo_tables(d), perms, psigns)


_FAST_BOUND3 = _FAST_BOUND[3]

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
    return _depth_nd_fast(P, Q, cf, cd, cf, cd, perms, psigns, _FAST_BOUND3)[0]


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
    if not (scale_rows(P, m, e, S) and scale_rows(Z, np.int64(1), e, Zs)):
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


# ----------------------------------------------------------------------------------------------
# d = 3, 4: the same recursion with float filters on precomputed differences (the fast path)
# ----------------------------------------------------------------------------------------------
#
# Every decision of the recursion above is the sign of a determinant det[S', v_a, v_b] (S' the
# fixed leading rows, one more than the level's S) or det[S', v_i, e_c] with a unit row. The
# fast path evaluates these in floating point from the rounded differences V = fl(P - z):
# W_i = the cofactor vector with det[S', v_i, y] = W_i . y (d = 3, S' = {v_k}: W_i = v_k x v_i;
# d = 4, S' = {v_u, v_k}: W_i from the Pluecker coordinates of v_u ^ v_k), and the same
# expression over absolute values, Wa_i . |y|, which is the permanent of |[S'; v_i; y]|. The
# float value errs by at most gamma_h times that permanent, h <= 10 the longest chain of
# roundings from an input difference to the result (difference, products, sums); the filter
# uses the bound of ``det_sign`` ((4d + 2 d! + 4) eps, i.e. 28 eps for d = 3 and 68 eps for
# d = 4, far above gamma_10) plus ``_UFLOW`` (intermediate quantities are below 50 in magnitude,
# so gradual underflow adds far less than 2**-1000). A sign is taken from the float value only
# when it lies outside the bound; otherwise the exact ``det_sign`` of the original rows decides.
# The angular order inside a great circle is pre-sorted by a float pseudo-angle (projections
# onto the circle's plane; any float error only costs time), then verified with exact
# comparisons in O(n) (exact merge sort when the verification fails), as in the 2-D sweep.
# Results are identical to the reference recursion (the same exact decisions).


@njit(cache=True)
def _sdet_exact(A, B, s1, P, a, b, z, perms, psigns):
    _set_data_row(A, B, s1, P, a, z)
    _set_data_row(A, B, s1 + 1, P, b, z)
    return det_sign(A, B, P.shape[1], perms, psigns)


@njit(cache=True, inline="always")
def _fdp(W, Wa, V, Va, a, b, d):
    """(W_a . v_b, Wa_a . |v_b|) in floating point, summed left to right (d = 3, 4)."""
    if d == 3:
        det = W[a, 0] * V[b, 0] + W[a, 1] * V[b, 1] + W[a, 2] * V[b, 2]
        perm = Wa[a, 0] * Va[b, 0] + Wa[a, 1] * Va[b, 1] + Wa[a, 2] * Va[b, 2]
        return det, perm
    det = W[a, 0] * V[b, 0] + W[a, 1] * V[b, 1] + W[a, 2] * V[b, 2] + W[a, 3] * V[b, 3]
    perm = Wa[a, 0] * Va[b, 0] + Wa[a, 1] * Va[b, 1] + Wa[a, 2] * Va[b, 2] + Wa[a, 3] * Va[b, 3]
    return det, perm


@njit(cache=True)
def _radix_sort_keys(key, order, m, buf, rbuf, cnt):
    """order[:m] := positions 0..m-1 sorted by key (values in [0, 4)) quantized to 32 bits (LSD
    radix sort, 4 passes of 8 bits; stable). A pre-sort only: the caller verifies it exactly."""
    ka = rbuf[:m]
    kb = rbuf[m : 2 * m]
    oa = order
    ob = buf
    for t in range(m):
        ka[t] = np.uint32(min(key[t] * 1073741824.0, 4294967295.0))
        oa[t] = t
    for sh in range(0, 32, 8):
        cnt[:] = 0
        for t in range(m):
            cnt[(ka[t] >> np.uint32(sh)) & np.uint32(255)] += 1
        tot = 0
        for r in range(256):
            c = cnt[r]
            cnt[r] = tot
            tot += c
        for t in range(m):
            r = (ka[t] >> np.uint32(sh)) & np.uint32(255)
            p = cnt[r]
            cnt[r] = p + 1
            kb[p] = ka[t]
            ob[p] = oa[t]
        ka, kb = kb, ka
        oa, ob = ob, oa
    # 4 passes: the result is back in (order, rbuf[:m])


@njit(cache=True)
def _sweep_fast(P, z, V, Va, W, Wa, sub, ns, Qb, nq, vol, A, B, s1, perms, psigns, bc, wk):
    """F over the 2-D plane span(S')^⊥ for the vectors V[sub[:ns]] (same value as
    ``_sweep_level``). Qb[:nq]: float orthonormal basis of span(S'), vol its float volume (only
    used for the pre-sort key). wk: work arrays (key, order, half, rep, pre, buf)."""
    d = P.shape[1]
    if ns == 0:
        return 0
    key, order, half, rep, pre, buf, rbuf, cnt, gkey, gb = wk
    r0 = sub[0]
    e1 = V[r0].copy()
    for j in range(nq):
        t = 0.0
        for c in range(d):
            t += e1[c] * Qb[j, c]
        for c in range(d):
            e1[c] -= t * Qb[j, c]
    ivol = 1.0 / vol if vol > 2.0**-1000 else 1.0
    jref = -1
    sref = 0
    e10, e11, e12 = e1[0], e1[1], e1[2]
    e13 = e1[3] if d == 4 else 0.0
    for t in range(ns):
        i = sub[t]
        det, perm = _fdp(W, Wa, V, Va, r0, i, d)
        bnd = bc * perm + _UFLOW_F
        if abs(det) > bnd:  # the common case, decided by the filter (branch-free below)
            h = 1 if det < 0.0 else 0
        else:
            _set_data_row(A, B, s1, P, r0, z)
            _set_data_row(A, B, s1 + 1, P, i, z)
            cs = det_sign(A, B, d, perms, psigns)
            if cs > 0:
                h = 0
            elif cs < 0:
                h = 1
            else:
                if jref < 0:
                    for j in range(d):
                        _set_data_row(A, B, s1, P, r0, z)
                        _set_unit_row(A, B, s1 + 1, j)
                        sg = det_sign(A, B, d, perms, psigns)
                        if sg != 0:
                            jref = j
                            sref = sg
                            break
                _set_data_row(A, B, s1, P, i, z)
                _set_unit_row(A, B, s1 + 1, jref)
                h = 0 if det_sign(A, B, d, perms, psigns) == sref else 1
        half[t] = h
        x = e10 * V[i, 0] + e11 * V[i, 1] + e12 * V[i, 2]
        if d == 4:
            x += e13 * V[i, 3]
        sg = 1.0 - 2.0 * h
        x *= sg
        y = max(det * ivol * sg, 0.0)
        # diamond angle in [0, 2): y / (|x| + y) for x >= 0, 2 - that for x < 0
        den = abs(x) + y
        pa = y / den if den > 0.0 else 0.0
        ang = pa if x >= 0.0 else 2.0 - pa
        if not (ang >= 0.0 and ang <= 2.0):  # NaN from under/overflow: any key is correct
            ang = 0.0
        key[t] = 2.0 * h + ang
    _radix_sort_keys(key, order, ns, buf, rbuf, cnt)
    # one pass: verify the order exactly and group equal directions (equal = comparison 0)
    ok = True
    g = 0
    size = 0
    pre[0] = 0
    for t in range(ns):
        if t > 0:
            if half[order[t - 1]] != half[order[t]]:
                cm = -1 if half[order[t - 1]] < half[order[t]] else 1
            else:
                ia = sub[order[t - 1]]
                ib = sub[order[t]]
                det, perm = _fdp(W, Wa, V, Va, ia, ib, d)
                bnd = bc * perm + _UFLOW_F
                if det > bnd:
                    cm = -1
                elif det < -bnd:
                    cm = 1
                else:
                    cm = -_sdet_exact(A, B, s1, P, ia, ib, z, perms, psigns)
            if cm > 0:
                ok = False
                break
            if cm != 0:
                pre[g + 1] = size
                g += 1
                size = 0
        if size == 0:
            rep[g] = sub[order[t]]
            gkey[g] = key[order[t]]
        size += 1
    if not ok:  # exact merge sort, then group
        width = 1
        while width < ns:
            lo = 0
            while lo < ns:
                mid = min(lo + width, ns)
                hi = min(lo + 2 * width, ns)
                a = lo
                b = mid
                k = lo
                while a < mid and b < hi:
                    if half[order[b]] != half[order[a]]:
                        cm = -1 if half[order[b]] < half[order[a]] else 1
                    else:
                        ia = sub[order[b]]
                        ib = sub[order[a]]
                        det, perm = _fdp(W, Wa, V, Va, ia, ib, d)
                        bnd = bc * perm + _UFLOW_F
                        if det > bnd:
                            cm = -1
                        elif det < -bnd:
                            cm = 1
                        else:
                            cm = -_sdet_exact(A, B, s1, P, ia, ib, z, perms, psigns)
                    if cm < 0:
                        buf[k] = order[b]
                        b += 1
                    else:
                        buf[k] = order[a]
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
            order[:ns] = buf[:ns]
            width *= 2
        g = 0
        size = 0
        for t in range(ns):
            if t > 0:
                if half[order[t - 1]] != half[order[t]]:
                    cm = -1 if half[order[t - 1]] < half[order[t]] else 1
                else:
                    ia = sub[order[t - 1]]
                    ib = sub[order[t]]
                    det, perm = _fdp(W, Wa, V, Va, ia, ib, d)
                    bnd = bc * perm + _UFLOW_F
                    if det > bnd:
                        cm = -1
                    elif det < -bnd:
                        cm = 1
                    else:
                        cm = -_sdet_exact(A, B, s1, P, ia, ib, z, perms, psigns)
                if cm != 0:
                    pre[g + 1] = size
                    g += 1
                    size = 0
            if size == 0:
                rep[g] = sub[order[t]]
                gkey[g] = key[order[t]]
            size += 1
    pre[g + 1] = size
    ng = g + 1
    for t in range(ng):
        pre[t + 1] += pre[t]
    for t in range(ng):
        pre[ng + t + 1] = pre[ng + t] + (pre[t + 1] - pre[t])
    if ng >= WINDOW_CERT_MIN:
        best = _max_window(W, Wa, V, Va, rep, pre, gkey, gb, ng, bc, A, B, s1, P, z, perms, psigns)
        return ns - best
    best = 0  # few groups: the plain two-pointer (about 2 ng exact predicates) is cheaper
    b = 0
    for a in range(ng):
        if b < a + 1:
            b = a + 1
        while b < a + ng:
            ia = rep[a]
            ib = rep[b - ng] if b >= ng else rep[b]
            det, perm = _fdp(W, Wa, V, Va, ia, ib, d)
            bnd = bc * perm + _UFLOW_F
            if det > bnd:
                sg = 1
            elif det < -bnd:
                sg = -1
            else:
                sg = _sdet_exact(A, B, s1, P, ia, ib, z, perms, psigns)
            if sg > 0:
                b += 1
            else:
                break
        w = pre[b] - pre[a]
        if w > best:
            best = w
    return ns - best


@njit(cache=True, inline="always")
def _tpos(W, Wa, V, Va, rep, ng, a, b, bc, A, B, s1, P, z, perms, psigns):
    """T(a, b): det[S', v_rep[a], v_rep[b mod ng]] > 0 (exact; float filter first)."""
    ia = rep[a]
    ib = rep[b - ng] if b >= ng else rep[b]
    det, perm = _fdp(W, Wa, V, Va, ia, ib, P.shape[1])
    bnd = bc * perm + _UFLOW_F
    if det > bnd:
        return True
    if det < -bnd:
        return False
    return _sdet_exact(A, B, s1, P, ia, ib, z, perms, psigns) > 0


@njit(cache=True)
def _bstar(W, Wa, V, Va, rep, ng, a, g, lim, bc, A, B, s1, P, z, perms, psigns):
    """b*(a) (see ``_max_window``) exactly, given b*(a) <= lim, walking from the guess g."""
    b = min(max(g, a + 1), lim)
    if b < lim and _tpos(W, Wa, V, Va, rep, ng, a, b, bc, A, B, s1, P, z, perms, psigns):
        b += 1
        while b < lim and _tpos(W, Wa, V, Va, rep, ng, a, b, bc, A, B, s1, P, z, perms, psigns):
            b += 1
        return b
    while b - 1 > a and not _tpos(
        W, Wa, V, Va, rep, ng, a, b - 1, bc, A, B, s1, P, z, perms, psigns
    ):
        b -= 1
    return b


@njit(cache=True)
def _max_window(W, Wa, V, Va, rep, pre, gkey, gb, ng, bc, A, B, s1, P, z, perms, psigns):
    """max_a w(a), the most vectors in an open half-circle that starts at a direction group.

    rep[:ng] are the direction groups in exact angular order, pre the doubled prefix counts.
    For a in [0, ng) and b in (a, a + ng) (positions mod ng), T(a, b) (``_tpos``) holds exactly
    on a prefix b < b*(a) (the angles after a's increase through [0, 2π); groups are distinct
    directions), w(a) = pre[b*(a)] - pre[a], and b*(a) is non-decreasing in a. So one false
    T(a, c) proves b*(a') <= c for every a' <= a, and w(a') <= pre[min(c, a' + ng)] - pre[a'].
    Exact result, few predicates: float guesses gb from the pre-sort keys gkey (key + 2 is the
    antipode), the exact window at the best guess first, then a descending over the groups,
    skipping every a whose certified bound cannot beat the best exact window so far and
    computing the others exactly (``_bstar``), each new b*(a) or false T a new certificate."""
    b = 0
    for a in range(ng):
        if b < a + 1:
            b = a + 1
        k2 = gkey[a] + 2.0
        while b < a + ng:
            kb = gkey[b - ng] + 4.0 if b >= ng else gkey[b]
            if kb < k2:
                b += 1
            else:
                break
        gb[a] = b
    amax = 0
    wmax = -1
    for a in range(ng):
        w = pre[gb[a]] - pre[a]
        if w > wmax:
            wmax = w
            amax = a
    bs = _bstar(W, Wa, V, Va, rep, ng, amax, gb[amax], amax + ng, bc, A, B, s1, P, z, perms, psigns)
    best = pre[bs] - pre[amax]
    c = 2 * ng  # no certificate yet (b*(a) <= a + ng always)
    for a in range(ng - 1, -1, -1):
        lim = min(c, a + ng)
        if pre[lim] - pre[a] <= best:
            continue
        g0 = gb[a]
        if a < g0 < lim:
            if not _tpos(W, Wa, V, Va, rep, ng, a, g0, bc, A, B, s1, P, z, perms, psigns):
                c = g0
                lim = g0
                if pre[lim] - pre[a] <= best:
                    continue
        bs = _bstar(W, Wa, V, Va, rep, ng, a, g0, lim, bc, A, B, s1, P, z, perms, psigns)
        c = bs
        w = pre[bs] - pre[a]
        if w > best:
            best = w
    return best


@njit(cache=True)
def _fill_w(V, Va, C, nc, s, u, kk, W, Wa):
    """W_i, Wa_i (module comment) for i in C[:nc], S' = {v_kk} (s = 0, d = 3) or
    S' = {v_u, v_kk} (s = 1, d = 4)."""
    if s == 0:
        k0, k1, k2 = V[kk, 0], V[kk, 1], V[kk, 2]
        a0, a1, a2 = Va[kk, 0], Va[kk, 1], Va[kk, 2]
        for q in range(nc):
            i = C[q]
            x0, x1, x2 = V[i, 0], V[i, 1], V[i, 2]
            y0, y1, y2 = Va[i, 0], Va[i, 1], Va[i, 2]
            W[i, 0] = k1 * x2 - k2 * x1
            W[i, 1] = k2 * x0 - k0 * x2
            W[i, 2] = k0 * x1 - k1 * x0
            Wa[i, 0] = a1 * y2 + a2 * y1
            Wa[i, 1] = a2 * y0 + a0 * y2
            Wa[i, 2] = a0 * y1 + a1 * y0
        return
    # d = 4: p_ij = u_i w_j - u_j w_i (w = v_kk), minor(cols i<j<l) = a_i p_jl - a_j p_il + a_l p_ij
    p = np.empty((4, 4))
    pa = np.empty((4, 4))
    for i in range(4):
        for j in range(i + 1, 4):
            p[i, j] = V[u, i] * V[kk, j] - V[u, j] * V[kk, i]
            pa[i, j] = Va[u, i] * Va[kk, j] + Va[u, j] * Va[kk, i]
    for q in range(nc):
        i = C[q]
        x0, x1, x2, x3 = V[i, 0], V[i, 1], V[i, 2], V[i, 3]
        y0, y1, y2, y3 = Va[i, 0], Va[i, 1], Va[i, 2], Va[i, 3]
        # W[c] = (-1)^(3 + c) minor(cols != c)
        W[i, 0] = -(x1 * p[2, 3] - x2 * p[1, 3] + x3 * p[1, 2])
        W[i, 1] = x0 * p[2, 3] - x2 * p[0, 3] + x3 * p[0, 2]
        W[i, 2] = -(x0 * p[1, 3] - x1 * p[0, 3] + x3 * p[0, 1])
        W[i, 3] = x0 * p[1, 2] - x1 * p[0, 2] + x2 * p[0, 1]
        Wa[i, 0] = y1 * pa[2, 3] + y2 * pa[1, 3] + y3 * pa[1, 2]
        Wa[i, 1] = y0 * pa[2, 3] + y2 * pa[0, 3] + y3 * pa[0, 2]
        Wa[i, 2] = y0 * pa[1, 3] + y1 * pa[0, 3] + y3 * pa[0, 1]
        Wa[i, 3] = y0 * pa[1, 2] + y1 * pa[0, 2] + y2 * pa[0, 1]


@njit(cache=True)
def _ref_units(A, B, s, P, z, kk, cd, perms, psigns):
    """(e, sign): the first unit-row combination E' = cd[e] with det[S, v_kk, E'] != 0."""
    d = P.shape[1]
    for e in range(cd.shape[0]):
        _set_data_row(A, B, s, P, kk, z)
        for tt in range(cd.shape[1]):
            _set_unit_row(A, B, s + 1 + tt, cd[e, tt])
        sg = det_sign(A, B, d, perms, psigns)
        if sg != 0:
            return e, sg
    return -1, 0


@njit(cache=True)
def _normalize(Qb, r, d):
    """Scale row r of Qb to unit length (float; pre-sort keys only, so rounding is harmless);
    returns its former length (0.0 leaves the row as it is). Scaled by the largest entry first
    so that tiny rows (2**-600) neither underflow nor divide by zero."""
    mx = 0.0
    for c in range(d):
        mx = max(mx, abs(Qb[r, c]))
    if mx == 0.0:
        return 0.0
    nrm = 0.0
    for c in range(d):
        Qb[r, c] /= mx
        nrm += Qb[r, c] * Qb[r, c]
    nrm = np.sqrt(nrm)
    for c in range(d):
        Qb[r, c] /= nrm
    return nrm * mx


@njit(cache=True)
def _level3_fast(P, z, V, Va, C, nc, s, u, A, B, cf, cd, perms, psigns, bc, W, Wa, wk, cache, cap):
    """min(cap, F) over the 3-D subspace span(S)^⊥, S = {} (d = 3, s = 0) or {v_u} (d = 4,
    s = 1; rows [:1] of A - B hold it); min(cap, value of ``_level3``). A sub-problem whose
    parallel count min(#same, #opposite) is already >= the best value so far cannot lower it
    and is skipped; the search stops at 0 (F >= 0)."""
    d = P.shape[1]
    if nc == 0:
        return 0
    best = min(nc, cap)
    done = np.zeros(nc, dtype=np.bool_)
    sub = np.empty(nc, dtype=np.int64)
    Qb = np.zeros((2, d))
    nq = 0
    vol0 = 1.0
    if s == 1:
        for c in range(d):
            Qb[0, c] = V[u, c]
        vol0 = _normalize(Qb, 0, d)
        nq = 1
    for k in range(nc):
        if done[k]:
            continue
        kk = C[k]
        _fill_w(V, Va, C, nc, s, u, kk, W, Wa)
        # orthonormal basis of span(S'), S' = S + {v_kk} (floats: pre-sort key only)
        t = 0.0
        for c in range(d):
            Qb[nq, c] = V[kk, c]
        for j in range(nq):
            t = 0.0
            for c in range(d):
                t += Qb[nq, c] * Qb[j, c]
            for c in range(d):
                Qb[nq, c] -= t * Qb[j, c]
        vol = vol0 * _normalize(Qb, nq, d)
        # reference E' (d - s - 1 unit rows) with det[S, v_kk, E'] != 0: found when a vector
        # other than v_kk itself is parallel to it (v_kk is parallel and same: no sign needed)
        eref = -1
        sref = 0
        nsame = 0
        npar = 0
        ns = 0
        for q in range(nc):
            i = C[q]
            if q == k:
                npar += 1
                nsame += 1
                done[q] = True
                continue
            par = True
            for c in range(d):
                if abs(W[i, c]) > bc * Wa[i, c] + _UFLOW_F:
                    par = False
                    break
            if par:
                for e in range(cf.shape[0]):
                    _set_data_row(A, B, s, P, kk, z)
                    _set_data_row(A, B, s + 1, P, i, z)
                    for tt in range(cf.shape[1]):
                        _set_unit_row(A, B, s + 2 + tt, cf[e, tt])
                    if det_sign(A, B, d, perms, psigns) != 0:
                        par = False
                        break
            if par:
                npar += 1
                if eref < 0:
                    eref, sref = _ref_units(A, B, s, P, z, kk, cd, perms, psigns)
                _set_data_row(A, B, s, P, i, z)
                for tt in range(cd.shape[1]):
                    _set_unit_row(A, B, s + 1 + tt, cd[eref, tt])
                if det_sign(A, B, d, perms, psigns) == sref:
                    nsame += 1
                    done[q] = True
            else:
                sub[ns] = i
                ns += 1
        mpar = min(nsame, npar - nsame)
        if mpar >= best:
            continue
        _set_data_row(A, B, s, P, kk, z)
        # d = 4: the great circle of span(v_u, v_kk)^⊥ and the vectors off that plane are the
        # same for (u, kk) and (kk, u), so the circle's value is computed once per pair
        lo = min(u, kk)
        hi = max(u, kk)
        if s == 1 and cache[lo, hi] >= 0:
            sw = cache[lo, hi]
        else:
            sw = _sweep_fast(
                P, z, V, Va, W, Wa, sub, ns, Qb, nq + 1, vol, A, B, s + 1, perms, psigns, bc, wk
            )
            if s == 1:
                cache[lo, hi] = sw
        v = mpar + sw
        if v < best:
            best = v
            if best == 0:
                break
    return best


@njit(cache=True)
def _separator_bound(V, Va, C, nc, bc, iters, Wn, x):
    """Exact upper bound on F(V) (V = the vectors V[C[:nc]]) from one float direction x:
    the number of i whose sign x . v_i > 0 is not certified by the float filter. F(V) <= that
    count (a generic direction near -x has every certified v_i on its negative side), so 0
    proves F(V) = 0, i.e. z outside conv(X \\ {z}), and any value caps the recursion's search.

    x is found in floating point (only its certificate matters): Gilbert's minimum-norm-point
    iteration over the unit vectors w_i = v_i / |v_i| (Wn, work array), started at their mean,
    stopped after ``iters`` steps or once x . w_i > 0 for every i. Certificate: the float value
    of x . v_i (v_i = fl(p_i - z), as the recursion's filters use) errs from the exact
    x . (p_i - z) by at most (gamma_d + 2u) sum_c |x_c| |v_c| + d 2**-1074 (u = 2**-53; the
    difference, the d products and d - 1 sums); ``bc`` (>= 28u) times the float sum plus
    2**-1000 is larger, so a value above it has the exact sign."""
    d = V.shape[1]
    if nc == 0:
        return 0
    for c in range(d):
        x[c] = 0.0
    for t in range(nc):
        i = C[t]
        mx = 0.0
        for c in range(d):
            mx = max(mx, Va[i, c])
        nrm = 0.0
        for c in range(d):
            Wn[t, c] = V[i, c] / mx
            nrm += Wn[t, c] * Wn[t, c]
        nrm = np.sqrt(nrm)
        for c in range(d):
            Wn[t, c] /= nrm
            x[c] += Wn[t, c]
    for c in range(d):
        x[c] /= nc
    for _ in range(iters):
        j = 0
        gmin = np.inf
        for t in range(nc):
            g = 0.0
            for c in range(d):
                g += x[c] * Wn[t, c]
            if g < gmin:
                gmin = g
                j = t
        if gmin > 0.0:
            break
        # closest point to the origin on the segment [x, w_j]
        xd = 0.0
        dd = 0.0
        for c in range(d):
            dc = Wn[j, c] - x[c]
            xd += x[c] * dc
            dd += dc * dc
        if not dd > 0.0:
            break
        lam = min(1.0, max(0.0, -xd / dd))
        for c in range(d):
            x[c] += lam * (Wn[j, c] - x[c])
    mx = 0.0
    for c in range(d):
        mx = max(mx, abs(x[c]))
    if not (mx > 0.0 and mx < np.inf):
        return nc
    for c in range(d):
        x[c] /= mx
    ub = 0
    for t in range(nc):
        i = C[t]
        g = 0.0
        ga = 0.0
        for c in range(d):
            g += x[c] * V[i, c]
            ga += abs(x[c]) * Va[i, c]
        if not g > bc * ga + _UFLOW_F:
            ub += 1
    return ub


@njit(cache=True)
def _work(n):
    return (
        np.empty(n),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.zeros(2 * n + 1, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(2 * n, dtype=np.uint32),
        np.empty(256, dtype=np.int64),
        np.empty(n),
        np.empty(n, dtype=np.int64),
    )


@njit(cache=True)
def _depth_nd_fast(P, Q, cf_top, cd_top, cf_3, cd_3, perms, psigns, bc):
    """Same values as ``_depth_nd`` (d = 3, 4), with the float-filtered recursion."""
    n, d = P.shape
    out = np.empty(Q.shape[0], dtype=np.int64)
    A = np.zeros((d, d))
    B = np.zeros((d, d))
    C = np.empty(n, dtype=np.int64)
    V = np.empty((n, d))
    Va = np.empty((n, d))
    W = np.empty((n, d))
    Wa = np.empty((n, d))
    wk = _work(n)
    inP = np.empty(n, dtype=np.bool_)
    same = np.empty(n, dtype=np.bool_)
    sub = np.empty(n, dtype=np.int64)
    Wn = np.empty((n, d))
    xs = np.empty(d)
    for q in range(Q.shape[0]):
        z = Q[q].copy()
        nc = 0
        neq = 0
        for i in range(n):
            eq = True
            for c in range(d):
                V[i, c] = P[i, c] - z[c]
                Va[i, c] = abs(V[i, c])
                if P[i, c] != z[c]:
                    eq = False
            if eq:
                neq += 1
            else:
                C[nc] = i
                nc += 1
        # exact upper bound from one direction (0: z outside the hull, no recursion); the
        # iteration budget is a small fraction of the recursion's cost (~nc^2 / ~nc^3)
        iters = min(SEP_ITERS_MAX, max(2, nc // 8 if d == 3 else nc))
        ub = _separator_bound(V, Va, C, nc, bc, iters, Wn, xs)
        if ub == 0:
            out[q] = neq
            continue
        if d == 3:
            cache = np.empty((1, 1), dtype=np.int64)
            f = _level3_fast(
                P,
                z,
                V,
                Va,
                C[:nc].copy(),
                nc,
                0,
                0,
                A,
                B,
                cf_top,
                cd_top,
                perms,
                psigns,
                bc,
                W,
                Wa,
                wk,
                cache,
                ub,
            )
        else:
            cache = np.full((n, n), -1, dtype=np.int64)
            Cq = C[:nc].copy()
            f = min(nc, ub)
            done = np.zeros(nc, dtype=np.bool_)
            for k in range(nc):
                if done[k]:
                    continue
                _split_parallel(A, B, 0, P, z, Cq, nc, k, cf_top, cd_top, perms, psigns, inP, same)
                nsame = 0
                npar = 0
                ns = 0
                for t in range(nc):
                    if inP[t]:
                        npar += 1
                        if same[t]:
                            nsame += 1
                            done[t] = True
                    else:
                        sub[ns] = Cq[t]
                        ns += 1
                mpar = min(nsame, npar - nsame)
                if mpar >= f:
                    continue
                _set_data_row(A, B, 0, P, Cq[k], z)
                v = mpar + _level3_fast(
                    P,
                    z,
                    V,
                    Va,
                    sub[:ns].copy(),
                    ns,
                    1,
                    Cq[k],
                    A,
                    B,
                    cf_3,
                    cd_3,
                    perms,
                    psigns,
                    bc,
                    W,
                    Wa,
                    wk,
                    cache,
                    f - mpar,
                )
                if v < f:
                    f = v
                    if f == 0:
                        break
        out[q] = neq + f
    return out
