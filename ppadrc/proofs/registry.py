"""The registry of step and number checks, and replay of their reports.

:func:`steps` lists every check by id in the paper's order (Lemma 1, Theorem 1, Lemma 4-5,
Lemma 2 / Theorem 2 / Lemma 3, Theorem 3, Theorem 4, the symbolic proofs, then the numbers).
``ppadrc replay`` finds these ids (``ppadrc.claims.registry.get_claim`` falls back to
:func:`steps` for ``step/`` and ``number/`` ids); :func:`replay` here does the same directly.
"""

from __future__ import annotations

import functools
import json
from typing import Any

from ..errors import ParameterError
from .base import Step


@functools.lru_cache(maxsize=1)
def steps() -> dict[str, Step]:
    from . import chebyshev, lemma1, lemma4, numbers, symbolic, theorem1, theorem3, theorem4

    classes = (
        *lemma1.STEPS,
        *theorem1.STEPS,
        *lemma4.STEPS,
        *chebyshev.STEPS,
        *theorem3.STEPS,
        *theorem4.STEPS,
        *symbolic.STEPS,
        *numbers.NUMBERS,
    )
    out: dict[str, Step] = {}
    for cls in classes:
        obj = cls()
        if obj.id in out:  # pragma: no cover - programming error
            raise RuntimeError(f"duplicate step id {obj.id!r}")
        out[obj.id] = obj
    return out


def get_step(step_id: str) -> Step:
    table = steps()
    if step_id not in table:
        raise ParameterError("step", f"unknown step or number id {step_id!r}; known: {list(table)}")
    return table[step_id]


def select(ids: str | None) -> list[Step]:
    """Checks named by a comma-separated list; ``None``/``all``: every one; a prefix ending in
    '/' or '*' selects a family (``step/``, ``number/VI-C*``, ``step/T3-*``)."""
    table = steps()
    if ids is None or ids.strip() in ("", "all"):
        return list(table.values())
    out: list[Step] = []
    for raw in ids.split(","):
        sid = raw.strip()
        if sid.endswith(("/", "*")):
            fam = [c for k, c in table.items() if k.startswith(sid.rstrip("*"))]
            if not fam:
                raise ParameterError("select", f"no step or number id starts with {sid!r}")
            out += fam
        else:
            out.append(get_step(sid))
    return list(dict.fromkeys(out))


def replay(report: dict[str, Any]) -> dict[str, Any]:
    """``ppadrc.claims.report.replay`` for a step report: re-run the check on the stored case and
    α, compare verdict and parameters bit for bit (after a JSON round trip)."""
    from ..claims.base import _jsonable
    from ..claims.report import _diff

    step = get_step(report["claim"]["id"])
    verdict, params = step.check(report["case"], float(report["alpha"]))
    new = {"verdict": verdict.to_json(), "params": _jsonable(params)}
    old = {"verdict": report["verdict"], "params": report["params"]}
    new = json.loads(json.dumps(new, allow_nan=False))
    diffs = _diff(old, new)
    return {
        "schema": "ppadrc.replay/v1",
        "claim": step.id,
        "reproduced": not diffs,
        "status": verdict.status,
        "differences": diffs,
    }
