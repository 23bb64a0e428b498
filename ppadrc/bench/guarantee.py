"""The guarantee check of a benchmark cell, in the claims layer's vocabulary.

The claim is the registry's ``depth/<algorithm>``: the returned point has depth >= g(n, d)
(deterministically, or with probability >= p). A cell is checked on the exact depths of all
points it returned (timed repeats and batched sets); a call that raised ``DegenerateInputError``
is a declared refusal, not a violation (as in ``ppadrc.claims.paper.DepthGuarantee``).

* Deterministic algorithm: one returned point of depth < g refutes the claim exactly (α = 0);
  margin = min depth - g.
* Randomized algorithm with probability p: k failures (depth < g) in N independent calls are an
  exact binomial test of H0: P(failure) <= 1 - p; the claim is refuted when the one-sided
  Clopper-Pearson lower bound of the failure rate at level α_cell exceeds 1 - p (equivalently,
  the exact binomial p-value P[Bin(N, 1 - p) >= k] is <= α_cell). α_cell = α / K, Bonferroni
  over the K randomized cells of the run whose depths were evaluated, so the probability of any
  false refutation in a run is at most α. margin = (1 - p) - lower bound.

A refuted cell becomes a ``ppadrc.report/v1`` report (:func:`report_for`), never only a number.
"""

from __future__ import annotations

import re
from typing import Any

from scipy import stats

from ..claims.base import Claim, Evidence, Verdict
from ..claims.stats import clopper_pearson_lower


def check_cell(
    depths: list[int], guarantee: int, probability: float | None, alpha_cell: float | None
) -> tuple[str, Evidence | None]:
    """(status, evidence) of a cell: 'refuted', 'consistent' or 'unchecked' (no depths)."""
    trials = len(depths)
    if trials == 0:
        return "unchecked", None
    fails = sum(int(v < guarantee) for v in depths)
    worst = min(depths)
    if probability is None:
        ev = Evidence(
            {"min depth": worst},
            {"min depth": worst},
            {"g": guarantee},
            float(worst - guarantee) if fails else 0.0,
            "exact Tukey depth of every returned point (ppadrc bench)",
            0.0,
            trials,
            {"failures": fails},
        )
        return ("refuted" if fails else "consistent"), ev
    q = 1.0 - probability
    assert alpha_cell is not None
    lcb = clopper_pearson_lower(fails, trials, alpha_cell)
    p_value = float(stats.binom.sf(fails - 1, trials, q)) if fails else 1.0
    ev = Evidence(
        {"failure rate": fails / trials, "min depth": worst},
        {"lower": lcb, "p_value": p_value},
        {"1-p": q},
        q - lcb,
        "exact depth; exact binomial test (Clopper-Pearson lower bound of the failure rate), "
        "Bonferroni over the run's randomized cells",
        alpha_cell,
        trials,
        {"failures": fails, "g": guarantee},
    )
    return ("refuted" if q - lcb < 0 else "consistent"), ev


class _CellClaim(Claim):
    """``depth/<name>`` for an algorithm object that is not in the registry (the statement is
    built from the object's declared guarantee, as ``DepthGuarantee`` does)."""

    number = "registry"
    label = "geometry.registry"

    def __init__(self, alg: Any):
        self.id = f"depth/{alg.name}"
        self.statement = f"{alg.name}: depth >= {alg.guarantee_text}"
        if alg.probability is not None:
            self.statement += f" with probability >= {alg.probability}"
        self.monte_carlo = alg.probability is not None


def _claim_for(alg: Any) -> Claim:
    from ..geometry.registry import algorithms

    if algorithms().get(alg.name) is alg:
        from ..claims.paper import DepthGuarantee

        return DepthGuarantee(alg.name)
    return _CellClaim(alg)


def report_for(
    alg: Any, cell: dict[str, Any], evidence: Evidence, worst_points: Any, spec_json: dict
) -> dict[str, Any]:
    """The ``ppadrc.report/v1`` report of a refuted cell. The case holds the cell, the spec
    (re-running ``ppadrc bench`` with it reproduces the cell's inputs) and the point set of the
    shallowest returned point with the seed the algorithm got."""
    from ..claims.report import make_report

    claim = _claim_for(alg)
    reading = "ppadrc bench: exact Tukey depth of every point returned in the cell; " + (
        "any shortfall refutes" if alg.probability is None else "exact binomial test"
    )
    verdict = Verdict(claim.id, "refuted", evidence, [], [], note=reading)
    case = {
        "kind": "bench-cell",
        "algorithm": alg.name,
        "d": cell["d"],
        "n": cell["n"],
        "distribution": cell["distribution"],
        "spec": spec_json,
        "points": worst_points["points"],
        "seed": worst_points["seed"],
        "trials": 1,
    }
    return make_report(claim, verdict, case, {}, evidence.alpha, {"source": "ppadrc bench"})


def report_filename(cell: dict[str, Any]) -> str:
    alg = re.sub(r"[^A-Za-z0-9_.-]", "_", cell["algorithm"])
    return f"depth_{alg}_d{cell['d']}_n{cell['n']}_{cell['distribution']}.json"
