"""``exact2d``: fast exact 2-D centerpoint (depth >= ceil(n/3)), batched numba kernel.

Method (per point set X of n points, target depth k = ceil(n/3)):

1. For every pair p_i != p_j count, with exact orientation predicates, the points strictly left
   (L) and right (R) of the directed line p_i -> p_j. If R <= k - 1 the closed left side holds
   >= n - k + 1 points and every point of depth >= k lies in it (and symmetrically). For a set
   that spans the plane these pair halfplanes cut out exactly the depth region D_k, which is
   non-empty by the centerpoint theorem.
2. Intersect the halfplanes by clipping a box that contains D_k (Sutherland–Hodgman), in a frame
   zoomed on the cluster holding D_k (median, scale of the m - k + 1 nearest points) so that
   tiny clusters beside far points are resolved; take the mean of the clipped polygon's
   vertices as candidate.
3. Verify: the exact Tukey depth of the candidate is computed (``depth2d_one``). If it is below
   k (floating-point clipping of a degenerate, e.g. single-point or segment, region), try the
   polygon's vertices and the data points. If nothing reaches k the kernel returns the best
   point it can certify (``centerpoint2d_one``: depth below k with a rigorous distance bound to
   D_k) and the Python API raises ``DegenerateInputError`` — never a silent wrong answer.

Sets with n > ``KERNEL_MAX_N`` (200) are served by the cutting-plane centerpoint
(``cutting_plane``; same guarantee, certified by the exact depth) through the registry.

Cost O(n^3) predicate evaluations per set (tiny n: the dynamics' neighbourhoods), no allocation
in the hot loop beyond small buffers. The returned point is always accompanied by its exact
depth, which is the certificate.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .._validate import as_point_batch
from ..errors import DegenerateInputError, ParameterError
from ._certify import _rational_or_box, norm_up, two_sum_err
from ._order import median_prefix, sort_prefix
from ._predicates import PERMS, det_sign_sum2, orient2d
from ._scaling import batch_exponents, scale_xy, unscale_point, upscale_bound
from .depth import _depth2d_one, depth2d_one
from .registry import CenterpointAlgorithm, register

_P2, _S2 = PERMS[2]


def guarantee(n: int, d: int = 2) -> int:
    """g(n, 2) = ceil(n / 3) (centerpoint theorem in the plane)."""
    return -(-n // 3)


@njit(cache=True)
def _clip(vx, vy, nv, ox, oy, ax, ay, sgn, wx, wy, f, off=0.0):
    """Clip polygon (vx, vy)[:nv] to {v : sgn * cross(a - o, v - o) / |a - o| + off >= 0}
    (``off`` > 0 relaxes the halfplane outward by distance ``off``); result in (wx, wy).

    The direction a - o is normalised first (no under/overflow for tiny or huge frame
    coordinates). Vertices on the line are kept once (no duplicate intersection points).
    """
    ex = ax - ox
    ey = ay - oy
    mx = max(abs(ex), abs(ey))
    if mx == 0.0 or not np.isfinite(mx):
        return -1
    ex /= mx
    ey /= mx
    nn = math.sqrt(ex * ex + ey * ey)
    ex /= nn
    ey /= nn
    allin = True
    for k in range(nv):
        f[k] = sgn * (ex * (vy[k] - oy) - ey * (vx[k] - ox)) + off
        if not f[k] >= 0.0:
            allin = False
    if allin:
        return -1
    nw = 0
    for k in range(nv):
        k2 = k + 1 if k + 1 < nv else 0
        f1 = f[k]
        f2 = f[k2]
        if f1 >= 0.0:
            wx[nw] = vx[k]
            wy[nw] = vy[k]
            nw += 1
        if (f1 > 0.0 and f2 < 0.0) or (f1 < 0.0 and f2 > 0.0):
            t = f1 / (f1 - f2)
            wx[nw] = vx[k] + t * (vx[k2] - vx[k])
            wy[nw] = vy[k] + t * (vy[k2] - vy[k])
            nw += 1
    return nw


@njit(cache=True)
def _clip_pass(x, y, fx, fy, m, k, nl, nr, exact_only, vx, vy, wx, wy, fbuf, nv, off=0.0):
    """Clip the polygon (frame coordinates) by the pair halfplanes; ``exact_only`` keeps lines
    with exactly k-1 points strictly outside (in general position they alone cut out D_k).
    (x, y): the scaled points (equality tests); (fx, fy): their frame coordinates; each line is
    anchored at its endpoint nearer the frame origin (accuracy beside far points)."""
    for i in range(m):
        for j in range(i + 1, m):
            if x[i] == x[j] and y[i] == y[j]:
                continue
            near_i = max(abs(fx[i]), abs(fy[i])) <= max(abs(fx[j]), abs(fy[j]))
            for side in range(2):
                cnt = nr[i, j] if side == 0 else nl[i, j]
                if cnt > k - 1 or (exact_only and cnt != k - 1) or nv <= 0:
                    continue
                sgn = 1.0 if side == 0 else -1.0
                if near_i:
                    nw = _clip(vx, vy, nv, fx[i], fy[i], fx[j], fy[j], sgn, wx, wy, fbuf, off)
                else:  # anchored at j: cross(i - j, v - j) = -cross(j - i, v - i)
                    nw = _clip(vx, vy, nv, fx[j], fy[j], fx[i], fy[i], -sgn, wx, wy, fbuf, off)
                if nw >= 0:
                    nv = nw
                    for t in range(nv):
                        vx[t] = wx[t]
                        vy[t] = wy[t]
    return nv


@njit(cache=True)
def _frame2(x, y, m, k, fx, fy):
    """Frame of the cluster holding D_k: the coordinate-wise median c, zoomed by 2**-es with es
    the exponent of the Chebyshev distance from c to its (m - k + 1)-th nearest point (clamped
    at -900 so far points stay finite). Writes the frame coordinates (x - c) 2**-es into fx,
    fy and returns (cx, cy, es, box half-width in frame units)."""
    cx = median_prefix(x, m)
    cy = median_prefix(y, m)
    dist = np.empty(m)
    for q in range(m):
        dist[q] = max(abs(x[q] - cx), abs(y[q] - cy))
    sort_prefix(dist, m)
    span = dist[min(m - 1, max(0, m - k))]
    if span == 0.0:
        span = dist[m - 1]
    es = max(math.frexp(span)[1], -900) if span > 0.0 else 0
    for q in range(m):
        fx[q] = math.ldexp(x[q] - cx, -es)
        fy[q] = math.ldexp(y[q] - cy, -es)
    return cx, cy, es, math.ldexp(span, -es)


@njit(cache=True)
def _box(w, vx, vy):
    """The square [-w, w]^2 (frame units): it contains the m - k + 1 nearest points, hence D_k."""
    vx[0] = -w
    vy[0] = -w
    vx[1] = w
    vy[1] = -w
    vx[2] = w
    vy[2] = w
    vx[3] = -w
    vy[3] = w
    return np.int64(4)


@njit(cache=True)
def _try_polygon(x, y, k, vx, vy, nv, idx, ang, half, cx, cy, es):
    """Exact depths of the polygon's mean and vertices (frame -> scaled coordinates)."""
    if nv <= 0:
        return math.nan, math.nan, -1
    sx = 0.0
    sy = 0.0
    for t in range(nv):
        sx += vx[t]
        sy += vy[t]
    qx = cx + math.ldexp(sx / nv, es)
    qy = cy + math.ldexp(sy / nv, es)
    if np.isfinite(qx) and np.isfinite(qy):
        dep = _depth2d_one(x, y, qx, qy, idx, ang, half)
        if dep >= k:
            return qx, qy, dep
    for t in range(nv):
        qx = cx + math.ldexp(vx[t], es)
        qy = cy + math.ldexp(vy[t], es)
        if np.isfinite(qx) and np.isfinite(qy):
            dep = _depth2d_one(x, y, qx, qy, idx, ang, half)
            if dep >= k:
                return qx, qy, dep
    return math.nan, math.nan, -1


@njit(cache=True)
def _in_region_dd(x, y, m, k, nl, nr, zc, zd):
    """Exact test that the point zc + zd (exact sums of doubles) lies in D_k, from the pair
    halfplanes (the set must span the plane): for every line p_i -> p_j with at most k - 1
    points strictly right (left), the point is in the closed left (right) side."""
    A = np.empty((2, 2))
    B = np.empty((2, 2))
    A2 = np.empty((2, 2))
    B2 = np.zeros((2, 2))
    perms, psigns = _P2.copy(), _S2.copy()
    for i in range(m):
        for j in range(i + 1, m):
            if x[i] == x[j] and y[i] == y[j]:
                continue
            if nr[i, j] > k - 1 and nl[i, j] > k - 1:
                continue
            # cross(p_j - p_i, z - p_i) = det[p_j - p_i; zc - p_i] + det[p_j - p_i; zd]
            A[0, 0] = x[j]
            A[0, 1] = y[j]
            A[1, 0] = zc[0]
            A[1, 1] = zc[1]
            B[0, 0] = x[i]
            B[0, 1] = y[i]
            B[1, 0] = x[i]
            B[1, 1] = y[i]
            A2[0, 0] = x[j]
            A2[0, 1] = y[j]
            A2[1, 0] = zd[0]
            A2[1, 1] = zd[1]
            B2[0, 0] = x[i]
            B2[0, 1] = y[i]
            o = det_sign_sum2(A, B, A2, B2, 2, perms, psigns)
            if nr[i, j] <= k - 1 and o < 0:
                return False
            if nl[i, j] <= k - 1 and o > 0:
                return False
    return True


@njit(cache=True)
def centerpoint2d_one(px, py, m, k, ws, idx, ang, half, nl, nr):
    """Centerpoint of the m points (px, py)[:m]: returns (x, y, exact depth, violation); see
    ``centerpoint2d_full``."""
    cert = np.empty((2, 2))
    return centerpoint2d_full(px, py, m, k, ws, idx, ang, half, nl, nr, cert)


@njit(cache=True)
def centerpoint2d_full(px, py, m, k, ws, idx, ang, half, nl, nr, cert):
    """Centerpoint of the m points (px, py)[:m]: returns (x, y, exact depth, violation).

    violation = 0.0 when the exact depth is >= k. Otherwise no double was found with depth >= k
    (the real depth region exists but can hold no floating-point point, e.g. when the set has
    collapsed to a few ulps, or D_k is a single crossing point) and ``violation`` is a rigorous
    upper bound on the distance from the returned point to D_k: the exact two-sum error of the
    rounded centre when that centre, an exact sum of two doubles, is certified in D_k
    (``_in_region_dd``); else the exact distance to the correctly rounded nearest rational
    vertex of D_k (``_certify``), rounded up; else the box bound of ``_certify``. When the bound
    came from the double-double certificate, cert[0] + cert[1] (exact sum) is that point of D_k;
    cert is NaN otherwise.

    Work buffers: ws float64 (5, >= 4 + m*(m-1)); idx, half int64 and ang float64 of length
    >= m; nl, nr int64 (>= m, >= m). Inputs must be scaled together (``_scaling``: max |coord|
    <= 1; see ``exact2d_batch``). Candidates are built by clipping in a frame zoomed on the
    cluster holding D_k (``_frame2``) and verified exactly.
    """
    x = px[:m]
    y = py[:m]
    cert[:] = np.nan
    # a point repeated >= k times has depth >= k (every closed halfplane through it holds all its
    # copies): return the first such point exactly (consensus-like sets; all points equal).
    for i in range(m):
        mult = 0
        for j in range(m):
            if x[j] == x[i] and y[j] == y[i]:
                mult += 1
        if mult >= k:
            return x[i], y[i], _depth2d_one(x, y, x[i], y[i], idx, ang, half), 0.0
    vx = ws[0]
    vy = ws[1]
    wx = ws[2]
    wy = ws[3]
    fbuf = ws[4]
    for i in range(m):
        for j in range(i + 1, m):
            nl[i, j] = 0
            nr[i, j] = 0
    # one exact orientation per unordered triple i<j<q updates the counts of its three lines
    for i in range(m):
        for j in range(i + 1, m):
            for q in range(j + 1, m):
                o = orient2d(x[j], y[j], x[q], y[q], x[i], y[i])
                if o > 0:
                    nl[i, j] += 1  # q left of i->j
                    nr[i, q] += 1  # j right of i->q
                    nl[j, q] += 1  # i left of j->q
                elif o < 0:
                    nr[i, j] += 1
                    nl[i, q] += 1
                    nr[j, q] += 1
    fx = np.empty(m)
    fy = np.empty(m)
    cx, cy, es, w = _frame2(x, y, m, k, fx, fy)
    nv = _box(w, vx, vy)
    nv = _clip_pass(x, y, fx, fy, m, k, nl, nr, np.bool_(True), vx, vy, wx, wy, fbuf, nv, 0.0)
    qx, qy, dep = _try_polygon(x, y, k, vx, vy, nv, idx, ang, half, cx, cy, es)
    if dep >= k:
        return qx, qy, dep, 0.0
    nv = _box(w, vx, vy)
    nv = _clip_pass(x, y, fx, fy, m, k, nl, nr, np.bool_(False), vx, vy, wx, wy, fbuf, nv, 0.0)
    qx, qy, dep = _try_polygon(x, y, k, vx, vy, nv, idx, ang, half, cx, cy, es)
    if dep >= k:
        return qx, qy, dep, 0.0
    best = -1
    bi = 0
    for q in range(m):
        dep = _depth2d_one(x, y, x[q], y[q], idx, ang, half)
        if dep > best:
            best = dep
            bi = q
    if best >= k:
        return x[bi], y[bi], best, 0.0
    # No floating-point candidate reaches depth k: the real depth region is non-empty
    # (centerpoint theorem) but may contain no double. Centre of the (if necessary outward-
    # relaxed) clipped region in the frame, as the exact sum c + u 2**es, certified exactly.
    off = 0.0
    eps = 2.0**-52 * w
    while nv <= 0 and eps < 2.0**-20 * w:
        off = eps
        nv = _box(w, vx, vy)
        nv = _clip_pass(x, y, fx, fy, m, k, nl, nr, np.bool_(False), vx, vy, wx, wy, fbuf, nv, off)
        eps *= 2.0
    zc = np.empty(2)
    zd = np.empty(2)
    zc[0] = cx
    zc[1] = cy
    z = np.empty(2)
    z[:] = np.nan
    viol = math.inf
    if nv > 0:
        ux = 0.0
        uy = 0.0
        for t in range(nv):
            ux += vx[t]
            uy += vy[t]
        zd[0] = math.ldexp(ux / nv, es)
        zd[1] = math.ldexp(uy / nv, es)
        if np.isfinite(zd[0]) and np.isfinite(zd[1]):
            z[0], e0 = two_sum_err(cx, zd[0])
            z[1], e1 = two_sum_err(cy, zd[1])
            if _in_region_dd(x, y, m, k, nl, nr, zc, zd):
                viol = norm_up(e0, e1, 0.0)
                for c in range(2):  # element copies: see dynamics._end_round
                    cert[0, c] = zc[c]
                    cert[1, c] = zd[c]
    if not viol < math.inf:
        P = np.empty((m, 2))
        for q in range(m):
            P[q, 0] = x[q]
            P[q, 1] = y[q]
        viol = _rational_or_box(P, m, k, z, z)
    dep = _depth2d_one(x, y, z[0], z[1], idx, ang, half)
    return z[0], z[1], dep, (0.0 if dep >= k else viol)


@njit(cache=True)
def _batch_kernel(X, counts, out, depths, viol):
    b, nmax, _ = X.shape
    ws = np.empty((5, 4 + nmax * (nmax - 1)))
    nl = np.zeros((nmax, nmax), dtype=np.int64)
    nr = np.zeros((nmax, nmax), dtype=np.int64)
    idx = np.empty(nmax, dtype=np.int64)
    ang = np.empty(nmax)
    half = np.empty(nmax, dtype=np.int64)
    px = np.empty(nmax)
    py = np.empty(nmax)
    pt = np.empty(2)
    for s in range(b):
        m = counts[s]
        e, _ = scale_xy(X[s], m, px, py)  # exact: ``batch_exponents`` checked every set
        k = (m + 2) // 3
        qx, qy, dep, v = centerpoint2d_one(px, py, m, k, ws, idx, ang, half, nl, nr)
        pt[0] = qx
        pt[1] = qy
        v = upscale_bound(v, e)
        if not unscale_point(pt, e, out[s]):  # subnormal output: depth of the rounded point
            dep = depth2d_one(X[s, :m], out[s, 0], out[s, 1])
            v = 0.0 if dep >= k else v + 2.0**-1073
        depths[s] = dep
        viol[s] = v


def exact2d_batch(point_sets, counts=None, *, strict: bool = True):
    """Centerpoints of B independent 2-D point sets.

    point_sets: (B, n_max, 2); counts: optional (B,) number of valid rows per set (padded rows
    are ignored). Returns (points (B, 2), exact depths (B,)); each depth >= ceil(count/3).
    strict=True raises DegenerateInputError if for some set no floating-point point of that
    depth was found; strict=False returns (points, depths, violations) instead, where
    violations[s] > 0 is a rigorous upper bound on the distance from point s to the real depth
    region (``centerpoint2d_one``). Sets whose magnitudes span too far for an exact power-of-two
    scaling raise DegenerateInputError (``_scaling``).
    """
    X = as_point_batch(point_sets)
    if X.shape[2] != 2:
        raise ParameterError("point_sets", f"exact2d needs d = 2; got d = {X.shape[2]}")
    b, nmax, _ = X.shape
    if counts is None:
        counts = np.full(b, nmax, dtype=np.int64)
    counts = np.asarray(counts, dtype=np.int64)
    if counts.shape != (b,) or np.any(counts < 1) or np.any(counts > nmax):
        raise ParameterError("counts", f"must be (B,) integers in [1, {nmax}]")
    out = np.empty((b, 2))
    depths = np.empty(b, dtype=np.int64)
    viol = np.empty(b)
    batch_exponents(X, counts)  # the shared guard: raises for the sets it rejects
    _batch_kernel(X, counts, out, depths, viol)
    if not strict:
        return out, depths, viol
    bad = np.flatnonzero(depths < (counts + 2) // 3)
    if bad.size:
        raise DegenerateInputError(
            f"exact2d: no floating-point point of depth ceil(n/3) found for set(s) "
            f"{bad[:10].tolist()} (best depths {depths[bad[:10]].tolist()}, distance to the real "
            f"depth region {viol[bad[:10]].tolist()}): the region holds no representable point"
        )
    return out, depths


#: largest n served by the O(n^3) pair-halfplane kernel (its buffers are O(n^2)); larger sets
#: use the cutting-plane centerpoint (``cutting_plane``)
KERNEL_MAX_N = 200


def _compute(points: np.ndarray, rng: np.random.Generator):
    n = points.shape[0]
    if n > KERNEL_MAX_N:
        from .cutting_plane import cutting_plane_centerpoint

        return cutting_plane_centerpoint(points)
    pts, dep = exact2d_batch(points[None, :, :])
    return pts[0], {
        "target_depth": guarantee(n),
        "exact_depth": int(dep[0]),
        "method": "pair-halfplane clipping + exact verification",
    }


def _compute_batch(sets: np.ndarray, rng: np.random.Generator):
    b, n, _ = sets.shape
    if n <= KERNEL_MAX_N:
        return exact2d_batch(sets)
    from .cutting_plane import cutting_plane_centerpoint

    out = np.empty((b, 2))
    depths = np.empty(b, dtype=np.int64)
    for s in range(b):
        p, cert = cutting_plane_centerpoint(sets[s])
        out[s], depths[s] = p, cert["depth"]
    return out, depths


register(
    CenterpointAlgorithm(
        name="exact2d",
        summary="Exact 2-D centerpoint: n <= 200: intersect the pair-induced halfplanes of the "
        "depth region D_ceil(n/3); n > 200: cutting planes (LP over valid halfplane cuts, "
        "angular-sweep separation oracle); every candidate's depth verified exactly",
        guarantee=lambda n, d: guarantee(n, d),
        guarantee_text="depth >= ceil(n/3) (deterministic, verified exactly; DegenerateInputError "
        "when the depth region holds no floating-point point)",
        complexity="n <= 200: O(n^3) predicates per set, batched numba kernel; n > 200: cutting "
        "planes, O(n log n) per round (angular-sweep oracle, exact angular-sweep depth)",
        reference="Centerpoint theorem; depth region as intersection of pair halfplanes "
        "(Rousseeuw & Ruts 1998); exact verification by angular sweep",
        compute=_compute,
        compute_batch=_compute_batch,
        dims=(2,),
        max_n=None,
    )
)
