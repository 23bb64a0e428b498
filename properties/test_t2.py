"""Property check of T2 (Theorem 2, ``th:madis``): P{D_M(ξ)² <= χ} >= 1 - d/χ.

T2 plugs in μ̂, Σ̂ estimated on calibration runs and accounts for their error with an
asymptotic confidence region whose radius δ shrinks as 1/√(calibration runs); the claim
calibrates on ``T2.calibration_multiplier`` × the default runs (``Claim.calibration_case``),
so that δ < 1 and the generated cases are conclusive.
"""

from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim, claim_property

CLAIM = get_claim("T2")


@claim_property("T2")
@settings(max_examples=examples(0.05))  # ~1000 Monte Carlo runs each (most calibrate the region)
@given(case=CLAIM.strategy("tiny"))
def test_t2(case):
    check_claim("T2", case)
