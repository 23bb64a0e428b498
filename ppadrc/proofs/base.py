"""The step and number claims: :class:`Step` and :class:`Number` (subclasses of ``Claim``).

A step check is a pure function of its case (plain JSON) and α, like every claim: the same
case gives the same evidence bit for bit. Each check has a *core* function of plain arrays
(``check_*`` in the proof modules) that returns the :class:`~ppadrc.claims.base.Evidence`; the
claim builds the arrays from the case and calls it. The tests in ``proofs_numeric/`` call the
core functions on planted inputs where the step fails, to show that each check can fail.

Numbers: a :class:`Number` compares the paper's reported value with the value its own formula
gives under its stated parameters and with the value our simulation gives. Its verdict in
``details["verdict"]`` is one of ``agrees``, ``disagrees`` or ``cannot be reproduced``; the
claims layer's status is ``consistent``, ``refuted`` and ``inconclusive`` respectively.
"""

from __future__ import annotations

from typing import Any

from ..claims.base import Claim, Evidence, HypothesisResult

#: number verdicts and the claims layer's status for each
NUMBER_VERDICTS = {
    "agrees": "consistent",
    "disagrees": "refuted",
    "cannot be reproduced": "inconclusive",
}


class Step(Claim):
    """One step of one of the paper's proofs (id ``step/...``)."""

    kind = "step"
    monte_carlo = False

    def default_case(self, profile: str = "default") -> dict[str, Any]:
        """The case ``ppadrc proofs`` checks (the paper's set-up where it has one)."""
        raise NotImplementedError

    def strategy(self, profile: str = "tiny"):
        """A Hypothesis strategy of cases (``proofs_numeric/``)."""
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        out = super().describe()
        out["kind"] = self.kind
        return out


class Number(Step):
    """One number the paper reports (id ``number/...``)."""

    kind = "number"

    def strategy(self, profile: str = "tiny"):
        from hypothesis import strategies as st

        return st.just(self.default_case("tiny"))

    def check_hypotheses(self, case: dict[str, Any]) -> list[HypothesisResult]:
        return []

    def decide(self, ev: Evidence) -> str:
        return NUMBER_VERDICTS[ev.details["verdict"]]


def number_evidence(
    *,
    paper: Any,
    formula: Any,
    simulation: Any,
    verdict: str,
    why: str,
    margin: float,
    method: str,
    alpha: float = 0.0,
    n: int = 1,
    hypotheses_of_result: dict[str, Any] | None = None,
    computed_as_defined: str = "",
    **details: Any,
) -> Evidence:
    """Evidence of a :class:`Number`: the paper's value, its formula's value with the paper's
    parameters, our simulation's value, and the verdict (``agrees`` / ``disagrees`` / ``cannot
    be reproduced``) with the reason. ``margin``: > 0 agreement within the stated rounding,
    < 0 by how much it disagrees (0 when it cannot be reproduced)."""
    if verdict not in NUMBER_VERDICTS:
        raise ValueError(f"verdict must be one of {list(NUMBER_VERDICTS)}; got {verdict!r}")
    return Evidence(
        estimate={"paper": paper, "formula": formula, "simulation": simulation},
        bound={"simulation": simulation},
        claimed={"paper": paper},
        margin=margin,
        method=method,
        alpha=alpha,
        n=n,
        details={
            "verdict": verdict,
            "why": why,
            "hypotheses_of_result": hypotheses_of_result or {},
            "computed_as_defined": computed_as_defined,
            **details,
        },
    )


def exact_evidence(
    estimate: Any,
    claimed: Any,
    margin: float,
    method: str,
    n: int = 1,
    **details: Any,
) -> Evidence:
    """Evidence of an exact (non-statistical) step check: α = 0, bound = estimate."""
    return Evidence(
        estimate=estimate,
        bound=estimate,
        claimed=claimed,
        margin=margin,
        method=method,
        alpha=0.0,
        n=n,
        details=details,
    )
