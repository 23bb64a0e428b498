"""Algorithm 1 kernel: safety without noise, transcripts, determinism, prefix stability in T,
bad input. Agreement with the independent reference of Algorithm 1 is tests/test_reference.py."""

import numpy as np
import pytest
from hypothesis import given, settings

from conftest import examples
from ppadrc import dynamics
from ppadrc.errors import HypothesisViolation, ParameterError
from ppadrc.geometry.hull import hull_contains
from ppadrc.montecarlo import simulate
from ppadrc.scenario import load_scenario
from ppadrc.testing.strategies import scenarios


@given(scenarios(d=2, noise=False, max_iterations=30))
def test_safety_without_noise(sc):
    """Noise off, faults within the guarantee: every x_i(t) and s_i(t) stays in the convex hull
    of the normal initial states (deterministic; LP membership tolerance 1e-9, which also covers
    the rounding-level centerpoints, within 2**-40 relative of the depth region)."""
    tr = dynamics.run(sc, seed=1, run_index=0)
    pts = np.concatenate([tr.X.reshape(-1, 2), tr.S.reshape(-1, 2), tr.final])
    assert hull_contains(sc.initial_states, pts, tol=1e-9).all()


@settings(max_examples=examples(0.25))
@given(scenarios(d=3, noise=False, max_normal=8, max_faulty=2, max_iterations=12))
def test_safety_without_noise_3d(sc):
    tr = dynamics.run(sc, seed=2, run_index=0)
    pts = np.concatenate([tr.X.reshape(-1, 3), tr.S.reshape(-1, 3), tr.final])
    assert hull_contains(sc.initial_states, pts, tol=1e-9).all()


def test_run_and_run_batch_agree():
    """The transcript's x(T) is the batch API's final value, bit for bit (paper-3d)."""
    sc = load_scenario("paper-3d").replace(iterations=40)
    finals, _, _ = dynamics.run_batch(sc, 0, [0, 1])
    assert finals.shape == (2, 10, 3)
    for r in (0, 1):
        assert np.array_equal(dynamics.run(sc, seed=0, run_index=r).final, finals[r])


def test_thinned_transcript_is_the_full_one_subsampled():
    sc = load_scenario("paper-2d").replace(iterations=50)
    tr = dynamics.run(sc, seed=0, run_index=3, record_every=5)
    full = dynamics.run(sc, seed=0, run_index=3, record_every=1)
    assert tr.X.shape == (10, 8, 2) and tr.F.shape == (10, 2, 8, 2)
    assert np.array_equal(tr.rounds, np.arange(0, 50, 5))
    for name in ("X", "N", "Y", "S", "F", "depth", "violation"):
        assert np.array_equal(getattr(tr, name), getattr(full, name)[::5], equal_nan=True)
    assert np.array_equal(tr.final, full.final)


def test_partial_noise_leaves_other_dims_clean():
    sc = load_scenario("paper-2d-partial").replace(iterations=20)
    tr = dynamics.run(sc, seed=0, run_index=0)
    assert np.all(tr.N[:, :, 0] == 0.0) and np.any(tr.N[:, :, 1] != 0.0)


def test_early_exit_is_exact():
    """The settled-state shortcut never changes the result (compare with it disabled)."""
    sc = load_scenario("paper-2d").replace(iterations=400)
    a, _, _ = dynamics.run_batch(sc, 0, range(6))
    b, _, _ = dynamics.run_batch(sc.replace(allow_violations=True), 0, range(6))
    assert np.array_equal(a, b)


def test_determinism_batch_sizes_and_workers():
    """Same (scenario, seed): bit-identical finals for batch sizes 1, 7, 1000 and 1 vs 2
    worker processes, and independent of the order of run indices."""
    sc = load_scenario("paper-2d").replace(iterations=40)
    ref = simulate(sc, runs=1000, seed=11, chunk=1000, workers=1)["finals"]
    for chunk in (1, 7):
        got = simulate(sc, runs=1000, seed=11, chunk=chunk, workers=1)["finals"]
        assert np.array_equal(got, ref)
    par = simulate(sc, runs=1000, seed=11, chunk=125, workers=2)["finals"]
    assert np.array_equal(par, ref)
    rev, _, _ = dynamics.run_batch(sc, 11, [999, 5, 0])
    assert np.array_equal(rev, ref[[999, 5, 0]])
    assert not np.array_equal(simulate(sc, runs=3, seed=12, workers=1)["finals"], ref[:3])


@pytest.mark.parametrize(
    "name", ["paper-2d", "paper-2d-partial", "paper-3d", "paper-privacy", "explicit"]
)
def test_runs_are_prefix_stable_in_T(name):
    """A run with T = 50 is the first 50 rounds of the run with T = 100, bit for bit: the
    random inputs (graphs, noise z, fault randomness, step sizes) and the whole transcript,
    x(t) included (x(50) of the short run is its final value). paper-2d/-3d draw their graphs
    per run (random in-neighbourhoods), "explicit" repeats a drawn periodic sequence."""
    if name == "explicit":
        sc = load_scenario("paper-2d").replace(
            graph={
                "kind": "explicit",
                "sequence": {
                    "format": "ppadrc.graph_sequence/v1",
                    "n": 10,
                    "rounds": [
                        # i hears i-1..i-4 (a ring inside: rooted) and faulty agent 8
                        [[(i - q) % 8, i] for i in range(8) for q in (1, 2, 3, 4)]
                        + [[8, i] for i in range(8)],
                        # i hears every other normal agent and faulty agent 9
                        [[j, i] for i in range(8) for j in range(8) if j != i]
                        + [[9, i] for i in range(8)],
                    ],
                },
            }
        )
    else:
        sc = load_scenario(name)
    short, long_ = sc.replace(iterations=50), sc.replace(iterations=100)
    for run in (0, 7):
        a = dynamics.build_run_inputs(short, 3, run)
        b = dynamics.build_run_inputs(long_, 3, run)
        assert np.array_equal(a.adj, b.adj[:50]) and np.array_equal(a.z, b.z[:50])
        assert np.array_equal(a.gamma, b.gamma[:50])
        if a.fault_u.shape[0] > 1:
            assert np.array_equal(a.fault_u, b.fault_u[:50])
        ta = dynamics.run(short, seed=3, run_index=run)
        tb = dynamics.run(long_, seed=3, run_index=run)
        for field in ("X", "N", "Y", "S", "F", "depth", "violation"):
            assert np.array_equal(getattr(ta, field), getattr(tb, field)[:50], equal_nan=True)
        assert np.array_equal(ta.final, tb.X[50])
        fa, _, _ = dynamics.run_batch(short, 3, [run])
        assert np.array_equal(fa[0], tb.X[50])


@pytest.mark.parametrize(
    "change, param",
    [
        ({"initial_states": [[0.0, np.nan], [1.0, 1.0]]}, "initial_states"),
        ({"initial_states": [[0.0, 1.0, 2.0]]}, "initial_states"),
        ({"noise": {"scale": 2.0, "decay": 1.0}}, "noise.decay"),
        ({"noise": {"scale": 2.0, "decay": 0.0}}, "noise.decay"),
        ({"noise": {"scale": -1.0, "decay": 0.5}}, "noise.scale"),
        (
            {"step_size": {"kind": "constant", "value": 1.0, "gamma_l": 0.5, "gamma_m": 1.0}},
            "step_size.gamma_m",
        ),
        ({"step_size": {"kind": "uniform", "gamma_l": 0.9, "gamma_m": 0.8}}, "step_size.gamma_l"),
        (
            {"step_size": {"kind": "constant", "value": 0.95, "gamma_l": 0.5, "gamma_m": 0.9}},
            "step_size.value",
        ),
        ({"iterations": 0}, "iterations"),
        ({"noise": {"scale": 1.0, "decay": 0.5, "dims": [2]}}, "noise.dims"),
        ({"faulty": {"count": 1, "strategy": {"kind": "teleport"}}}, "faulty.strategy.kind"),
        ({"centerpoint": "nope"}, "centerpoint"),
    ],
)
def test_bad_scenarios_name_the_parameter(change, param):
    sc = load_scenario("paper-privacy")
    with pytest.raises(ParameterError) as exc:
        sc.replace(**change)
    assert exc.value.parameter == param


def test_gamma_l_must_exceed_one_minus_upsilon():
    sc = load_scenario("paper-privacy")
    bad = {"kind": "constant", "value": 0.2, "gamma_l": 0.2, "gamma_m": 0.2}
    with pytest.raises(HypothesisViolation, match="gamma_l"):
        sc.replace(step_size=bad)
    assert sc.replace(step_size=bad, allow_violations=True).gamma_l == 0.2


@pytest.mark.parametrize("include_self", [False, True])
def test_too_many_faulty_neighbours_for_the_algorithm(include_self):
    """Complete graph, 5 normal + n_f faulty: |N_i^in| = 4 + n_f, m = |N_i^in| + [self].
    Paper reading: 3 n_f < 4 + n_f holds for n_f = 1, fails for n_f = 2. With self:
    3 n_f < 5 + n_f holds for n_f = 2, fails for n_f = 3."""
    sc = load_scenario("paper-privacy").replace(iterations=5, include_self=include_self)
    n_ok = 2 if include_self else 1
    ok = sc.replace(faulty={"count": n_ok, "strategy": sc.faulty["strategy"]})
    dynamics.run(ok)
    bad = sc.replace(faulty={"count": n_ok + 1, "strategy": sc.faulty["strategy"]})
    with pytest.raises(HypothesisViolation, match="too many faulty in-neighbours"):
        dynamics.run(bad)
    with pytest.raises(HypothesisViolation):
        simulate(bad, runs=2, workers=1)
    tr = dynamics.run(bad.replace(allow_violations=True))  # counterexample searches may run
    assert tr.final.shape == (5, 2)


def test_seed_must_be_nonnegative_int():
    with pytest.raises(ParameterError, match="seed"):
        dynamics.run_streams(-1, 0)


@pytest.mark.parametrize("name", ["paper-2d", "paper-3d"])
def test_a_byzantine_message_with_a_subnormal_coordinate_does_not_stop_the_run(name):
    """Resilience: within the hypotheses the run completes whatever the faulty agents send;
    here they send the fixed point (0, ..., 0, 5e-324). The set does not scale exactly, so the
    rounded-input rule applies (``dynamics``, "Messages"): the subnormal is rounded to 0 in the
    set's scaling, the point is counted as rounding level with its (tiny) bound, and every
    s_i(t) lies in the hull of the normal transmissions of its round."""
    sc = load_scenario(name)
    point = [0.0] * (sc.dimension - 1) + [5e-324]
    sc = sc.replace(
        iterations=5, faulty={"count": sc.n_faulty, "strategy": {"kind": "fixed", "point": point}}
    )
    tr = dynamics.run(sc, seed=0, run_index=0)
    assert np.all(tr.F[np.isfinite(tr.F[..., 0])][:, -1] == 5e-324)  # recorded as sent
    v = tr.violation[np.isfinite(tr.violation)]
    assert tr.n_approx >= v.size > 0 and np.all(v <= dynamics.ROUNDING_TOL_REL * np.abs(tr.Y).max())
    for t in range(sc.iterations):  # s_i(t) in the hull of the round's normal transmissions
        assert hull_contains(tr.Y[t], tr.S[t], tol=1e-9).all()


@pytest.mark.parametrize("lam, ups", [(0.7, 0.93), (2.0, 0.999), (1e-3, 0.61), (3.0, 0.5)])
def test_noise_sd_is_correctly_rounded_at_every_working_precision(lam, ups):
    """σ(t) = λυ^t correctly rounded, whatever the width of the integer interval that tracks
    it (``bits``): a narrow interval only sends more values to the exact fraction."""
    from fractions import Fraction

    from ppadrc.dynamics import _noise_sd

    T = 300
    exact = [float(Fraction(lam) * Fraction(ups) ** t) for t in range(T)]
    for bits in (8, 16, 40, 128):
        assert _noise_sd(lam, ups, T, bits).tolist() == exact, bits


def test_rounded_acceptance_levels():
    """``_accept_rounded``: level 2 when the displacement bound (rho, plus the violation bound
    below the acceptance depth) is within ROUNDING_TOL_REL of the set's small scale, else 3
    (no acceptable point); the bound is returned."""
    from ppadrc.dynamics import ROUNDING_TOL_REL, _accept_rounded

    tol = ROUNDING_TOL_REL
    assert _accept_rounded(5, 3, 0.0, 0.5 * tol, 1.0) == (2, 0.5 * tol)
    assert _accept_rounded(5, 3, 7.0, 2.0 * tol, 1.0) == (3, 2.0 * tol)
    acc, v = _accept_rounded(1, 3, 0.25 * tol, 0.25 * tol, 1.0)
    assert acc == 2 and v == 0.5 * tol * (1.0 + 2.0**-52)
    acc, v = _accept_rounded(1, 3, tol, 0.25 * tol, 1.0)
    assert acc == 3 and v == 1.25 * tol * (1.0 + 2.0**-52)


def test_centre_of_a_rounded_received_set_with_the_relaxed_depth():
    """``centerpoint_of_received_set`` on a set the kernels round first (magnitudes 2^±600):
    the violation includes the rounding rho, with the paper's guarantee and with
    ``centerpoint_depth="n/6"`` (the acceptance depth ceil(m/6))."""
    from ppadrc.dynamics import centerpoint_of_received_set, round_to_scaling

    rng = np.random.default_rng(0)
    pts = rng.standard_normal((7, 2))
    pts[0] *= 2.0**600
    pts[1] *= 2.0**-600
    rho = round_to_scaling(pts.copy(), 7)
    assert 0.0 < rho < np.inf
    s, dep, k, viol, scale = centerpoint_of_received_set(pts)
    s6, dep6, k6, viol6, scale6 = centerpoint_of_received_set(pts, "n/6")
    assert np.array_equal(s, s6) and (dep, k, scale) == (dep6, k6, scale6)
    assert k == 3 and dep >= k and viol == viol6 == rho


def test_generic_randomized_centerpoint_draws_from_the_run_stream(monkeypatch):
    """On the generic path a randomized centerpoint (radon) draws from the run's own
    ``centerpoint`` stream (``RunInputs.centerpoint_seq``): the first call sees a generator in
    that stream's initial state, every later call the same generator."""
    import copy

    from ppadrc import dynamics
    from ppadrc.scenario import load_scenario

    sc = load_scenario("paper-2d").replace(
        centerpoint="radon", iterations=2, faulty={"count": 0, "strategy": {"kind": "silent"}}
    )
    assert dynamics.engine(sc) == "generic"
    seen = []
    real = dynamics._generic_centerpoint

    def spy(alg, pts, rng, *args):
        seen.append((rng, copy.deepcopy(rng.bit_generator.state)))
        return real(alg, pts, rng, *args)

    monkeypatch.setattr(dynamics, "_generic_centerpoint", spy)
    dynamics.run(sc, 3, 1)
    start = np.random.default_rng(dynamics.build_run_inputs(sc, 3, 1).centerpoint_seq)
    assert len(seen) == 2 * sc.n_normal
    assert seen[0][1] == start.bit_generator.state
    assert all(rng is seen[0][0] for rng, _ in seen)


def test_degenerate_error_names_run_round_agent_and_the_exact_point_set():
    from ppadrc.dynamics import _degenerate
    from ppadrc.errors import DegenerateInputError

    pts = np.array([[0.1, 1.0], [2.0**-1074, -3.0]])
    err = _degenerate(7, 3, 2, pts, "no representable centerpoint")
    assert isinstance(err, DegenerateInputError) and err.point_set is pts
    msg = str(err)
    assert msg.startswith("run 7: no representable centerpoint at t=3, agent 2; point set (hex")
    assert all(v.hex() in msg for v in pts.ravel())


def _radon_generic_scenario():
    from ppadrc.scenario import load_scenario

    return load_scenario("paper-2d").replace(
        centerpoint="radon", iterations=2, faulty={"count": 0, "strategy": {"kind": "silent"}}
    )


def test_generic_path_stops_on_a_non_finite_transmission():
    """States near the float64 limit plus noise of scale 1e308 overflow: the generic path stops
    with DegenerateInputError naming the cause, instead of computing with an infinite set."""
    from ppadrc.dynamics import run
    from ppadrc.errors import DegenerateInputError

    sc = _radon_generic_scenario()
    x0 = np.asarray(sc.initial_states) * (1.7e308 / np.abs(sc.initial_states).max())
    sc = sc.replace(initial_states=x0.tolist(), noise={**sc.noise, "scale": 1e308})
    with pytest.raises(DegenerateInputError, match="a normal transmission is not finite at t=0"):
        run(sc, 0, 0)


def test_generic_randomized_results_below_the_guarantee_are_counted(monkeypatch):
    """A randomized algorithm's point below g(m, d) is kept and counted
    (``n_below_guarantee``), not raised: planted once (a point outside the hull, depth 0)."""
    from ppadrc import dynamics

    sc = _radon_generic_scenario()
    real = dynamics._generic_centerpoint
    calls = []

    def plant(alg, pts, rng, *args):
        calls.append(1)
        if len(calls) == 3:
            return pts.max(axis=0) + 1.0, 0, 0.0
        return real(alg, pts, rng, *args)

    monkeypatch.setattr(dynamics, "_generic_centerpoint", plant)
    assert dynamics.run(sc, 3, 1).n_below_guarantee == 1
    monkeypatch.setattr(dynamics, "_generic_centerpoint", real)
    assert dynamics.run(sc, 3, 1).n_below_guarantee == 0


def test_low_depth_records_only_points_that_may_leave_the_normal_hull(monkeypatch):
    """``low_depth`` holds the (t, i) where a (randomized) centerpoint's depth is <= n_f, the
    number of faulty messages in the set: with no faulty agent, a planted point of depth 1
    (below radon's g = 2 for m = 19, counted in ``n_below_guarantee``) is not recorded, a point
    of depth 0 is."""
    from ppadrc import dynamics
    from ppadrc.geometry.depth import halfspace_depth

    x0 = np.random.default_rng(8).standard_normal((20, 2))
    sc = _radon_generic_scenario().replace(initial_states=x0.tolist(), graph={"kind": "complete"})
    real = dynamics._generic_centerpoint
    for planted_depth in (1, 0):

        def plant(alg, pts, rng, *args, planted_depth=planted_depth):
            if plant.calls == 0:
                plant.calls += 1
                p = pts[np.argmax(pts[:, 0])] if planted_depth == 1 else pts.max(axis=0) + 1.0
                assert halfspace_depth(pts, p[None, :])[0] == planted_depth
                return p, planted_depth, 0.0
            return real(alg, pts, rng, *args)

        plant.calls = 0
        monkeypatch.setattr(dynamics, "_generic_centerpoint", plant)
        tr = dynamics.run(sc, 3, 1)
        assert tr.n_below_guarantee == 1
        if planted_depth == 1:
            assert tr.low_depth.shape == (0, 5)
        else:
            assert tr.low_depth.tolist() == [[0, 0, 0, 0, 19]]


def test_generic_batch_equals_single_runs():
    """``run_batch`` on the generic path (no recording) gives each run's final states, bit for
    bit the same as ``run`` (which records every round)."""
    from ppadrc import dynamics

    sc = _radon_generic_scenario()
    finals, _, _ = dynamics.run_batch(sc, 5, range(3))
    for k in range(3):
        assert np.array_equal(finals[k], dynamics.run(sc, 5, k).final)


def test_generic_rounding_level_point_without_certified_depth_is_flagged(monkeypatch):
    """Where the algorithm refuses a set and the rounding-level point found has bound 0 but a
    depth below g, the point keeps the smallest positive bound (2^-1074): it is flagged as a
    rounding-level centre, never passed off as exact."""
    from ppadrc import dynamics
    from ppadrc.errors import DegenerateInputError
    from ppadrc.geometry import rounding_level
    from ppadrc.geometry.registry import get_algorithm

    pts = np.random.default_rng(4).standard_normal((9, 2))
    alg = get_algorithm("exact2d")

    class Refusing:
        name, randomized = alg.name, False

        @staticmethod
        def compute(p, rng):
            raise DegenerateInputError("refused")

    outside = pts.max(axis=0) + 1.0  # depth 0 < g = 3, bound (falsely) 0
    monkeypatch.setattr(rounding_level, "rounding_level_point", lambda p, g, lim: (outside, 0.0))
    p, dep, v = dynamics._generic_centerpoint(Refusing, pts, None, 3, 1, False, 0, 0, 0)
    assert np.array_equal(p, outside) and dep == 0 and v == 2.0**-1074


def test_generic_depth_without_a_certificate_is_the_certified_lower_bound():
    """In d >= 5 (no exact depth), a centre without a proven depth counts with the certified
    lower bound of ``depth_bounds`` (here below the upper bound), never the upper one."""
    from ppadrc.dynamics import _point_depth
    from ppadrc.geometry.depth_bounds import depth_bounds

    pts = np.random.default_rng(0).standard_normal((40, 6))
    p = np.median(pts, axis=0)
    lo, hi = depth_bounds(pts, p[None, :], target=1)[:2]
    assert lo[0] < hi[0]
    assert _point_depth(pts, p, {}, True, 1) == lo[0]
    assert _point_depth(pts, p, {"proven_depth": 3}, True, 1) == 3


def test_run_batch_checks_the_hypotheses_per_graph_draw_unless_told_not_to(monkeypatch):
    """``run_batch``: the hypotheses are checked once for a fixed graph sequence, once per run
    for random graphs, and never with ``check=False``."""
    from ppadrc import dynamics
    from ppadrc.scenario import load_scenario

    calls = []
    real = dynamics.check_hypotheses
    monkeypatch.setattr(
        dynamics, "check_hypotheses", lambda sc, adj: calls.append(1) or real(sc, adj)
    )
    fixed = load_scenario("paper-2d").replace(iterations=3, graph={"kind": "complete"})
    x0 = np.random.default_rng(2).uniform(-1, 1, (7, 2)).round(3).tolist()
    rand = fixed.replace(
        initial_states=x0,
        faulty={"count": 1, "strategy": {"kind": "fixed", "point": [3.0, 3.0]}},
        graph={
            "kind": "random_in_neighbourhoods",
            "min_normal_in": 5,
            "faulty_links": "all",
            "require_rooted_each_round": True,
        },
    )
    for sc, check, expected in (
        (fixed, True, 1),
        (rand, True, 3),
        (rand, False, 0),
        (fixed, False, 0),
    ):
        calls.clear()
        dynamics.run_batch(sc, 0, range(3), check=check)
        assert len(calls) == expected, (sc.graph["kind"], check)
