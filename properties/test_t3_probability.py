"""Property check of T3-probability (Theorem 3, ``th:distance``):
P{ξ ∈ C} >= Π_k [1 - (λ²/(1-υ²))/(l_k + r_k)²].
"""

from hypothesis import given, settings

from conftest import examples
from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("T3-probability")


@settings(max_examples=examples(0.25))  # each example runs ~200 Monte Carlo runs
@given(case=CLAIM.strategy("tiny"))
def test_t3_probability(case):
    check_claim("T3-probability", case)
