"""Side-by-side ratios measured in the same run: exact depth against data-depth, and the
fast exact centerpoint kernels against the LP-per-call baseline.

* ``depth_vs_datadepth``: on the same Gaussian points and queries, the time of
  :func:`ppadrc.geometry.depth.halfspace_depth` over the time of data-depth's
  ``depth.model.multivariate.halfspace(queries, points, exact=True, method="recursive")``
  (``ratio`` < 1: ppadrc faster), and how many integer depths agree (data-depth returns depth / n;
  it is a speed reference, not the truth: it is not exact on near-degenerate queries, README).
  Needs the ``crosscheck`` extra (data-depth with the CPU build of torch); without it the rows
  say ``skipped``.
* ``baseline_vs_batched``: seconds per set of :func:`ppadrc.bench.baseline.lp_centerpoint`
  (one LP per set, median over a loop) over seconds per set of one ``centerpoint_batch`` call
  (warm-up excluded), with the exact depths of both.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .timing import summarize_times, timed


def _datadepth():
    try:
        from depth.model.multivariate import halfspace
    except Exception as exc:  # noqa: BLE001 - any import failure means the oracle is absent
        return None, f"data-depth not importable ({type(exc).__name__}: {exc})"
    return halfspace, None


def depth_vs_datadepth(d: int, n: int, queries: int, seed: int) -> dict[str, Any]:
    """One row: time of both exact depth implementations on the same input, and their ratio."""
    from ..geometry.depth import halfspace_depth

    row: dict[str, Any] = {"d": d, "n": n, "queries": queries}
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(7, d, n, queries)))
    pts, qs = rng.normal(size=(n, d)), rng.normal(size=(queries, d))
    halfspace_depth(pts[: d + 2], qs[:1])  # compile / load outside the timing
    ours, t_ours = timed(lambda: halfspace_depth(pts, qs))
    row["ppadrc_s"] = t_ours
    hs, why = _datadepth()
    if hs is None:
        row.update(status="skipped", reason=why)
        return row
    hs(qs[:1], pts[: d + 2], exact=True, method="recursive")
    theirs, t_dd = timed(lambda: hs(qs, pts, exact=True, method="recursive"))
    theirs = np.rint(np.asarray(theirs, dtype=np.float64) * n).astype(np.int64)
    row.update(
        status="ok",
        datadepth_s=t_dd,
        ratio=t_ours / t_dd if t_dd > 0 else math.inf,
        agree=int(np.sum(theirs == ours)),
    )
    return row


def baseline_vs_batched(algorithm: str, d: int, n: int, sets: int, seed: int) -> dict[str, Any]:
    """One row: LP-per-call baseline against the registry's batched kernel on Gaussian sets."""
    from ..errors import PPADRCError
    from ..geometry.depth import halfspace_depth
    from ..geometry.registry import centerpoint_batch
    from .baseline import lp_centerpoint

    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(8, d, n, sets)))
    batch = rng.normal(size=(sets, n, d))
    row: dict[str, Any] = {"algorithm": algorithm, "d": d, "n": n, "sets": sets}
    try:
        centerpoint_batch(batch[:2], algorithm)  # compile outside the timing
        (_, deps), t_batch = timed(lambda: centerpoint_batch(batch, algorithm))
    except PPADRCError as exc:
        row.update(status="skipped", reason=str(exc))
        return row
    k = math.ceil(n / (d + 1))
    n_lp = min(sets, 200)
    times, lp_deps = [], []
    for b in range(n_lp):
        p, t = timed(lambda b=b: lp_centerpoint(batch[b]))
        times.append(t)
        lp_deps.append(int(halfspace_depth(batch[b], p[None, :])[0]))
    lp = summarize_times(times)
    per_set = t_batch / sets
    row.update(
        status="ok",
        batched_s_per_set=per_set,
        batched_sets_per_s=sets / t_batch,
        batched_min_depth=int(np.min(deps)),
        baseline_sets=n_lp,
        baseline_s_per_set=lp["median_s"],
        baseline_time=lp,
        baseline_min_depth=int(min(lp_deps)),
        baseline_below_centerpoint=int(sum(v < k for v in lp_deps)),
        centerpoint_depth=k,
        ratio=lp["median_s"] / per_set,
    )
    return row
