"""Order statistics for the numba kernels: in-place sort, median, stable argsort of a prefix.

Contract: ``sort_prefix(a, m)`` sorts a[:m] ascending in place; ``median_prefix(a, m)`` equals
``np.median(a[:m])`` for finite input (the middle order statistic, or the mean ``(lo + hi) / 2``
of the two middle ones, as numpy and numba compute it); ``argsort_prefix(a, m)`` is the stable
ascending order of a[:m] (ties by index). All three use the depth sweep's stable bottom-up
merge sort (``depth._merge_sort_keys``).

Why not ``np.sort`` / ``np.median`` / ``np.argsort`` inside ``@njit``: numba compiles its generic
quicksort / quickselect machinery (several nested functions per dtype and per sort kind) into every
kernel that uses them, seconds of cold-start compile time on the dynamics' path; these small loops
compile in a fraction of that and give the same values (the stable order is a fixed tie rule).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .depth import _merge_sort_keys


@njit(cache=True)
def _sorted_with_index(a, m):
    """(keys, index): a[:m] sorted ascending, stable, with the original positions (the depth
    sweep's merge sort, ``depth._merge_sort_keys``)."""
    k = np.empty(m)
    i = np.empty(m, dtype=np.int64)
    for q in range(m):
        k[q] = a[q]
        i[q] = q
    _merge_sort_keys(k, i, m)
    return k, i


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
