"""The registry of reproduce targets and :func:`reproduce` (``ppadrc reproduce``).

Every figure of the paper's results has a target (``ppadrc reproduce --list``); each writes
``OUT/<name>.png`` and ``OUT/<name>.svg`` and returns a ``ppadrc.figure/v1`` record: the
scenario(s), seed, number of runs and iterations it used, every number the paper reports for
that figure beside ours, and the ways ours differ and why. :func:`reproduce` runs the selected
targets and writes their records to ``OUT/reproduce.json`` (merged with the records already
there, by name) and a Markdown table ``OUT/reproduce.md``.

Simulations are cached in ``OUT/.cache`` (checkpoints of :func:`ppadrc.montecarlo.simulate`):
targets sharing a scenario compute it once, and an interrupted reproduction resumes.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..io import atomic_write_text, dumps
from . import hulls, mahalanobis, privacy, states
from ._common import Context, FigureResult, fmt, readable, require_matplotlib

SCHEMA = "ppadrc.reproduce/v1"


@dataclass(frozen=True)
class Target:
    name: str
    func: Callable[[Context], FigureResult]
    paper_figure: str
    description: str
    simulates: str


_LIST = (
    Target(
        "hulls-abc",
        hulls.hulls_abc,
        "Fig. 1 (fig:conv_compare)",
        "hulls A, B, C of Definition 10 on the paper's six-point example; D_H(B, C) vs r",
        "none",
    ),
    Target(
        "hulls-abd",
        hulls.hulls_abd,
        "Fig. 2 (fig:axis-para)",
        "A, B and the box D of Theorem 3's proof",
        "none",
    ),
    Target(
        "rho-surface", privacy.rho_surface, "Fig. 3 (fig:cgp)", "ρ of Theorem 4 over (λ, υ)", "none"
    ),
    Target(
        "initial-2d",
        states.initial_2d,
        "Fig. 4(a) (fig:initial)",
        "2-D initial states and the normal hull",
        "none",
    ),
    Target(
        "final-2d",
        states.final_2d,
        "Fig. 4(b) (fig:converge_gau)",
        "2-D final values and their sample mean",
        "paper-2d",
    ),
    Target(
        "hausdorff-2d",
        hulls.hausdorff_2d,
        "Fig. 5 (fig:pr)",
        "2-D hull C (r = 0.3) and P{ξ ∈ C} vs r, three noise cases, sim vs theory",
        "paper-2d-partial × 3 noise cases",
    ),
    Target(
        "mahalanobis-2d",
        mahalanobis.mahalanobis_2d,
        "Fig. 6 (fig:madis)",
        "2-D Mahalanobis ellipses χ = 2..5 and P{D_M² <= χ}, sim vs theory",
        "paper-2d × 3 noise cases",
    ),
    Target(
        "initial-3d",
        states.initial_3d,
        "Fig. 7(a) (fig:3dinitial)",
        "3-D initial states and the normal hull",
        "none",
    ),
    Target(
        "final-3d",
        states.final_3d,
        "Fig. 7(b) (fig:convergence_3d)",
        "3-D final values and their sample mean",
        "paper-3d",
    ),
    Target(
        "hausdorff-3d",
        hulls.hausdorff_3d,
        "Fig. 8 (fig:three_hausdorff)",
        "3-D hull C (r = 0.3) and P{ξ ∈ C} vs r, three noise cases, sim vs theory",
        "paper-3d with noise on x_1 × 3 noise cases",
    ),
    Target(
        "mahalanobis-3d",
        mahalanobis.mahalanobis_3d,
        "Fig. 9 (fig:three_mahalabinos)",
        "3-D Mahalanobis ellipsoid χ = 3 and P{D_M² <= χ}, sim vs theory",
        "paper-3d × 3 noise cases",
    ),
    Target(
        "privacy",
        privacy.privacy,
        "Fig. 10 and Section VI-C",
        "two initial configurations, their final values, D_α estimate vs the bound",
        "paper-privacy and its x̄₀′",
    ),
)
TARGETS: dict[str, Target] = {t.name: t for t in _LIST}


def target_names() -> list[str]:
    return [t.name for t in _LIST]


def describe_targets() -> list[dict[str, str]]:
    return [
        {
            "name": t.name,
            "paper_figure": t.paper_figure,
            "description": t.description,
            "simulates": t.simulates,
        }
        for t in _LIST
    ]


def select(figure: str) -> list[str]:
    """``"all"`` or comma-separated target names, in registry order; ParameterError naming
    ``figure`` for an unknown name."""
    if not isinstance(figure, str) or not figure.strip():
        raise ParameterError("figure", f"give 'all' or target names; targets: {target_names()}")
    if figure.strip() == "all":
        return target_names()
    names = [s.strip() for s in figure.split(",") if s.strip()]
    for s in names:
        if s not in TARGETS:
            raise ParameterError(
                "figure", f"unknown target {s!r}; targets: {target_names()} (or 'all')"
            )
    return [n for n in target_names() if n in names]


def load_records(out: str | Path) -> dict[str, Any] | None:
    """``OUT/reproduce.json`` if it exists and is readable (None otherwise)."""
    p = Path(out) / "reproduce.json"
    if not p.is_file():
        return None
    try:
        doc = json.loads(p.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ParameterError("figures", f"{p} is not readable JSON ({exc})") from None
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        raise ParameterError("figures", f"{p} is not a {SCHEMA} document")
    return doc


def reproduce(
    figure: str = "all",
    out: str | Path = "out/reproduce",
    *,
    seed: int = 0,
    runs: int | None = None,
    iterations: int | None = None,
    workers: int | None = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Run the selected targets (see the module docstring); returns the ``ppadrc.reproduce/v1``
    document of this invocation (its ``figures`` are the targets just run)."""
    require_matplotlib()
    names = select(figure)
    ctx = Context(
        Path(out), seed=seed, runs=runs, iterations=iterations, workers=workers, progress=progress
    )
    t0 = time.perf_counter()
    records = []
    for k, name in enumerate(names):
        if progress:
            print(f"reproduce [{k + 1}/{len(names)}] {name} ...", file=sys.stderr, flush=True)
        rec = TARGETS[name].func(ctx).to_json()
        records.append(rec)
        _merge(ctx.out, rec)
        if progress:
            print(
                f"reproduce [{k + 1}/{len(names)}] {name}: {rec['wall_time_s']:.1f} s "
                f"({rec['status']})",
                file=sys.stderr,
                flush=True,
            )
    return {
        "schema": SCHEMA,
        "figure": figure,
        "seed": seed,
        "runs": runs,
        "iterations": iterations,
        "out": str(ctx.out),
        "wall_time_s": round(time.perf_counter() - t0, 3),
        "figures": records,
        "index": str(ctx.out / "reproduce.json"),
    }


def _merge(out: Path, rec: dict[str, Any]) -> None:
    doc = load_records(out) or {"schema": SCHEMA, "figures": []}
    figs = {f["name"]: f for f in doc["figures"]}
    figs[rec["name"]] = rec
    order = target_names()
    doc["figures"] = sorted(
        figs.values(), key=lambda f: order.index(f["name"]) if f["name"] in order else len(order)
    )
    atomic_write_text(out / "reproduce.json", dumps(doc) + "\n")
    atomic_write_text(out / "reproduce.md", records_markdown(doc["figures"]))
    readable(out / "reproduce.json")
    readable(out / "reproduce.md")


def records_markdown(figures: list[dict[str, Any]]) -> str:
    """Markdown: per figure its settings, the paper-vs-ours table and the differences."""
    lines = ["# Reproduced figures", ""]
    for f in figures:
        lines += [f"## `{f['name']}` — {f['title']}", ""]
        lines.append(f"{f['paper_figure']}; status **{f['status']}**; " + _settings(f))
        lines += ["", f"![{f['name']}]({Path(f['files'].get('png', '')).name})", ""]
        if f["numbers"]:
            lines += ["| quantity | paper | ours | note |", "|---|---|---|---|"]
            for n in f["numbers"]:
                lines.append(
                    f"| {n['quantity']} | {fmt(n['paper'])} | {fmt(n['ours'])} | {n['note']} |"
                )
            lines.append("")
        for d in f["differences"]:
            lines.append(f"- {d}")
        lines.append("")
    return "\n".join(lines)


def _settings(f: dict[str, Any]) -> str:
    scs = ", ".join(s["name"] for s in f["scenarios"])
    if f["runs"] is None:
        return f"data: {scs} (no simulation)."
    return f"scenario {scs}; seed {f['seed']}; {f['runs']} runs × {f['iterations']} iterations."
