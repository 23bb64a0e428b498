"""Achieved depth of the returned points: exact where affordable, a certified bracket elsewhere.

Every achieved depth in a benchmark is proved, never estimated:

* ``"exact"``: :func:`ppadrc.geometry.depth.halfspace_depth` (exact integer Tukey depth), for
  d <= 4 and n <= ``depth_max_n[d]``;
* ``"certified_bounds"``: :func:`ppadrc.geometry.depth_bounds.depth_brackets` elsewhere (any d,
  any n): lower <= depth <= upper, both certified in exact arithmetic (disjoint simplices around
  the point below, one exactly counted closed halfspace above, exact when they meet, e.g. by the
  subset enumeration on small sets). Exact depth in d = 6 at n = 1000 is out of reach of any
  known algorithm (NP-hard with d part of the input; the best exact methods cost
  O(n^{d-1} log n) per point), hence brackets.

A summary carries both ends (``lower``, ``upper``: min / median, as counts and fractions of n),
how many points are exact, and the guarantee split three ways: certified below
(upper < g), certified at or above (lower >= g), undetermined (lower < g <= upper).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .spec import BenchSpec


def depth_method(spec: BenchSpec, n: int, d: int) -> tuple[str, str | None]:
    """("exact", None) when the exact depth is evaluated for (n, d), else
    ("certified_bounds", why the exact depth is out of reach)."""
    why = depth_skip_reason(spec, n, d)
    return ("exact", None) if why is None else ("certified_bounds", why)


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


def bracket_depths(
    points_list: list[np.ndarray],
    centres: list[np.ndarray],
    seed: int,
    exact_budget: int,
    target: int | None = None,
) -> tuple[list[int], list[int], list[Any]]:
    """Certified (lower, upper, brackets) of centres[k] in points_list[k] (deterministic in
    ``seed``; ``exact_budget``: subsets the exact enumeration may visit per point; ``target``:
    the cell's guarantee g, so that the group-depth lower bound tries larger groups while it is
    below g, ``depth_brackets``)."""
    from ..geometry.depth_bounds import depth_brackets

    out = [
        depth_brackets(p, c, seed=seed, exact_budget=exact_budget, target=target)[0]
        for p, c in zip(points_list, centres)
    ]
    return [b.lower for b in out], [b.upper for b in out], out


def _ends(values: list[int], n: int) -> dict[str, Any]:
    arr = np.asarray(values)
    return {
        "min": int(arr.min()),
        "median": float(np.median(arr)),
        "min_fraction": float(arr.min()) / n,
        "median_fraction": float(np.median(arr)) / n,
    }


def depth_summary(
    depths: list[int],
    n: int,
    d: int,
    guarantee: int | None,
    upper: list[int] | None = None,
    method: str = "exact",
    reason: str | None = None,
) -> dict[str, Any]:
    """Achieved depths beside g(n, d) and ceil(n/(d+1)).

    ``depths``: the exact depths, or (with ``upper``) the certified lower bounds, with
    ``upper`` the certified upper bounds. Where every point is exact the summary also has the
    plain ``min`` / ``median`` (``min_fraction`` / ``median_fraction``)."""
    lower = list(depths)
    upper = lower if upper is None else list(upper)
    cp = math.ceil(n / (d + 1))
    out: dict[str, Any] = {
        "method": method,
        "count": len(lower),
        "guarantee": guarantee,
        "guarantee_fraction": None if guarantee is None else guarantee / n,
        "centerpoint_depth": cp,
        "centerpoint_fraction": cp / n,
    }
    if reason is not None:
        out["exact_out_of_reach"] = reason
    if not lower:
        return out
    lo, hi = np.asarray(lower), np.asarray(upper)
    exact = lo == hi
    out.update(lower=_ends(lower, n), upper=_ends(upper, n), exact=int(exact.sum()))
    if exact.all():
        out.update(_ends(lower, n))
    if guarantee is not None:
        out.update(
            below_guarantee=int(np.sum(hi < guarantee)),
            at_or_above_guarantee=int(np.sum(lo >= guarantee)),
            undetermined_guarantee=int(np.sum((lo < guarantee) & (hi >= guarantee))),
        )
    out.update(
        below_centerpoint=int(np.sum(hi < cp)),
        undetermined_centerpoint=int(np.sum((lo < cp) & (hi >= cp))),
    )
    return out
