"""Byzantine strategies: deterministic in (round, recipient, observation, RNG), as documented."""

import numpy as np
import pytest

from ppadrc.faults import draw_fault_randomness, messages_for_round

Y = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])


def test_fixed_and_silent():
    m = messages_for_round({"kind": "fixed", "point": [5.0, -5.0]}, np.zeros((1, 1, 1, 1)), 0, Y, 2)
    assert np.all(m == np.array([5.0, -5.0]))
    s = messages_for_round({"kind": "silent"}, np.zeros((1, 1, 1, 1)), 3, Y, 2)
    assert np.all(np.isnan(s))


def test_uniform_box_is_fresh_per_round_and_recipient_and_inside_the_box():
    strat = {"kind": "uniform_box", "low": [-0.7, 0.3], "high": [-0.3, 0.7]}
    U = draw_fault_randomness(strat, np.random.default_rng(0), 5, 2, 4, 2)
    assert U.shape == (5, 2, 4, 2)
    m0 = messages_for_round(strat, U, 0, Y, 2)
    m1 = messages_for_round(strat, U, 1, Y, 2)
    assert np.all((m0 >= [-0.7, 0.3]) & (m0 <= [-0.3, 0.7]))
    assert len({tuple(v) for v in m0.reshape(-1, 2)}) == 8  # different per (agent, recipient)
    assert not np.array_equal(m0, m1)
    U2 = draw_fault_randomness(strat, np.random.default_rng(0), 5, 2, 4, 2)
    assert np.array_equal(messages_for_round(strat, U2, 0, Y, 2), m0)  # same RNG, same messages


def test_equivocate_differs_per_recipient():
    pts = [[9.0, 9.0], [-9.0, 9.0], [0.0, -9.0]]
    m = messages_for_round({"kind": "equivocate", "points": pts}, np.zeros((1, 1, 1, 1)), 1, Y, 1)
    assert [tuple(v) for v in m[0]] == [tuple(pts[(r + 1) % 3]) for r in range(4)]


def test_adaptive_target_drags_toward_target_beyond_the_states():
    strat = {"kind": "adaptive_target", "target": [10.0, 0.5], "factor": 2.0}
    m = messages_for_round(strat, np.zeros((1, 1, 1, 1)), 0, Y, 1)[0]
    ybar = Y.mean(axis=0)
    spread = np.max(np.linalg.norm(Y - ybar, axis=1))
    u = (np.array([10.0, 0.5]) - ybar) / np.linalg.norm(np.array([10.0, 0.5]) - ybar)
    assert np.allclose(m, ybar + 2.0 * spread * u)
    assert np.all(m[:, 0] > Y[:, 0].max())  # outside the normal hull, on the target's side


@pytest.mark.parametrize("factor", [2.0, 10.0])
def test_adaptive_outward_pushes_each_recipient_away(factor):
    m = messages_for_round(
        {"kind": "adaptive_outward", "factor": factor}, np.zeros((1, 1, 1, 1)), 0, Y, 1
    )[0]
    ybar = Y.mean(axis=0)
    assert np.allclose(m, ybar + factor * (Y - ybar))


def test_adaptive_target_documented_edge_cases():
    """Collapsed states (spread 0): the push is factor * 1e-12 toward the target; a target at
    ȳ: u = 0, the message is ȳ itself (faults docstring)."""
    y = np.full((3, 2), 0.25)
    strat = {"kind": "adaptive_target", "target": [1.25, 0.25], "factor": 4.0}
    m = messages_for_round(strat, np.zeros((1, 1, 1, 1)), 0, y, 1)[0]
    assert np.array_equal(m, np.tile([0.25 + 4.0 * 1e-12, 0.25], (3, 1)))
    at = {"kind": "adaptive_target", "target": [0.25, 0.25], "factor": 4.0}
    assert np.array_equal(messages_for_round(at, np.zeros((1, 1, 1, 1)), 0, y, 1)[0], y)


def test_mean_is_summed_in_index_order():
    """ȳ = (Σ_j y_j)/n̄ summed in ascending j (not numpy's pairwise sum): observable on
    values where the order matters."""
    y = np.array([[1e16, 0.0], [1.0, 0.0], [-1e16, 0.0], [1.0, 0.0]])
    m = messages_for_round({"kind": "adaptive_outward", "factor": 1.0}, np.zeros((1,) * 4), 0, y, 1)
    # fl(1e16 + 1) = 1e16 (the 1 is lost), so the ascending sum is (0 + 1) / 4 = 0.25
    ybar = (((1e16 + 1.0) + -1e16) + 1.0) / 4
    assert ybar == 0.25
    assert np.array_equal(m[0, :, 0], ybar + 1.0 * (y[:, 0] - ybar))
