"""Per-set centerpoint kernels used by the dynamics (numba): one received set -> s_i(t).

``centerpoint_2d`` (exact2d) and ``centerpoint_3d`` (exact) return the centerpoint with its exact
Tukey depth, the guaranteed depth k = ceil(m/(d+1)) and, when no floating-point point of depth k
was found, a bound on the distance of the returned point to the real depth region D_k (the
rounding-level case, see ``ppadrc.dynamics.ROUNDING_TOL_REL``). Both scale the set with the shared
guard (``_scaling``); a set whose magnitudes span too far for an exact scaling (or holding NaN /
inf) returns depth ``SCALE_FAILED`` (-2) with violation inf and a NaN point.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._certify import _rational_or_box, norm_up, two_sum_err
from ._scaling import SCALE_FAILED, scale_xy, scaled_copy, unscale_point, upscale_bound
from .depth import _CD3, _CF3, _PERMS3, _PSIGNS3, depth2d_one, depth3d_one, depth3d_raw
from .exact2d import centerpoint2d_full
from .exact3d import exact3d_first, exact3d_rounding


@njit(cache=True)
def centerpoint_2d(buf, m, ws, idx, ang, half, nl, nr, px, py, out):
    """Centerpoint of buf[:m] (m x 2) into out; returns (exact depth, violation, scale, k).

    scale = max |coordinate| of the set; violation = 0 when depth >= k = ceil(m/3), else a
    rigorous upper bound on the distance from the point to D_k (``exact2d.centerpoint2d_full``);
    ``SCALE_FAILED`` with violation inf when the shared scaling guard rejects the set."""
    cert = np.empty((2, 2))
    dep, v, mx, k, _ = centerpoint_2d_certified(
        buf, m, ws, idx, ang, half, nl, nr, px, py, out, cert
    )
    return dep, v, mx, k


@njit(cache=True, inline="always")
def centerpoint_2d_certified(buf, m, ws, idx, ang, half, nl, nr, px, py, out, cert):
    """``centerpoint_2d`` that also returns its certificate: (depth, violation, scale, k, e).
    When the violation came from the double-double certificate, (cert[0] + cert[1]) * 2**e is
    a point of D_k (exact sum); cert is NaN otherwise."""
    k = (m + 2) // 3
    mx = 0.0
    for q in range(m):
        mx = max(mx, abs(buf[q, 0]), abs(buf[q, 1]))
    e, ok = scale_xy(buf, m, px, py)
    if not ok:
        out[:] = np.nan
        cert[:] = np.nan
        return SCALE_FAILED, math.inf, mx, k, 0
    qx, qy, dep, v = centerpoint2d_full(px, py, m, k, ws, idx, ang, half, nl, nr, cert)
    pt = np.empty(2)
    pt[0] = qx
    pt[1] = qy
    v = upscale_bound(v, e)
    if not unscale_point(pt, e, out):  # subnormal output: rounded, depth of the rounded point
        dep = depth2d_one(buf[:m], out[0], out[1])
        v = 0.0 if dep >= k else v + 2.0**-1073
    return dep, v, mx, k, e


@njit(cache=True)
def centerpoint_3d(buf, m, out):
    """Centerpoint of buf[:m] (m x 3) into out with the ``exact`` kernel; returns (exact depth,
    k = ceil(m/4), violation bound: 0 when depth >= k).

    The depth is always the exact Tukey depth of the returned point. Steps: the shared scaling guard
    (``SCALE_FAILED``, violation inf, NaN point when it rejects the set); a point repeated >= k
    times is returned first (as in 2-D; its exact depth is computed); the LP centre in the frame of
    the whole set (``exact3d_first``: ``exact3d_one`` without climbing); the zoomed LP on the
    cluster holding D_k with the rounding-level certificate (``exact3d_rounding``): if no double of
    depth >= k exists but the LP centre y (an exact sum of two doubles) is certified in D_k, the
    point is fl(y) and the violation is |fl(y) - y| (exact two-sum errors, rounded up: about half an
    ulp); otherwise the correctly rounded exact rational vertex of D_k nearest the LP centre with
    its exact distance rounded up (``_certify``); otherwise the centre of the bounding box of the m
    - k + 1 points nearest the median, with the distance to that box's farthest corner (D_k lies in
    their hull) as the violation. Every bound is rigorous.
    """
    cert = np.empty((2, 3))
    dep, k, viol, _ = centerpoint_3d_certified(buf, m, out, cert)
    return dep, k, viol


@njit(cache=True)
def centerpoint_3d_certified(buf, m, out, cert):
    """``centerpoint_3d`` that also returns its certificate: (depth, k, violation, e). When the
    violation came from the rounding-level certificate, (cert[0] + cert[1]) * 2**e (exact sum of
    doubles times a power of two) is a point of D_k; cert is NaN otherwise."""
    k = (m + 3) // 4
    cert[:] = np.nan
    P, e, ok = scaled_copy(buf, m)
    if not ok:
        out[:] = np.nan
        return SCALE_FAILED, k, math.inf, 0
    cf, cd, perms, psigns = _CF3.copy(), _CD3.copy(), _PERMS3.copy(), _PSIGNS3.copy()
    for i in range(m):
        mult = 0
        for j in range(m):
            if P[j, 0] == P[i, 0] and P[j, 1] == P[i, 1] and P[j, 2] == P[i, 2]:
                mult += 1
        if mult >= k:
            out[:] = buf[i]
            return depth3d_one(P, P[i].copy(), cf, cd, perms, psigns), k, 0.0, e
    pt, dep = exact3d_first(P, k)  # = exact3d_one(P, k, False, False) when dep >= k
    certified = False
    c2 = np.empty((2, 3))
    centre = np.empty(3)
    if dep < k:
        pt, dep, certified = exact3d_rounding(P, k, c2, centre)
    viol = 0.0
    if dep < k:
        if certified:
            err = np.empty(3)
            for c in range(3):
                pt[c], err[c] = two_sum_err(c2[0, c], c2[1, c])
                cert[0, c] = c2[0, c]
                cert[1, c] = c2[1, c]
            viol = norm_up(err[0], err[1], err[2])
        else:
            viol = _rational_or_box(P, m, k, centre, pt)
        dep = depth3d_one(P, pt, cf, cd, perms, psigns)
        if dep >= k:
            viol = 0.0
    viol = upscale_bound(viol, e)
    if not unscale_point(pt, e, out):  # subnormal output: rounded, depth of the rounded point
        dep = depth3d_raw(buf, m, out)
        viol = 0.0 if dep >= k else viol + 2.0**-1073
    return dep, k, viol, e


@njit(cache=True)
def local_scale(buf, m, k):
    """max |coordinate| over the m - k + 1 points of buf[:m] nearest the coordinate-wise median
    (Chebyshev distance): D_k lies in their hull, so this is the magnitude of the numbers a
    point of D_k is made of -- the natural scale of a rounding-level tolerance, unaffected by a
    far outlier (a Byzantine message at 2**400 would make max |buf| meaningless as a scale)."""
    d = buf.shape[1]
    med = np.empty(d)
    for c in range(d):
        med[c] = np.median(buf[:m, c])
    dist = np.empty(m)
    for q in range(m):
        dq = 0.0
        for c in range(d):
            dq = max(dq, abs(buf[q, c] - med[c]))
        dist[q] = dq
    order = np.argsort(dist)
    mx = 0.0
    for q in range(m - k + 1):
        for c in range(d):
            mx = max(mx, abs(buf[order[q], c]))
    return mx


@njit(cache=True)
def depth3_exact(buf, m, z):
    """Exact Tukey depth of z w.r.t. buf[:m] (shared scaling guard; ``SCALE_FAILED`` if it
    rejects the input)."""
    return depth3d_raw(buf, m, z)
