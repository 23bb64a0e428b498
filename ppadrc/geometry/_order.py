"""Order statistics for the numba kernels: in-place sort, median, stable argsort of a prefix.

Contract: ``sort_prefix(a, m)`` sorts a[:m] ascending in place; ``median_prefix(a, m)`` equals
``np.median(a[:m])`` for finite input (the middle order statistic, or the mean ``(lo + hi) / 2``
of the two middle ones, as numpy and numba compute it); ``argsort_prefix(a, m)`` is the stable
ascending order of a[:m] (ties by index). All three are bottom-up merge sorts.

Why not ``np.sort`` / ``np.median`` / ``np.argsort`` inside ``@njit``: numba compiles its generic
quicksort / quickselect machinery (several nested functions per dtype and per sort kind) into every
kernel that uses them, seconds of cold-start compile time on the dynamics' path; these small loops
compile in a fraction of that and give the same values (the stable order is a fixed tie rule).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _merge_pass(src_k, src_i, dst_k, dst_i, m, width):
    lo = 0
    while lo < m:
        mid = min(lo + width, m)
        hi = min(lo + 2 * width, m)
        a = lo
        b = mid
        k = lo
        while k < hi:
            if b >= hi or (a < mid and not src_k[b] < src_k[a]):
                dst_k[k] = src_k[a]
                dst_i[k] = src_i[a]
                a += 1
            else:
                dst_k[k] = src_k[b]
                dst_i[k] = src_i[b]
                b += 1
            k += 1
        lo += 2 * width


@njit(cache=True)
def _sorted_with_index(a, m):
    """(keys, index): a[:m] sorted ascending, stable, with the original positions."""
    k0 = np.empty(m)
    i0 = np.empty(m, dtype=np.int64)
    for q in range(m):
        k0[q] = a[q]
        i0[q] = q
    k1 = np.empty(m)
    i1 = np.empty(m, dtype=np.int64)
    width = 1
    while width < m:
        _merge_pass(k0, i0, k1, i1, m, width)
        k0, k1 = k1, k0
        i0, i1 = i1, i0
        width *= 2
    return k0, i0


@njit(cache=True)
def sort_prefix(a, m):
    """Sort a[:m] ascending in place."""
    k, _ = _sorted_with_index(a, m)
    for q in range(m):
        a[q] = k[q]


@njit(cache=True)
def argsort_prefix(a, m):
    """Stable ascending order of a[:m] (ties in index order), as an int64 array of length m."""
    _, i = _sorted_with_index(a, m)
    return i


@njit(cache=True)
def median_prefix(a, m):
    """np.median(a[:m]) for finite a (NaN for m = 0)."""
    if m == 0:
        return np.nan
    k, _ = _sorted_with_index(a, m)
    h = m >> 1
    if m & 1 == 0:
        return (k[h - 1] + k[h]) / 2
    return k[h]
