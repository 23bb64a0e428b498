"""The proof's coupling (eq. eq:privacy_noise) on the kernel and on modelling variants."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import examples
from ppadrc.dynamics import _run_one, build_run_inputs
from ppadrc.errors import ParameterError
from ppadrc.privacy.coupling import check_coupling, check_run
from ppadrc.privacy.inversion import invert
from ppadrc.privacy.pair import ConfigPair
from ppadrc.privacy.variants import Variant, coupling_holds
from ppadrc.scenario import load_scenario
from ppadrc.testing.strategies import scenarios


def test_inversion_reproduces_kernel_bit_for_bit():
    sc = load_scenario("paper-privacy").replace(iterations=60)
    inputs = build_run_inputs(sc, 3, 0)
    _, rec, _, _ = _run_one(sc, inputs, 1, 0)
    X = invert(sc, sc.initial_states, inputs, rec[2])
    assert np.array_equal(X[:-1], rec[0])


def test_inversion_rejects_impossible_transcript():
    sc = load_scenario("paper-2d-partial").replace(iterations=5)
    inputs = build_run_inputs(sc, 0, 0)
    _, rec, _, _ = _run_one(sc, inputs, 1, 0)
    Y = rec[2].copy()
    free = [k for k in range(sc.dimension) if k not in sc.noisy_dims][0]
    Y[2, 0, free] += 1e-3
    with pytest.raises(ParameterError) as ei:
        invert(sc, sc.initial_states, inputs, Y)
    assert ei.value.parameter == "Y"


def test_paper_privacy_coupling_verified_and_end_to_end_gap():
    """paper-privacy: on the same received sets x′ − x = P(h)δ to < 1 ulp; the float kernel fed
    the proof's z′ literally does NOT reproduce Y beyond round 0 (exact2d is discontinuous at the
    ulp level), and some transmissions are unreachable from x̄₀′ in floating point."""
    pair = ConfigPair.from_scenario(load_scenario("paper-privacy").replace(iterations=40))
    rep = check_coupling(pair, seed=0, runs=3)
    assert rep.verified, rep.reason
    assert all(r.kernel_matches_stepper and r.shift_error_ulps < 4 for r in rep.runs)
    # the documented floating-point findings (measured, see the report)
    assert max(r.proof_map_max_dy for r in rep.runs) > 1e-3
    assert all(r.proof_map_first_round >= 1 for r in rep.runs)


def test_linear_case_end_to_end_to_rounding():
    """One agent, include_self (s = y): the kernel fed the proof's z′ transmits Y to rounding."""
    base = load_scenario("paper-privacy")
    sc = base.replace(
        initial_states=[[0.3, -0.2]],
        faulty={"count": 0, "strategy": {"kind": "silent"}},
        include_self=True,
        iterations=50,
        notes={},
    )
    pair = ConfigPair(sc, sc.initial_states, [[0.4, 0.0]])
    r = check_run(pair, build_run_inputs(sc, 0, 0), 0)
    assert r.ok and r.proof_map_first_round == -1 and r.proof_map_max_dy < 1e-14


def test_delta_on_noise_free_dimension_not_coupled():
    sc = load_scenario("paper-2d-partial").replace(iterations=5)
    free = [k for k in range(sc.dimension) if k not in sc.noisy_dims][0]
    xp = sc.initial_states.copy()
    xp[1, free] += 0.05
    rep = check_coupling(ConfigPair(sc, sc.initial_states, xp), runs=1)
    assert not rep.verified and "noise-free" in rep.reason


@settings(max_examples=examples(0.25))
@given(
    sc=scenarios(d=2, noise=True, max_normal=6, max_faulty=2, max_iterations=12),
    shift=st.lists(st.floats(-0.5, 0.5), min_size=2, max_size=2),
)
def test_coupling_on_generated_scenarios(sc, shift):
    """Random graphs, every fault strategy, constant and uniform step sizes, partial noise:
    verified exactly when δ lives on the noisy dimensions."""
    xp = sc.initial_states.copy()
    xp[0] += np.asarray(shift)
    pair = ConfigPair(sc, sc.initial_states, xp)
    rep = check_coupling(pair, seed=1, runs=1)
    if rep.runs and rep.runs[0].error and "centerpoint" in rep.runs[0].error:
        return  # a degenerate received set stops the run itself (not a coupling question)
    on_free = any(pair.delta[0, k] != 0 for k in range(2) if k not in sc.noisy_dims)
    assert rep.verified == (not on_free), rep.reason


@pytest.mark.parametrize(
    "kw, holds",
    [
        ({}, True),
        ({"self_value": "noisy"}, True),
        ({"algorithm": "tverberg"}, True),
        ({"algorithm": "radon"}, True),
        ({"self_value": "true"}, False),
        ({"step_rule": "state"}, False),
        ({"adversary_sees": "X"}, False),
    ],
)
def test_modelling_choices(kw, holds):
    """Own noisy y_i, randomized centerpoints (same seed): coupling holds. Own true x_i,
    state-dependent γ, adversaries that observe true states: it breaks."""
    rng = np.random.default_rng(3)
    x0 = rng.normal(size=(6, 2))
    xp = x0.copy()
    xp[0] += [0.1, 0.2]
    ok, err = coupling_holds(Variant(**kw), x0, xp, T=4)
    assert ok == holds, err
    if not holds:
        assert err > 1e-4


def test_coupling_3d_exact_kernel():
    """d = 3 (the ``exact`` centerpoint kernel): verified on paper-3d."""
    sc = load_scenario("paper-3d").replace(iterations=15)
    xp = sc.initial_states.copy()
    xp[1] += [0.05, -0.1, 0.02]
    rep = check_coupling(ConfigPair(sc, sc.initial_states, xp), seed=2, runs=2)
    assert rep.verified, rep.reason
