"""Property check of ``depth/<algorithm>``: every registered centerpoint algorithm meets its
declared depth guarantee (exactly, or with its declared probability)."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ppadrc.claims.registry import claims
from ppadrc.testing.assertions import check_claim

IDS = [k for k in claims() if k.startswith("depth/")]


@pytest.mark.parametrize("claim_id", IDS)
@given(data=st.data())
def test_depth_guarantee(claim_id, data):
    case = data.draw(claims()[claim_id].strategy("tiny"), label="case")
    check_claim(claim_id, case)
