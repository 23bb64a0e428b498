"""Verdict reports: JSON (schema ``ppadrc.report/v1``, never pickle), a Markdown twin, replay.

A report holds everything needed to re-run its check: the claim id and statement, the case
(full scenario as data, seeds, run-index ranges), the parameters chosen on the exploration
runs, the level α, the evidence, and the package versions. :func:`replay` re-runs the
exploration and the confirmation and states whether the evidence is reproduced bit for bit.
"""

from __future__ import annotations

import datetime as _dt
import json
import platform
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..io import atomic_write_text
from .base import Verdict, _jsonable

SCHEMA = "ppadrc.report/v1"


def versions() -> dict[str, str]:
    import numba
    import numpy
    import scipy

    from .. import __version__

    return {
        "ppadrc": __version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "python": platform.python_version(),
    }


def make_report(
    claim,
    verdict: Verdict,
    case: dict[str, Any],
    params: dict[str, Any],
    alpha: float,
    context: dict[str, Any] | None = None,
) -> dict[str, Any]:
    return {
        "schema": SCHEMA,
        "claim": claim.describe(),
        "verdict": verdict.to_json(),
        "case": _jsonable(case),
        "params": _jsonable(params),
        "alpha": alpha,
        "context": _jsonable(context or {}),
        "versions": versions(),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }


def load_report(path: str | Path) -> dict[str, Any]:
    """Read and validate a report; ParameterError naming ``report`` otherwise."""
    p = Path(path)
    if not p.is_file():
        raise ParameterError("report", f"{p} does not exist")
    try:
        data = json.loads(p.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ParameterError("report", f"{p} is not valid JSON: {exc}") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        got = data.get("schema") if isinstance(data, dict) else type(data).__name__
        raise ParameterError("report", f"{p}: expected schema {SCHEMA!r}; got {got!r}")
    for key in ("claim", "verdict", "case", "params", "alpha"):
        if key not in data:
            raise ParameterError("report", f"{p}: missing field {key!r}")
    if not isinstance(data["claim"], dict) or "id" not in data["claim"]:
        raise ParameterError("report", f"{p}: field 'claim' has no 'id'")
    return data


def write_report(report: dict[str, Any], path: str | Path) -> Path:
    """Write ``path`` (JSON) and its Markdown twin ``path.with_suffix('.md')`` atomically."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(p, json.dumps(report, indent=1, sort_keys=True, allow_nan=False) + "\n")
    atomic_write_text(p.with_suffix(".md"), to_markdown(report))
    return p


def to_markdown(report: dict[str, Any]) -> str:
    c, v = report["claim"], report["verdict"]
    ev = v.get("evidence") or {}
    lines = [
        f"# {c['id']} ({c.get('number', '')}, `{c.get('label', '')}`): **{v['status']}**",
        "",
        "## Statement (verbatim)",
        "",
        f"> {c.get('statement', '')}",
        "",
        f"**How it is checked.** {c.get('reading', '')}",
        "",
        "## Evidence",
        "",
        "| field | value |",
        "|---|---|",
    ]
    for key in ("estimate", "bound", "claimed", "margin", "method", "alpha", "n"):
        if key in ev:
            lines.append(f"| {key} | {json.dumps(ev[key], ensure_ascii=False)} |")
    if v.get("failed_hypotheses"):
        lines += ["", "## Failed hypotheses", ""]
        lines += [f"- `{h['id']}`: {h['detail']}" for h in v["failed_hypotheses"]]
    case = report["case"]
    lines += ["", "## Inputs", ""]
    if case.get("kind") == "scenario":
        sc = case["scenario"]
        lines += [
            f"- scenario `{sc.get('name')}`: d = {sc['dimension']}, n̄ = "
            f"{len(sc['initial_states'])}, |F| = {sc['faulty']['count']} "
            f"({sc['faulty']['strategy']['kind']}), graph `{sc['graph']['kind']}`, "
            f"λ = {sc['noise']['scale']}, υ = {sc['noise']['decay']}, T = {sc['iterations']}",
            f"- exploration: seed {case.get('seed')}, {case.get('runs_explore')} runs; "
            f"confirmation: seed {case.get('confirm_seed')}, {case.get('runs_confirm')} runs",
        ]
    lines += [
        "",
        "Replay: `ppadrc replay <this report>.json` (same inputs, same seeds, same evidence "
        "bit for bit).",
        "",
        f"Versions: {report.get('versions')}",
        "",
    ]
    return "\n".join(lines)


def _diff(a: Any, b: Any, path: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'stored' if k in a else 'replayed'}")
            else:
                out += _diff(a[k], b[k], f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += _diff(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [f"{path}: stored {a!r} != replayed {b!r}"]


def replay(report: dict[str, Any]) -> dict[str, Any]:
    """Re-run a report's exploration and confirmation; compare parameters and evidence."""
    from .registry import get_claim

    claim = get_claim(report["claim"]["id"])
    case, alpha = report["case"], float(report["alpha"])
    verdict, params = claim.check(case, alpha)
    new = {"verdict": verdict.to_json(), "params": _jsonable(params)}
    old = {"verdict": report["verdict"], "params": report["params"]}
    # JSON round trip so that both sides have the same types
    new = json.loads(json.dumps(new, allow_nan=False))
    diffs = _diff(old, new)
    return {
        "schema": "ppadrc.replay/v1",
        "claim": claim.id,
        "reproduced": not diffs,
        "status": verdict.status,
        "differences": diffs,
    }
