"""Run a benchmark spec: every (algorithm, d, n, distribution) cell, timed and depth-checked.

For each cell (n ascending within (algorithm, d, distribution)):

0. ``not_applicable`` if the registry refuses the dimension (d not in the algorithm's ``dims``):
   not a cell of that algorithm;
1. skipped, with the reason, if the registry refuses n (n > ``max_n``, or the algorithm raises
   ``ParameterError`` on the warm-up set, e.g. a cost limit inside it), if n is above the
   default grid's cap (``BenchSpec.cap``), or if a call at a smaller n of the same (algorithm,
   d, distribution) ran into ``call_timeout``; after a smaller n's call took >
   ``max_call_seconds`` (not across the method switch of ``exact`` / ``exact2d``,
   ``_method_switch``) the cell is a *probe*: its warm-up and one timed repeat only (``probe``
   says why), so its time and depth are measured at the cost of two calls;
2. one warm-up call on its own set (numba compilation, caches), timed and reported separately;
3. ``repeats`` timed calls (``time.perf_counter``), each on its own set with its own seed,
   stopped early (and said so) once they used repeats * max_call_seconds or one ran past
   ``call_timeout`` (interrupted, recorded as a timeout); a call raising
   ``DegenerateInputError`` is counted as a declared refusal and not in the time statistics;
4. the depth of every returned point (the warm-up call's point when no timed call returned
   one, ``depth_source``), exact (``halfspace_depth``) where affordable, else a
   certified bracket lower <= depth <= upper (``depth_bounds``; ``depth.method`` says which),
   min / median as fractions of n beside g(n, d)/n (with its probability) and ceil(n/(d+1))/n;
5. batched throughput where the algorithm has ``compute_batch``;
6. the guarantee check (:mod:`ppadrc.bench.guarantee`); a refuted cell gets a report.

The result is JSON-able, schema ``ppadrc.bench/v2``: v1 extended by cell status
``not_applicable``, ``depth.method`` / ``depth.lower`` / ``depth.upper`` / ``depth.exact``,
check status ``undetermined`` and ``guarantee_checks.undetermined`` (exact cells keep every v1
field).
"""

from __future__ import annotations

import dataclasses
import math
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import DegenerateInputError, ParameterError
from .cases import WARMUP, algorithm_seed, make_batch, make_points
from .depth_eval import (
    bracket_depths,
    depth_method,
    depth_skip_reason,
    depth_summary,
    exact_depths,
)
from .guarantee import check_bracket, report_filename, report_for
from .spec import BenchSpec, validate
from .timing import CallTimeout, summarize_times, timed, timed_limited

SCHEMA = "ppadrc.bench/v2"


def _resolve(spec: BenchSpec, extra: dict[str, Any] | None) -> dict[str, Any]:
    from ..geometry.registry import algorithms

    reg = algorithms()
    out = {}
    for name in spec.algorithm_names():
        out[name] = extra[name] if extra and name in extra else reg[name]
    return out


def _caller(alg: Any) -> Callable[[np.ndarray, int], np.ndarray]:
    """Call ``alg`` on one set with an int seed; registered algorithms go through the public
    ``centerpoint`` (validation included, ``verify=False``: the depth is evaluated apart)."""
    from ..geometry.registry import algorithms, centerpoint

    if algorithms().get(alg.name) is alg:
        return lambda pts, seed: centerpoint(pts, alg.name, rng=seed, verify=False).point

    def call(pts: np.ndarray, seed: int) -> np.ndarray:
        p, _ = alg.compute(pts, np.random.default_rng(seed))
        return np.asarray(p, dtype=np.float64).reshape(pts.shape[1])

    return call


def _method_switch(alg: Any, d: int) -> int | None:
    """The n above which a registry entry changes method (``exact``: ``exact.MAX_N[d]``,
    ``exact2d``: ``exact2d.KERNEL_MAX_N``), or None: a slow call at or below it says nothing
    about the cost above it, so ``max_call_seconds`` does not carry over the switch."""
    from ..geometry.registry import algorithms

    if algorithms().get(alg.name) is not alg:
        return None
    if alg.name == "exact" and d >= 2:
        from ..geometry.exact import MAX_N

        return MAX_N.get(d)
    if alg.name == "exact2d":
        from ..geometry.exact2d import KERNEL_MAX_N

        return KERNEL_MAX_N
    return None


def _not_applicable(alg: Any, d: int) -> str | None:
    if alg.dims is not None and d not in alg.dims:
        return f"registry: {alg.name!r} supports d in {list(alg.dims)}"
    return None


def _refusal(alg: Any, n: int, d: int) -> str | None:
    if alg.max_n is not None and n > alg.max_n:
        return f"registry: {alg.name!r} is limited to n <= {alg.max_n}"
    return None


def _batch(alg: Any, spec: BenchSpec, dist: str, n: int, d: int, per_call: float | None):
    """Batched throughput of one ``centerpoint_batch`` call, or why it was not measured."""
    from ..geometry.registry import algorithms, centerpoint_batch

    if alg.compute_batch is None:
        return {"status": "skipped", "reason": "no compute_batch"}, []
    why = depth_skip_reason(spec, n, d)
    if why is not None:  # ``centerpoint_batch`` returns exact depths: out of reach here
        return {"status": "skipped", "reason": f"batched depths are exact: {why}"}, []
    size = min(spec.batch_size, spec.batch_max_points // n)
    if per_call:  # keep the batch within about batch_seconds of per-call time
        size = min(size, int(spec.batch_seconds / per_call))
    if size < 2:
        return {"status": "skipped", "reason": "batch budget allows < 2 sets"}, []
    sets = make_batch(dist, n, d, spec.seed, size)
    registered = algorithms().get(alg.name) is alg

    def call(b):
        if registered:
            return centerpoint_batch(b, alg.name, rng=spec.seed)
        return alg.compute_batch(b, np.random.default_rng(spec.seed))

    limit = spec.call_timeout + 2 * spec.batch_seconds
    try:
        _, t_warm = timed_limited(lambda: call(sets[:2]), spec.warmup_timeout)
        (_, deps), t = timed_limited(lambda: call(sets), limit)
    except (ParameterError, DegenerateInputError) as exc:
        return {"status": "skipped", "reason": f"{type(exc).__name__}: {exc}"[:300]}, []
    except CallTimeout:
        return {"status": "skipped", "reason": f"batch call exceeded {limit} s"}, []
    out = {
        "status": "ok",
        "sets": size,
        "warmup_s": t_warm,
        "seconds": t,
        "sets_per_s": size / t if t > 0 else math.inf,
        "s_per_set": t / size,
        "speedup_vs_calls": (per_call / (t / size)) if per_call and t > 0 else None,
    }
    return out, [int(v) for v in np.asarray(deps)]


def run_cell(
    alg: Any, spec: BenchSpec, d: int, n: int, dist: str, first: bool = True
) -> tuple[dict[str, Any], dict[str, Any] | None, list[int]]:
    """Measure one cell: (cell JSON, worst (points, seed[, certificate]) or None, (lower, upper)
    certified depth bounds of every returned point, equal where exact).
    ``first``: the first cell of (algorithm, d) in the run, whose warm-up may compile numba
    kernels and gets ``warmup_timeout``; later warm-ups get ``call_timeout``."""
    cell: dict[str, Any] = {"algorithm": alg.name, "d": d, "n": n, "distribution": dist}
    g = int(alg.guarantee(n, d))
    cell.update(guarantee=g, guarantee_probability=alg.probability)
    call = _caller(alg)
    warm_limit = spec.warmup_timeout if first else spec.call_timeout
    cell["slowest_call_s"] = 0.0
    warm_point = None
    try:
        warm = make_points(dist, n, d, spec.seed, WARMUP)
        warm_point, cell["warmup_s"] = timed_limited(lambda: call(warm, 0), warm_limit)
    except ParameterError as exc:
        cell.update(status="skipped", skip_reason=f"algorithm refused: {exc}"[:300])
        return cell, None, ([], [])
    except DegenerateInputError:
        cell["warmup_s"] = None  # declared refusal on the warm-up set; the repeats still run
    except CallTimeout:
        cell.update(
            status="skipped",
            skip_reason=f"warm-up call exceeded {warm_limit} s (timeout)",
            timeouts=1,
            slowest_call_s=warm_limit,
        )
        return cell, None, ([], [])
    times, sets, seeds, centres = [], [], [], []
    degenerate: list[str] = []
    refusal_times: list[float] = []
    budget = spec.repeats * spec.max_call_seconds
    spent = 0.0
    for r in range(spec.repeats):
        pts = make_points(dist, n, d, spec.seed, r)
        seed = algorithm_seed(spec.seed, alg.name, dist, d, n, r)
        t0 = time.perf_counter()
        try:
            p, t = timed_limited(lambda pts=pts, seed=seed: call(pts, seed), spec.call_timeout)
        except DegenerateInputError as exc:
            degenerate.append(str(exc)[:200])
            t = time.perf_counter() - t0
            refusal_times.append(t)
            p = None
        except CallTimeout:
            cell["timeouts"] = 1
            cell["slowest_call_s"] = spec.call_timeout
            cell["stopped_early"] = f"repeat {r} exceeded call_timeout={spec.call_timeout} s"
            break
        spent += t
        cell["slowest_call_s"] = max(cell["slowest_call_s"], t)
        if p is not None:
            times.append(t)
            sets.append(pts)
            seeds.append(seed)
            centres.append(p)
        if spent > budget and r + 1 < spec.repeats:
            cell["stopped_early"] = f"after {r + 1} repeats: {spent:.3g} s > {budget:.3g} s"
            break
    cell.update(status="ok", time=summarize_times(times), degenerate=len(degenerate))
    if degenerate:
        cell["degenerate_example"] = degenerate[0]
        # time until the declared refusal (not in ``time``: no point was returned)
        cell["refusal_time"] = summarize_times(refusal_times)
    if not centres and warm_point is not None:
        # no timed call returned a point (timeouts, refusals): the warm-up call's point is
        # still an output of the algorithm on an input of the cell; its depth is evaluated
        sets, seeds, centres = [warm], [0], [np.asarray(warm_point, dtype=np.float64)]
        cell["depth_source"] = "warm-up call (no timed call returned a point)"
    method, why = depth_method(spec, n, d)
    lower: list[int] = []
    upper: list[int] = []
    worst = None
    if centres:
        if method == "exact":
            lower, t_depth = timed(lambda: exact_depths(sets, centres))
            upper = lower
            k = int(np.argmin(lower))
            worst = {"points": sets[k].tolist(), "seed": seeds[k]}
        else:
            budget = spec.bounds_exact_budget
            (lower, upper, brs), t_depth = timed(
                lambda: bracket_depths(sets, centres, spec.seed, budget, g)
            )
            k = int(np.argmin(upper))
            b = brs[k]
            worst = {
                "points": sets[k].tolist(),
                "seed": seeds[k],
                "certificate": {
                    "query": np.asarray(centres[k]).tolist(),
                    "halfspace": "{x : u.(x - query) >= 0}",
                    "u": None if b.direction is None else np.asarray(b.direction).tolist(),
                    "count": b.upper,
                    "lower": b.lower,
                },
            }
        cell["depth_eval_s"] = t_depth
    cell["depth"] = depth_summary(lower, n, d, g, upper, method, why)
    if not centres:
        cell["depth"]["skipped"] = (
            "no returned point: every timed call was a declared refusal (DegenerateInputError)"
            if degenerate and "timeouts" not in cell
            else "no returned point (the timed calls raised or timed out)"
        )
    batch, batch_depths = _batch(alg, spec, dist, n, d, cell["time"]["median_s"])
    if method != "exact":
        batch_depths = []  # the batch kernels' depths are exact, but keep one rule per cell
    cell["batch"] = batch
    if batch_depths:
        cell["batch"]["depth"] = depth_summary(batch_depths, n, d, g)
    return cell, worst, (lower + batch_depths, upper + batch_depths)


def run_bench(
    spec: BenchSpec,
    *,
    progress: bool = True,
    extra_algorithms: dict[str, Any] | None = None,
    reports_dir: str | None = None,
) -> dict[str, Any]:
    """Run every cell of ``spec`` plus the side-by-side ratios; return ``ppadrc.bench/v1`` JSON.

    ``extra_algorithms``: algorithm objects (``CenterpointAlgorithm``-like) by name, used in
    place of registry entries (tests). ``reports_dir``: where refuted cells' reports are written
    (``None``: kept in the result only).
    """
    from tqdm import tqdm

    from ..claims.report import write_report
    from .crosscheck import baseline_vs_batched, depth_vs_datadepth

    validate(spec, extra_algorithms)
    algs = _resolve(spec, extra_algorithms)
    grid = [
        (name, d, dist, n)
        for name in algs
        for d in spec.dims
        for dist in spec.distributions
        for n in sorted(spec.ns)
    ]
    total = len(grid) + len(spec.crosscheck) + len(spec.baseline)
    bar = tqdm(total=total, disable=not progress, desc="bench", unit="cell")
    cells, checks = [], []
    too_slow: dict[tuple[str, int, str], tuple[int, str]] = {}
    seen: set[tuple[str, int]] = set()
    t0 = time.perf_counter()
    for name, d, dist, n in grid:
        alg = algs[name]
        bar.set_postfix_str(f"{name} d={d} n={n} {dist}")
        na = _not_applicable(alg, d)
        if na is not None:
            cells.append(
                {
                    "algorithm": name,
                    "d": d,
                    "n": n,
                    "distribution": dist,
                    "status": "not_applicable",
                    "reason": na,
                }
            )
            bar.update()
            continue
        cap = spec.cap(name, d)
        slow_n, slow = too_slow.get((name, d, dist), (0, None))
        switch = _method_switch(alg, d)
        if slow is not None and switch is not None and slow_n <= switch < n:
            slow = None  # the slow call used the other method
        timed_out = slow is not None and slow.endswith("(timeout)")
        reason = (
            _refusal(alg, n, d)
            or (slow if timed_out else None)
            or (f"n > n_cap[{d}]={cap} (default grid, run time)" if cap and n > cap else None)
        )
        if reason is not None:
            cells.append(
                {
                    "algorithm": name,
                    "d": d,
                    "n": n,
                    "distribution": dist,
                    "status": "skipped",
                    "skip_reason": reason,
                }
            )
            bar.update()
            continue
        t_cell = time.perf_counter()
        cell_spec = spec if slow is None else dataclasses.replace(spec, repeats=1)
        cell, worst, bounds = run_cell(alg, cell_spec, d, n, dist, first=(name, d) not in seen)
        if slow is not None:
            cell["probe"] = f"one timed repeat only: {slow}"
        seen.add((name, d))
        # everything of the cell: warm-up, repeats, depth evaluation, batch
        cell["cell_s"] = time.perf_counter() - t_cell
        cells.append(cell)
        checks.append((alg, cell, worst, bounds))
        slowest = cell.get("slowest_call_s", 0.0)
        if slowest > spec.max_call_seconds:
            too_slow[(name, d, dist)] = (
                n,
                f"a call at n={n} already took {slowest:.3g} s > max_call_seconds="
                f"{spec.max_call_seconds}" + (" (timeout)" if cell.get("timeouts") else ""),
            )
        bar.update()
    # guarantee checks: Bonferroni over the randomized cells whose depths were evaluated
    k_random = sum(1 for alg, _, _, b in checks if alg.probability is not None and b[0])
    alpha_cell = spec.alpha / k_random if k_random else None
    refuted, undetermined = [], []
    for alg, cell, worst, (lower, upper) in checks:
        status, ev = check_bracket(lower, upper, cell["guarantee"], alg.probability, alpha_cell)
        cell["check"] = {"status": status}
        if ev is not None:
            cell["check"].update(margin=ev.margin, alpha=ev.alpha, trials=ev.n)
            cell["check"].update(
                certified_failures=ev.details["failures"],
                undetermined=ev.details["undetermined"],
            )
        if status == "undetermined":
            undetermined.append(_cell_id(cell))
        if status == "refuted":
            rep = report_for(alg, cell, ev, worst, spec.to_json())
            fname = report_filename(cell)
            cell["check"]["report"] = f"reports/{fname}"
            refuted.append({"cell": cell["check"]["report"], "report": rep})
            if reports_dir is not None:
                write_report(rep, f"{reports_dir}/{fname}")
    side: dict[str, list] = {"depth_vs_datadepth": [], "baseline_vs_batched": []}
    for d, n, q in spec.crosscheck:
        bar.set_postfix_str(f"data-depth d={d} n={n}")
        side["depth_vs_datadepth"].append(depth_vs_datadepth(d, n, q, spec.seed))
        bar.update()
    for name, d, n, sets in spec.baseline:
        bar.set_postfix_str(f"LP baseline vs {name} d={d} n={n}")
        side["baseline_vs_batched"].append(baseline_vs_batched(name, d, n, sets, spec.seed))
        bar.update()
    bar.close()
    return {
        "schema": SCHEMA,
        "spec": spec.to_json(),
        "algorithms": {name: _describe(a) for name, a in algs.items()},
        "cells": cells,
        "side_by_side": side,
        "guarantee_checks": {
            "alpha": spec.alpha,
            "randomized_cells": k_random,
            "alpha_per_randomized_cell": alpha_cell,
            "refuted": [r["cell"] for r in refuted],
            "undetermined": undetermined,
        },
        "refuted_reports": refuted,
        "wall_s": time.perf_counter() - t0,
        "machine": {"python": platform.python_version(), "processor": platform.machine()},
    }


def _cell_id(cell: dict[str, Any]) -> str:
    return f"{cell['algorithm']} d={cell['d']} n={cell['n']} {cell['distribution']}"


def _describe(alg: Any) -> dict[str, Any]:
    if hasattr(alg, "describe"):
        return alg.describe()
    return {"name": alg.name}
