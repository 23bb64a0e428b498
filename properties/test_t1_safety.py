"""Property check of T1-safety (Theorem 1, ``th:consensus``): E[x_i(t)] in conv(x̄₀)."""

from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim, claim_property, pinned_replay

CLAIM = get_claim("T1-safety")


@claim_property("T1-safety")
@settings(max_examples=examples(0.1))  # ~200 Monte Carlo runs each
@given(case=CLAIM.strategy("tiny"))
def test_t1_safety(case):
    check_claim("T1-safety", case)


test_t1_safety_replay = pinned_replay("T1-safety")
