"""step/T1-increments (eq. weak): E‖x_i(t+1) − x_i(t)‖² → 0 (a limit: consistent or
inconclusive).

The step's cases draw horizons T >= 4 (``strategy_kwargs``): at T = 1 the check compares D(0)
with itself and can only be inconclusive. No example database (``database=None``): the draw
is the same on every machine.
"""

import numpy as np
from _steps_helpers import examples
from hypothesis import given, settings

from ppadrc.proofs.registry import get_step
from ppadrc.proofs.theorem1 import check_decreasing
from ppadrc.testing.assertions import check_step, claim_property

STEP = get_step("step/T1-increments")


@claim_property(STEP.id)
@settings(max_examples=examples(0.5), database=None)  # reproducible: no stored targets
@given(case=STEP.strategy("tiny"))
def test_t1_increments(case):
    check_step(STEP.id, case)


def test_holds_on_paper_2d_and_flat_is_inconclusive():
    v = check_step(STEP.id, STEP.default_case("tiny"))
    assert v.status == "consistent"
    flat = np.full(50, 0.3) + np.linspace(0, 1e-3, 50)
    assert check_decreasing(flat, flat[::-1], 0.01, 0.0, "D").details["inconclusive"]


def test_increments_from_the_transcript_equal_the_decomposition_s():
    """The step reads the increments off the transcript; the decomposition (ltv) holds the same
    x̄(t), so both give the same bits."""
    import json

    from ppadrc.proofs import ltv
    from ppadrc.proofs.theorem1 import _increments, summaries

    case = STEP.default_case("tiny")
    blob = json.dumps(case["scenario"], sort_keys=True)
    for k, r in enumerate(summaries(case, "confirm")[:20]):
        half, last = _increments(blob, *ltv.run_index(case, "confirm", k))
        assert np.array_equal(half, r["inc_half"]) and np.array_equal(last, r["inc_T"])
        assert last.shape == (r["final"].shape[0],)


def test_generated_horizons_are_long_enough_to_resolve_a_decrease():
    from hypothesis import HealthCheck, given, settings

    from ppadrc.claims.sampling import scenario_of

    seen = []

    @settings(
        max_examples=20, derandomize=True, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(case=STEP.strategy("tiny"))
    def draw(case):
        sc = scenario_of(case)
        seen.append((sc.iterations, sc.dimension))

    draw()
    assert all(16 <= t <= 32 and d == 2 for t, d in seen), seen
