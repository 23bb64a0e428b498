"""Property check of T2 (Theorem 2, ``th:madis``): P{D_M(ξ)² <= χ} >= 1 - d/χ.

T2 plugs in μ̂, Σ̂ estimated on calibration runs and accounts for their error with an
asymptotic confidence region whose radius δ (a Frobenius bound of Bonferroni intervals of the
fourth moments) shrinks as 1/√(calibration runs). At the ``tiny`` profile's default
calibration (half the confirmation runs) δ >= 1 on almost every case, which makes the case
``inconclusive``; the cases here therefore carry ``runs_calibrate`` = 8 × that default (a
field of the case, so a stored report replays with it; ``ppadrc.claims.sampling.
calibration_runs``). The claim, its hypotheses and its α are unchanged.
"""

from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.claims.sampling import calibration_runs
from ppadrc.testing.assertions import check_claim, claim_property

CLAIM = get_claim("T2")
#: calibration runs per case, as a multiple of the profile's default
CALIBRATION_MULTIPLIER = 8


def with_calibration(case: dict) -> dict:
    """The case with ``runs_calibrate`` = CALIBRATION_MULTIPLIER × its default calibration."""
    return {**case, "runs_calibrate": CALIBRATION_MULTIPLIER * calibration_runs(case)}


@claim_property("T2")
@settings(max_examples=examples(0.1))  # ~800 Monte Carlo runs each (600 calibrate the region)
@given(case=CLAIM.strategy("tiny").map(with_calibration))
def test_t2(case):
    check_claim("T2", case)
