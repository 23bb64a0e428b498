"""Property check of L5 (Lemma 5, ``lm:accuracy``): the Chebyshev accuracy bound."""

from _pins import pinned
from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("L5")


@pinned("L5")
@settings(max_examples=examples(0.25))  # each example runs ~200 Monte Carlo runs
@given(case=CLAIM.strategy("tiny"))
def test_l5(case):
    check_claim("L5", case)
