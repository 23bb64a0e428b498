"""Property check of L6 (Lemma 6, ``Section V-B``):
per-round (ε(h), δ(h))-DP of the Gaussian mechanism.
"""

from _pins import pinned
from hypothesis import given

from ppadrc.claims.registry import get_claim
from ppadrc.testing.assertions import check_claim

CLAIM = get_claim("L6")


@pinned("L6")
@given(case=CLAIM.strategy("tiny"))
def test_l6(case):
    check_claim("L6", case)
