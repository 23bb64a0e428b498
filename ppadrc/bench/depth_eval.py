"""Exact depth of the returned points, and whether a cell can afford it.

Every achieved depth in a benchmark is :func:`ppadrc.geometry.depth.halfspace_depth` (exact
integer Tukey depth), never an estimate. Where it is not computed the cell says why.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .spec import BenchSpec


def depth_skip_reason(spec: BenchSpec, n: int, d: int) -> str | None:
    """Why the exact depth of a returned point is not evaluated for (n, d), or None."""
    limit = spec.depth_max_n.get(d)
    if limit is None:
        if d > 4:
            return f"exact depth is implemented for d <= 4 (halfspace_depth); d={d}"
        return f"no depth_max_n entry for d={d}"
    if n > limit:
        cost = "O(n log n)" if d <= 2 else f"O(n^{d - 1} log n)"
        return f"n={n} > depth_max_n[{d}]={limit} (exact depth costs {cost} per query)"
    return None


def exact_depths(points_list: list[np.ndarray], centres: list[np.ndarray]) -> list[int]:
    """Exact Tukey depth of centres[k] in points_list[k], as integer counts."""
    from ..geometry.depth import halfspace_depth

    return [int(halfspace_depth(p, c[None, :])[0]) for p, c in zip(points_list, centres)]


def depth_summary(depths: list[int], n: int, d: int, guarantee: int | None) -> dict[str, Any]:
    """min / median achieved depth (counts and fractions of n) beside g(n, d) and
    ceil(n/(d+1))."""
    cp = math.ceil(n / (d + 1))
    out: dict[str, Any] = {
        "count": len(depths),
        "guarantee": guarantee,
        "guarantee_fraction": None if guarantee is None else guarantee / n,
        "centerpoint_depth": cp,
        "centerpoint_fraction": cp / n,
    }
    if depths:
        arr = np.asarray(depths)
        out.update(
            min=int(arr.min()),
            median=float(np.median(arr)),
            min_fraction=float(arr.min()) / n,
            median_fraction=float(np.median(arr)) / n,
            below_guarantee=None if guarantee is None else int(np.sum(arr < guarantee)),
            below_centerpoint=int(np.sum(arr < cp)),
        )
    return out
