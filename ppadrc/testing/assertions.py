"""Assertions shared by the property checks (``properties/``) and the numeric proof checks:
check a claim on a generated case and fail with a readable, replayable report.

(As array-api-tests separates ``hypothesis_helpers`` from ``pytest_helpers``: strategies live in
:mod:`ppadrc.testing.strategies` and :mod:`ppadrc.claims.cases`, assertions here.)
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

#: error rate over one pytest run of all statistical property checks
ALPHA_RUN = 0.01
#: number of Monte Carlo property modules sharing ALPHA_RUN (Bonferroni)
N_STATISTICAL_PROPERTIES = 9


def alpha_per_example() -> float:
    """α of one example's confirmatory test: the run's error rate split over every example of
    every statistical property (Bonferroni; Hypothesis' examples are not independent draws,
    and the union bound does not need them to be)."""
    from hypothesis import settings

    return ALPHA_RUN / (N_STATISTICAL_PROPERTIES * max(settings().max_examples, 1))


def check_claim(claim_id: str, case: dict[str, Any], alpha: float | None = None):
    """Check ``claim_id`` on ``case``; steer the search toward violations; fail with a report
    (also written to ``$PPADRC_REPORT_DIR`` or ``out/property-reports/``) if refuted."""
    from hypothesis import note, target

    from ..claims.registry import get_claim
    from ..claims.report import make_report, write_report

    claim = get_claim(claim_id)
    a = (alpha_per_example() if claim.monte_carlo else 0.0) if alpha is None else alpha
    verdict, params = claim.check(case, a or 0.5)
    if verdict.evidence is not None and verdict.status != "inapplicable":
        m = float(verdict.evidence.margin)
        target(-m if abs(m) < 1e300 else 0.0, label=f"{claim_id} violation margin")
    if verdict.status == "refuted":
        rep = make_report(claim, verdict, case, params, a or 0.5, {"source": "properties"})
        out = Path(os.environ.get("PPADRC_REPORT_DIR", "out/property-reports"))
        path = write_report(rep, out / f"{claim_id.replace('/', '_')}.json")
        note(json.dumps(verdict.to_json(), default=str)[:2000])
        raise AssertionError(
            f"{claim_id} refuted (margin {verdict.evidence.margin:.4g}, α = {a:.3g}); "
            f"report: {path}; replay: ppadrc replay {path}"
        )
    return verdict


def stored_case(name: str) -> dict[str, Any]:
    """The case of a stored counterexample report (``counterexamples/NAME.json``)."""
    from ..claims.report import load_report

    root = Path(__file__).resolve().parents[2] / "counterexamples"
    return load_report(root / f"{name}.json")["case"]
