"""step/T3-DH-BC (Theorem 3's proof): D_H(B, C) = √(Σ r_k²). False (README F4): on the paper's
own six-point example D_H(B, C) = min(r, 0.47622)."""

from _steps_helpers import pinned
from hypothesis import given

from ppadrc.proofs.assertions import check_step
from ppadrc.proofs.registry import get_step
from ppadrc.proofs.theorem3 import SIX_POINTS, hull_case

STEP = get_step("step/T3-DH-BC")


@pinned("step_T3-DH-BC")
@given(case=STEP.strategy())
def test_t3_dh_bc(case):
    check_step(STEP.id, case)


def test_holds_below_the_inradius():
    """r_3 = 0.3 < 0.47622 (the inradius of A's xy-shadow): equality holds."""
    v = check_step(STEP.id, hull_case(SIX_POINTS, [2], [0.3]))
    assert v.status == "consistent"
