"""step/T1-weak-ergodicity (Theorem 1's proof): τ(Ψ_{t,0}) → 0 over runs (a limit: consistent
or inconclusive, never refuted at a finite horizon)."""

import numpy as np
from _steps_helpers import examples
from hypothesis import given, settings

from ppadrc.proofs.assertions import check_step
from ppadrc.proofs.registry import get_step
from ppadrc.proofs.theorem1 import check_decreasing

STEP = get_step("step/T1-weak-ergodicity")


@settings(max_examples=examples(0.05))
@given(case=STEP.strategy("tiny"))
def test_t1_weak_ergodicity(case):
    v = check_step(STEP.id, case)
    assert v.status in ("consistent", "inconclusive", "inapplicable")


def test_decaying_is_consistent_and_flat_is_inconclusive():
    rng = np.random.default_rng(0)
    early = rng.uniform(0.4, 0.6, 100)
    ev = check_decreasing(early, early * 1e-3, 0.01, 1e-12, "tau")
    assert not ev.details["inconclusive"] and ev.margin > 0
    ev = check_decreasing(early, rng.uniform(0.4, 0.6, 100), 0.01, 1e-12, "tau")
    assert ev.details["inconclusive"]
    assert STEP.decide(ev) == "inconclusive"
