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


def cell_rows(result: dict[str, Any]) -> list[str]:
    head = (
        "| algorithm | d | n | distribution | s/call median (IQR) | warm-up s | batched sets/s | "
        "min depth/n | median depth/n | g/n (p) | ⌈n/(d+1)⌉/n | check |"
    )
    lines = [head, "|" + "---|" * 12]
    for c in result["cells"]:
        if c["status"] == "skipped":
            lines.append(
                f"| {c['algorithm']} | {c['d']} | {c['n']} | {c['distribution']} | skipped: "
                f"{c['skip_reason']} | | | | | | | |"
            )
            continue
        dep = c.get("depth", {})
        b = c.get("batch", {})
        p = c.get("guarantee_probability")
        g = f"{_f(dep.get('guarantee_fraction'))}" + (f" ({p})" if p is not None else "")
        check = c.get("check", {}).get("status", "–")
        if check == "refuted":
            check = f"**refuted** ({c['check']['report']})"
        if dep.get("skipped"):
            check = f"unchecked: {dep['skipped']}"
        if c.get("degenerate"):
            check += f"; {c['degenerate']} declared DegenerateInputError"
        rate = _f(b.get("sets_per_s")) if b.get("status") == "ok" else "–"
        lines.append(
            f"| {c['algorithm']} | {c['d']} | {c['n']} | {c['distribution']} "
            f"| {_time(c.get('time'))} | {_f(c.get('warmup_s'))} | {rate} "
            f"| {_f(dep.get('min_fraction'))} | {_f(dep.get('median_fraction'))} | {g} "
            f"| {_f(dep.get('centerpoint_fraction'))} | {check} |"
        )
    return lines


def to_markdown(result: dict[str, Any], exponents: list[dict[str, Any]] | None = None) -> str:
    spec = result["spec"]
    lines = [
        "# ppadrc bench",
        "",
        f"Schema `{result['schema']}`; seed {spec['seed']}, {spec['repeats']} repeats per cell; "
        f"wall time {result['wall_s']:.1f} s. Times are wall-clock seconds per call "
        "(time.perf_counter; median and interquartile range over the repeats, warm-up call "
        "apart). Depths are exact Tukey depths of the returned points as fractions of n.",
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
        f"Deterministic guarantees: any returned point below g(n, d) refutes (exact). Randomized: "
        f"exact binomial test, α = {gc['alpha']} over the run, Bonferroni over "
        f"{gc['randomized_cells']} cells (α = {_f(gc['alpha_per_randomized_cell'])} each).",
        "",
        ("Refuted cells: " + ", ".join(gc["refuted"])) if gc["refuted"] else "No cell refuted.",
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
