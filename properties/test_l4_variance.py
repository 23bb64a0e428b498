"""Property check of L4-variance (Lemma 4, ``lm:variance``): var(ξ_k) <= λ²/(1 - υ²)."""

from _pins import pinned
from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("L4-variance")


@pinned("L4-variance")
@settings(max_examples=examples(0.25))  # each example runs ~200 Monte Carlo runs
@given(case=CLAIM.strategy("tiny"))
def test_l4_variance(case):
    check_claim("L4-variance", case)
