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

Cells beyond exact reach carry certified brackets lower <= depth <= upper
(:mod:`ppadrc.bench.depth_eval`); :func:`check_bracket` uses them honestly:

* a point is a **certified failure** if upper < g, **certified fine** if lower >= g, else
  **undetermined**;
* deterministic: refuted iff some certified failure; consistent iff every point is certified
  fine; otherwise ``undetermined`` (counted and reported, never passed silently);
* randomized: the binomial test runs twice, on the certified failures k_c alone and,
  conservatively, on k_c + k_u (every undetermined point counted as a failure). Refuted iff the
  certified failures alone refute; consistent iff even the conservative count does not refute;
  otherwise ``undetermined``. Exact cells have k_u = 0 and reduce to the test above.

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
    """(status, evidence) of a cell with exact depths: 'refuted', 'consistent' or 'unchecked'
    (no depths)."""
    return check_bracket(depths, depths, guarantee, probability, alpha_cell)


def check_bracket(
    lower: list[int],
    upper: list[int],
    guarantee: int,
    probability: float | None,
    alpha_cell: float | None,
) -> tuple[str, Evidence | None]:
    """(status, evidence) of a cell from certified brackets (module docstring): 'refuted',
    'consistent', 'undetermined' or 'unchecked' (no depths)."""
    trials = len(lower)
    if trials == 0:
        return "unchecked", None
    if len(upper) != trials:
        raise ValueError("lower and upper must have the same length")
    fails = sum(int(v < guarantee) for v in upper)  # certified failures
    unknown = sum(int(lo < guarantee <= hi) for lo, hi in zip(lower, upper))
    worst_hi, worst_lo = min(upper), min(lower)
    exact = all(lo == hi for lo, hi in zip(lower, upper))
    method = "exact Tukey depth" if exact else "certified depth brackets"
    if probability is None:
        seen = (
            {"min depth": worst_hi}
            if exact
            else {"min depth upper bound": worst_hi, "min depth lower bound": worst_lo}
        )
        ev = Evidence(
            seen,
            dict(seen),
            {"g": guarantee},
            float(worst_hi - guarantee) if fails else 0.0,
            f"{method} of every returned point (ppadrc bench)",
            0.0,
            trials,
            {"failures": fails, "undetermined": unknown},
        )
        status = "refuted" if fails else ("undetermined" if unknown else "consistent")
        return status, ev
    q = 1.0 - probability
    assert alpha_cell is not None
    lcb = clopper_pearson_lower(fails, trials, alpha_cell)
    lcb_cons = clopper_pearson_lower(fails + unknown, trials, alpha_cell)
    p_value = float(stats.binom.sf(fails - 1, trials, q)) if fails else 1.0
    ev = Evidence(
        {"failure rate": fails / trials, "min depth upper bound": worst_hi},
        {"lower": lcb, "p_value": p_value, "lower_if_undetermined_fail": lcb_cons},
        {"1-p": q},
        q - lcb,
        f"{method}; exact binomial test (Clopper-Pearson lower bound of the failure rate) on "
        "the certified failures, and on certified + undetermined (conservative), Bonferroni "
        "over the run's randomized cells",
        alpha_cell,
        trials,
        {"failures": fails, "undetermined": unknown, "g": guarantee},
    )
    if q - lcb < 0:
        return "refuted", ev
    return ("undetermined" if q - lcb_cons < 0 else "consistent"), ev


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
    how = cell.get("depth", {}).get("method", "exact")
    what = "exact Tukey depth" if how == "exact" else "certified upper bound of the depth"
    reading = f"ppadrc bench: {what} of every point returned in the cell; " + (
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
    if "certificate" in worst_points:
        case["depth_certificate"] = worst_points["certificate"]
    return make_report(claim, verdict, case, {}, evidence.alpha, {"source": "ppadrc bench"})


def report_filename(cell: dict[str, Any]) -> str:
    alg = re.sub(r"[^A-Za-z0-9_.-]", "_", cell["algorithm"])
    return f"depth_{alg}_d{cell['d']}_n{cell['n']}_{cell['distribution']}.json"
