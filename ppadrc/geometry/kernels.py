"""Per-set centerpoint kernels used by the dynamics (numba): one received set -> s_i(t).

``centerpoint_2d`` (exact2d) and ``centerpoint_3d`` (exact) return the centerpoint with its exact
Tukey depth, the guaranteed depth k = ceil(m/(d+1)) and, when no floating-point point of depth k
exists, a bound on the distance of the returned point to the real depth region D_k (the
rounding-level case, see ``ppadrc.dynamics.ROUNDING_TOL_REL``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .depth import _CD3, _CF3, _PERMS3, _PSIGNS3, depth3d_one
from .exact import exact3d_padded, exact3d_zoomed
from .exact2d import centerpoint2d_one


@njit(cache=True)
def centerpoint_2d(buf, m, ws, idx, ang, half, nl, nr, px, py, out):
    """Centerpoint of buf[:m] (m x 2) into out; returns (exact depth, violation, scale, k)."""
    mx = 0.0
    for q in range(m):
        mx = max(mx, abs(buf[q, 0]), abs(buf[q, 1]))
    e = 0
    if mx > 0.0:
        e = math.frexp(mx)[1]
    for q in range(m):
        px[q] = np.ldexp(buf[q, 0], -e)
        py[q] = np.ldexp(buf[q, 1], -e)
    k = (m + 2) // 3
    qx, qy, dep, v = centerpoint2d_one(px, py, m, k, ws, idx, ang, half, nl, nr)
    out[0] = np.ldexp(qx, e)
    out[1] = np.ldexp(qy, e)
    return dep, np.ldexp(v, e), mx, k


@njit(cache=True)
def centerpoint_3d(buf, m, out):
    """Centerpoint of buf[:m] (m x 3) into out with the ``exact`` kernel; returns (exact depth,
    k = ceil(m/4), violation bound: 0 when depth >= k). A point repeated >= k times is returned
    exactly first (as in 2-D)."""
    k = (m + 3) // 4
    for i in range(m):
        mult = 0
        for j in range(m):
            if buf[j, 0] == buf[i, 0] and buf[j, 1] == buf[i, 1] and buf[j, 2] == buf[i, 2]:
                mult += 1
        if mult >= k:
            out[:] = buf[i]
            return mult, k, 0.0
    dep = exact3d_padded(buf, m, k, False, False, out)
    if dep >= k:
        return dep, k, 0.0
    # Rare: the set collapsed to a tiny cluster plus far outliers, below the LP tolerance of the
    # default unit scaling. Re-solve with the LP zoomed on the cluster (verified exactly).
    mx = 0.0
    for q in range(m):
        for c in range(3):
            mx = max(mx, abs(buf[q, c]))
    e = math.frexp(mx)[1] if mx > 0.0 else 0
    P = np.empty((m, 3))
    for q in range(m):
        for c in range(3):
            P[q, c] = math.ldexp(buf[q, c], -e)
    pt, dz = exact3d_zoomed(P, k, False, True)
    if dz >= k:
        for c in range(3):
            out[c] = math.ldexp(pt[c], e)
        return dz, k, 0.0
    # No double found in D_k. D_k lies in the hull of ANY m - k + 1 of the points, in particular
    # of the m - k + 1 nearest the median: the centre of their bounding box is within its
    # diagonal of D_k. Returned with that distance as the (rigorous) violation bound.
    med = np.empty(3)
    for c in range(3):
        med[c] = np.median(buf[:m, c])
    dist = np.empty(m)
    for q in range(m):
        dist[q] = max(abs(buf[q, 0] - med[0]), abs(buf[q, 1] - med[1]), abs(buf[q, 2] - med[2]))
    order = np.argsort(dist)
    diag = 0.0
    for c in range(3):
        lo = buf[order[0], c]
        hi = lo
        for q in range(m - k + 1):
            lo = min(lo, buf[order[q], c])
            hi = max(hi, buf[order[q], c])
        out[c] = 0.5 * (lo + hi)
        diag += (hi - lo) ** 2
    return depth3_exact(buf, m, out), k, 2.0 * math.sqrt(diag)


@njit(cache=True)
def depth3_exact(buf, m, z):
    """Exact Tukey depth of z w.r.t. buf[:m] (power-of-two scaling as in ``depth._prepare``)."""
    mx = 0.0
    for q in range(m):
        for c in range(3):
            mx = max(mx, abs(buf[q, c]))
    for c in range(3):
        mx = max(mx, abs(z[c]))
    e = math.frexp(mx)[1] if mx > 0.0 else 0
    P = np.empty((m, 3))
    for q in range(m):
        for c in range(3):
            P[q, c] = math.ldexp(buf[q, c], -e)
    zz = np.empty(3)
    for c in range(3):
        zz[c] = math.ldexp(z[c], -e)
    return depth3d_one(P, zz, _CF3.copy(), _CD3.copy(), _PERMS3.copy(), _PSIGNS3.copy())
