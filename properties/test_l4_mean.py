"""Property check of L4-mean (Lemma 4, ``lm:variance``): E[ξ_k] = ψ x̄₀^k with ψ >= 0, ψ1 = 1."""

from _pins import pinned
from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("L4-mean")


@pinned("L4-mean")
@settings(max_examples=examples(0.25))  # each example runs ~200 Monte Carlo runs
@given(case=CLAIM.strategy("tiny"))
def test_l4_mean(case):
    check_claim("L4-mean", case)
