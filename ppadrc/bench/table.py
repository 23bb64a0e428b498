"""Markdown rendering of a ``ppadrc.bench/v1`` result (``bench.md``)."""

from __future__ import annotations

from typing import Any


def _f(v: Any, fmt: str = ".3g") -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return format(v, fmt)
    return str(v)


def _time(t: dict[str, Any] | None) -> str:
    if not t or t.get("median_s") is None:
        return "–"
    return f"{t['median_s']:.3g} ({t['iqr_s']:.2g})"


def _depth_cell(dep: dict[str, Any], key: str) -> str:
    """'0.451' (exact) or '[0.139, 0.451]' (certified bracket: lower and upper ends)."""
    lo, hi = dep.get("lower"), dep.get("upper")
    if not lo or not hi:
        return "–"
    a, b = lo[f"{key}_fraction"], hi[f"{key}_fraction"]
    return _f(a) if a == b else f"[{_f(a)}, {_f(b)}]"


def cell_rows(result: dict[str, Any]) -> list[str]:
    head = (
        "| algorithm | d | n | distribution | s/call median (IQR) | warm-up s | batched sets/s | "
        "depth | min depth/n | median depth/n | g/n (p) | ⌈n/(d+1)⌉/n | check |"
    )
    lines = [head, "|" + "---|" * 13]
    na: dict[tuple[str, int], tuple[int, str]] = {}
    for c in result["cells"]:
        if c["status"] == "not_applicable":
            k = (c["algorithm"], c["d"])
            na[k] = (na.get(k, (0, ""))[0] + 1, c["reason"])
            continue
        if c["status"] == "skipped":
            lines.append(
                f"| {c['algorithm']} | {c['d']} | {c['n']} | {c['distribution']} | skipped: "
                f"{c['skip_reason']} | | | | | | | | |"
            )
            continue
        dep = c.get("depth", {})
        b = c.get("batch", {})
        p = c.get("guarantee_probability")
        g = f"{_f(dep.get('guarantee_fraction'))}" + (f" ({p})" if p is not None else "")
        chk = c.get("check", {})
        check = chk.get("status", "–")
        if check == "refuted":
            check = f"**refuted** ({c['check']['report']})"
        elif check == "undetermined":
            check = f"undetermined ({chk.get('undetermined')} of {chk.get('trials')} points)"
        if dep.get("skipped"):
            check = f"unchecked: {dep['skipped']}"
        if c.get("degenerate"):
            check += f"; {c['degenerate']} declared DegenerateInputError"
        if c.get("depth_source"):
            check += "; depth of the warm-up call's point (no timed call returned one)"
        if c.get("probe"):
            check += "; probe (one timed repeat: a smaller n was slow)"
        method = dep.get("method", "–") if dep.get("count") else "–"
        if method == "certified_bounds":
            if dep.get("exact") == dep["count"]:
                method = "exact (bounds met)"
            else:
                method = f"bracket ({dep.get('exact', 0)}/{dep['count']} exact)"
        rate = _f(b.get("sets_per_s")) if b.get("status") == "ok" else "–"
        t_call = _time(c.get("time"))
        if t_call == "–" and c.get("refusal_time"):
            t_call = f"refused: {_time(c['refusal_time'])}"
        lines.append(
            f"| {c['algorithm']} | {c['d']} | {c['n']} | {c['distribution']} "
            f"| {t_call} | {_f(c.get('warmup_s'))} | {rate} | {method} "
            f"| {_depth_cell(dep, 'min')} | {_depth_cell(dep, 'median')} | {g} "
            f"| {_f(dep.get('centerpoint_fraction'))} | {check} |"
        )
    if na:
        lines += ["", "Not applicable (not cells of that algorithm):", ""]
        for (name, d), (count, why) in sorted(na.items()):
            lines.append(f"- {name}, d = {d}: {why} ({count} grid points)")
    return lines


def to_markdown(result: dict[str, Any], exponents: list[dict[str, Any]] | None = None) -> str:
    spec = result["spec"]
    lines = [
        "# ppadrc bench",
        "",
        f"Schema `{result['schema']}`; seed {spec['seed']}, {spec['repeats']} repeats per cell; "
        f"wall time {result['wall_s']:.1f} s. Times are wall-clock seconds per call "
        "(time.perf_counter; median and interquartile range over the repeats, warm-up call "
        "apart). Depths are Tukey depths of the returned points as fractions of n: exact "
        "(halfspace_depth) where affordable, else a certified bracket [lower, upper] "
        "(depth_bounds: disjoint verified simplices around the point or, in d <= 4, exact "
        "depths summed over a partition into small groups, below; one exactly counted closed "
        "halfspace above; column 'depth' says which and how many points are exact).",
        "",
        "## Side by side",
        "",
        "| exact depth | d | n | queries | ppadrc s | data-depth s | ratio ppadrc/data-depth "
        "| agree |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in result["side_by_side"]["depth_vs_datadepth"]:
        if r["status"] != "ok":
            lines.append(
                f"| halfspace_depth | {r['d']} | {r['n']} | {r['queries']} | "
                f"{_f(r['ppadrc_s'])} | skipped: {r['reason']} | | |"
            )
            continue
        lines.append(
            f"| halfspace_depth | {r['d']} | {r['n']} | {r['queries']} | {_f(r['ppadrc_s'])} | "
            f"{_f(r['datadepth_s'])} | {_f(r['ratio'])} | {r['agree']}/{r['queries']} |"
        )
    lines += [
        "",
        "| exact centerpoint | d | n | sets | LP-per-call s/set | batched s/set | ratio LP/batched "
        "| min depth LP / batched (⌈n/(d+1)⌉) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in result["side_by_side"]["baseline_vs_batched"]:
        if r["status"] != "ok":
            lines.append(
                f"| {r['algorithm']} | {r['d']} | {r['n']} | {r['sets']} | skipped: "
                f"{r['reason']} | | | |"
            )
            continue
        lines.append(
            f"| {r['algorithm']} | {r['d']} | {r['n']} | {r['sets']} | "
            f"{_f(r['baseline_s_per_set'])} | {_f(r['batched_s_per_set'])} | {_f(r['ratio'])} | "
            f"{r['baseline_min_depth']} ({r['baseline_below_centerpoint']} of "
            f"{r['baseline_sets']} below) / {r['batched_min_depth']} ({r['centerpoint_depth']}) |"
        )
    gc = result["guarantee_checks"]
    lines += [
        "",
        "## Guarantee checks",
        "",
        "Deterministic guarantees: a returned point whose depth is certified below g(n, d) "
        "(exact depth, or upper bound < g) refutes; a point with lower < g <= upper is "
        "undetermined. Randomized: exact binomial test on the certified failures and, "
        "conservatively, on certified + undetermined ones (refuted only by certified failures, "
        f"consistent only if the conservative count passes), α = {gc['alpha']} over the run, "
        f"Bonferroni over {gc['randomized_cells']} cells "
        f"(α = {_f(gc['alpha_per_randomized_cell'])} each).",
        "",
        ("Refuted cells: " + ", ".join(gc["refuted"])) if gc["refuted"] else "No cell refuted.",
        "",
        ("Undetermined cells: " + ", ".join(gc.get("undetermined", [])))
        if gc.get("undetermined")
        else "No cell undetermined.",
    ]
    if exponents:
        lines += [
            "",
            "## Time exponents (log–log fit of s/call against n)",
            "",
            "| algorithm | d | distribution | fitted exponent | points | theoretical (registry "
            "complexity) |",
            "|---|---|---|---|---|---|",
        ]
        for e in exponents:
            lines.append(
                f"| {e['algorithm']} | {e['d']} | {e['distribution']} | {_f(e['fitted'])} | "
                f"{e['points']} | {_f(e['theoretical'])} ({e['complexity']}) |"
            )
    lines += ["", "## Cells", "", *cell_rows(result), ""]
    return "\n".join(lines)
