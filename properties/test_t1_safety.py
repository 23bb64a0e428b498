"""Property check of T1-safety (Theorem 1, ``th:consensus``): E[x_i(t)] in conv(x̄₀)."""

from _pins import pinned
from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("T1-safety")


@pinned("T1-safety")
@settings(max_examples=examples(0.25))  # each example runs ~200 Monte Carlo runs
@given(case=CLAIM.strategy("tiny"))
def test_t1_safety(case):
    check_claim("T1-safety", case)
