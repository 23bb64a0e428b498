"""Property check of L4-variance (Lemma 4, ``lm:variance``): var(ξ_k) <= λ²/(1 - υ²)."""

from hypothesis import given

from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("L4-variance")


@given(case=CLAIM.strategy("tiny"))
def test_l4_variance(case):
    check_claim("L4-variance", case)
