"""Exact divergence (ppadrc.privacy.exact) against independent oracles: the Gaussian closed form
of a linear transcript (matrix form), numeric integration of the Rényi integral on a small
nonlinear case, and the paper's numbers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from ppadrc.dynamics import build_run_inputs
from ppadrc.errors import HypothesisViolation, ParameterError
from ppadrc.privacy.coupling import CouplingReport
from ppadrc.privacy.exact import (
    divergence_from_shift,
    exact_divergence,
    shift_energy,
    tail_energy,
    theorem4_hypotheses,
)
from ppadrc.privacy.pair import ConfigPair, check_order
from ppadrc.scenario import Scenario, load_scenario


def _scenario(x0, *, lam=1.0, ups=0.8, gl=0.4, gm=0.7, T=12, dims=None, kind="uniform", **kw):
    step = (
        {"kind": "constant", "value": gl, "gamma_l": gl, "gamma_m": gl}
        if kind == "constant"
        else {"kind": "uniform", "gamma_l": gl, "gamma_m": gm}
    )
    data = {
        "schema": "ppadrc.scenario/v1",
        "name": "t",
        "dimension": 2,
        "initial_states": np.asarray(x0).tolist(),
        "faulty": {"count": 0, "strategy": {"kind": "silent"}},
        "graph": {"kind": "complete"},
        "noise": {"scale": lam, "decay": ups, "dims": dims},
        "step_size": step,
        "iterations": T,
        "centerpoint": "exact2d",
        "include_self": True,
    }
    data.update(kw)
    return Scenario.from_json(data)


def linear_gaussian_divergence(W, gamma, sd, x0, x0p, alpha):
    """Oracle: Y = A x̄₀ + B N for x(t+1) = γ(t) ∘ (W y(t)) + (1 − γ(t)) ∘ x(t), y = x + η
    (per coordinate); D_α = (α/2) (AΔ)ᵀ (B Bᵀ)⁻¹ (AΔ) with N scaled to unit variance."""
    T, nb = gamma.shape

    def transcript(x_init, eta):  # one coordinate, eta (T, nb)
        x = x_init.copy()
        out = []
        for t in range(T):
            y = x + eta[t]
            out.append(y)
            x = gamma[t] * (W @ y) + (1 - gamma[t]) * x
        return np.concatenate(out)

    zero = np.zeros((T, nb))
    d = 0.0
    for k in range(x0.shape[1]):
        mean_diff = transcript(x0[:, k], zero) - transcript(x0p[:, k], zero)
        B = np.empty((T * nb, T * nb))
        for c in range(T * nb):
            e = np.zeros(T * nb)
            e[c] = sd[c // nb]
            B[:, c] = transcript(np.zeros(nb), e.reshape(T, nb))
        cov = B @ B.T
        d += alpha / 2 * mean_diff @ np.linalg.solve(cov, mean_diff)
    return d


@given(
    nb=st.integers(1, 4),
    T=st.integers(1, 8),
    alpha=st.floats(1.01, 20),
    seed=st.integers(0, 2**16),
)
def test_closed_form_equals_linear_gaussian(nb, T, alpha, seed):
    """Fixed weights, no faults: the coupling formula equals the full-covariance closed form."""
    rng = np.random.default_rng(seed)
    W = rng.uniform(0.1, 1.0, (nb, nb))
    W /= W.sum(axis=1, keepdims=True)
    gamma = rng.uniform(0.4, 0.7, (T, nb))
    x0 = rng.normal(size=(nb, 2))
    x0p = x0 + rng.normal(size=(nb, 2)) * 0.3
    sd = 1.3 * 0.8 ** np.arange(T)
    oracle = linear_gaussian_divergence(W, gamma, sd, x0, x0p, alpha)
    w = ((x0p - x0) ** 2).sum(axis=1)
    MT, _, _ = shift_energy(gamma, w, 1.3, 0.8)
    assert alpha * MT / 2 == pytest.approx(oracle, rel=1e-8, abs=1e-12)


def test_kernel_linear_case_matches_closed_form():
    """The kernel with one agent and include_self (s_i = y_i: linear) — coupling verified,
    exact value equals the matrix closed form."""
    x0 = np.array([[0.3, -0.2]])
    x0p = np.array([[0.5, 0.1]])
    sc = _scenario(x0)
    pair = ConfigPair(sc, x0, x0p)
    res = exact_divergence(pair, 3.0, seed=1, run=0, coupling_runs=2)
    from ppadrc.dynamics import build_run_inputs, noise_sd

    gamma = build_run_inputs(sc, 1, 0).gamma
    oracle = linear_gaussian_divergence(np.ones((1, 1)), gamma, noise_sd(sc), x0, x0p, 3.0)
    assert res.coupling["verified"]
    assert res.finite_T == pytest.approx(oracle, rel=1e-10)
    assert res.verdict == "consistent"
    assert res.infinite_lo <= res.infinite_hi < res.bound


# --------------------------------------------------------------------------- numeric integration


def _toy_mean1(x0, gamma, faults, rule):
    """One agent in d = 1, T = 2, faulty messages ``faults``; s(0) = median of the received set
    {y(0)} ∪ faults (the 1-D centerpoint). x(1) as a function of y(0) for the rule: 'schedule'
    (γ fixed), 'state' (γ depends on |s − x|), 'true-self' (the set holds x(0), not y(0))."""

    def x1(y0, x):
        pts = [x if rule == "true-self" else y0, *faults]
        s = float(np.median(pts))
        g = gamma if rule != "state" else 0.4 + 0.3 * min(1.0, abs(s - x))
        return g * s + (1 - g) * x

    return x1


def _renyi_2d(x0, delta, alpha, sig, x1):
    """∫∫ p^α q^(1−α) dy0 dy1 by 2-D quadrature of the densities p(y0, y1) = φ(y0 − x0; σ0)
    φ(y1 − x1(y0, x0); σ1) (q: x0 + δ)."""

    def logp(y0, y1, x):
        m1 = x1(y0, x)
        return (
            -((y0 - x) ** 2) / (2 * sig[0] ** 2)
            - ((y1 - m1) ** 2) / (2 * sig[1] ** 2)
            - math.log(2 * math.pi * sig[0] * sig[1])
        )

    f = lambda y1, y0: math.exp(alpha * logp(y0, y1, x0) + (1 - alpha) * logp(y0, y1, x0 + delta))  # noqa: E731
    val, _ = integrate.dblquad(f, -12, 12, -12, 12, epsabs=1e-11, epsrel=1e-9)
    return math.log(val) / (alpha - 1)


def _renyi_1d_outer(x0, delta, alpha, sig, x1, breaks):
    """Same integral with the inner (Gaussian) y1 integral in closed form,
    ∫ φ(y1 − m)^α φ(y1 − m′)^(1−α) dy1 = exp(α(α − 1)(m − m′)²/(2σ1²)), and y0 by quadrature."""

    def f(y0):
        lp = -((y0 - x0) ** 2) / (2 * sig[0] ** 2)
        lq = -((y0 - x0 - delta) ** 2) / (2 * sig[0] ** 2)
        dm = x1(y0, x0) - x1(y0, x0 + delta)
        inner = alpha * (alpha - 1) * dm**2 / (2 * sig[1] ** 2)
        return math.exp(alpha * lp + (1 - alpha) * lq + inner) / math.sqrt(2 * math.pi) / sig[0]

    val, _ = integrate.quad(f, -14, 14, points=breaks, limit=400, epsabs=1e-13, epsrel=1e-11)
    return math.log(val) / (alpha - 1)


TOY = dict(x0=0.2, delta=0.5, gamma=0.45, sig=(1.0, 0.8), faults=(-0.3, 0.9))


def _closed(alpha):
    d, g, sig = TOY["delta"], TOY["gamma"], TOY["sig"]
    return alpha / 2 * (d**2 / sig[0] ** 2 + (1 - g) ** 2 * d**2 / sig[1] ** 2)


def test_closed_form_against_2d_numeric_integration_nonlinear():
    """A nonlinear (median with faults) transcript: the Rényi integral of the true densities
    equals the coupling closed form α/2 (δ²/σ₀² + (1−γ)²δ²/σ₁²)."""
    x1 = _toy_mean1(TOY["x0"], TOY["gamma"], TOY["faults"], "schedule")
    num = _renyi_2d(TOY["x0"], TOY["delta"], 2.0, TOY["sig"], x1)
    assert num == pytest.approx(_closed(2.0), rel=1e-6)


@pytest.mark.parametrize("alpha", [1.5, 2.0, 4.0, 9.0])
def test_closed_form_against_integration_nonlinear(alpha):
    x1 = _toy_mean1(TOY["x0"], TOY["gamma"], TOY["faults"], "schedule")
    num = _renyi_1d_outer(TOY["x0"], TOY["delta"], alpha, TOY["sig"], x1, list(TOY["faults"]))
    assert num == pytest.approx(_closed(alpha), rel=1e-8)


@pytest.mark.parametrize("rule", ["state", "true-self"])
def test_numeric_integration_shows_where_closed_form_fails(rule):
    """Where the coupling breaks (state-dependent γ; own true state in the set) the true
    divergence differs from the coupling formula."""
    x1 = _toy_mean1(TOY["x0"], TOY["gamma"], TOY["faults"], rule)
    breaks = [-1.3, -0.3, 0.0, 0.9, 1.2, 1.7]
    num = _renyi_1d_outer(TOY["x0"], TOY["delta"], 2.0, TOY["sig"], x1, breaks)
    assert abs(num - _closed(2.0)) > 1e-3 * _closed(2.0)


# --------------------------------------------------------------------------- presets and paper


def test_presets_exact_value_and_steps():
    """paper-privacy: one robot moved by (0.1, 0.2), γ ≡ 0.4: D_α = α‖δ‖²/(2λ²(1 − q²)),
    q = 0.6/0.75; the steps are 1 (γ_l = γ), 1 (full noise), n̄ = 5 (one agent moved), n/n̄."""
    pair = ConfigPair.from_scenario(load_scenario("paper-privacy"))
    res = exact_divergence(pair, 2.0, coupling_runs=1)
    w = float((pair.delta**2).sum())
    expected = 2.0 * w / (2 * 4.0 * (1 - (0.6 / 0.75) ** 2))
    assert res.exact and res.infinite_hi == pytest.approx(expected, rel=1e-12)
    assert res.bound == pytest.approx(2.0 * load_scenario("paper-privacy").rho() * pair.dist**2)
    facs = [s.factor for s in res.steps]
    assert facs == pytest.approx([1.0, 1.0, 1.0, 5.0, 6 / 5])
    assert res.steps[-1].value_over_alpha == pytest.approx(res.bound / 2.0)
    assert res.verdict == "consistent"
    swapped = exact_divergence(pair.swapped(), 2.0, coupling=False)
    assert swapped.infinite_hi == pytest.approx(res.infinite_hi, rel=1e-12)


def test_paper_bound_arithmetic():
    """Theorem 4's ρ for Section VI-C (preset ``paper-privacy``) and the bound α ρ dist² that
    ``exact_divergence`` reports, against exact rational arithmetic on the preset's JSON
    numbers: ρ = 25/12 = 2.0833, dist² = 1/20 (to rounding), ρ·dist² = 0.1042; the paper's
    '0.9374 α' is reproduced by (υ − (1 − γ_l))² in place of υ² − (1 − γ_l)²."""
    import json
    from fractions import Fraction as F
    from importlib.resources import files

    raw = json.loads(files("ppadrc").joinpath("presets/paper-privacy.json").read_text())
    n = len(raw["initial_states"]) + raw["faulty"]["count"]
    lam, ups = F(str(raw["noise"]["scale"])), F(str(raw["noise"]["decay"]))
    gl = F(str(raw["step_size"]["gamma_l"]))
    rho = n * ups**2 / (2 * lam**2 * (ups**2 - (1 - gl) ** 2))
    assert rho == F(25, 12)
    x0 = [[F(c) for c in p] for p in raw["initial_states"]]
    x1 = [[F(c) for c in p] for p in raw["notes"]["other_initial_states"]]
    dist2 = sum((a - b) ** 2 for p, q in zip(x0, x1) for a, b in zip(p, q))

    sc = load_scenario("paper-privacy")
    assert sc.rho() == pytest.approx(float(rho), rel=1e-14)
    res = exact_divergence(ConfigPair.from_scenario(sc), 2.0, coupling=False)
    assert res.bound == pytest.approx(float(2 * rho * dist2), rel=1e-14)
    assert abs(dist2 - F(1, 20)) < 1e-15 and round(float(rho * dist2), 4) == 0.1042
    # with the paper's printed dist = 0.2236 (exact dist² = 1/20 gives 0.9375)
    wrong = n * ups**2 / (2 * lam**2 * (ups - (1 - gl)) ** 2)
    assert wrong == F(75, 4) and round(float(wrong) * 0.2236**2, 4) == 0.9374


def test_partial_noise_infinite_and_inapplicable():
    x0 = np.array([[0.0, 0.0], [1.0, 0.5], [0.2, 1.0]])
    sc = _scenario(x0, dims=[0])
    on_free = ConfigPair(sc, x0, x0 + np.array([[0.0, 0.1], [0, 0], [0, 0]]))
    res = exact_divergence(on_free, 2.0, coupling=False)
    assert math.isinf(res.infinite_hi) and res.verdict == "inapplicable"
    assert any("noise.dims" in h for h in res.hypotheses_failed)
    on_noisy = ConfigPair(sc, x0, x0 + np.array([[0.1, 0.0], [0, 0], [0, 0]]))
    res2 = exact_divergence(on_noisy, 2.0, coupling_runs=1)
    assert math.isfinite(res2.infinite_hi) and res2.verdict == "inapplicable"


def test_tail_bounds_bracket_long_horizon():
    """Uniform step sizes: the tail interval after T rounds contains the exact sum of a longer
    horizon with the same schedule prefix."""
    x0 = np.array([[0.0, 0.0], [1.0, 0.5], [0.2, 1.0]])
    xp = x0 + 0.2
    sc = _scenario(x0, T=5)
    long = _scenario(x0, T=200)
    rng = np.random.default_rng(0)
    g = rng.uniform(0.4, 0.7, (200, 3))
    short = exact_divergence(ConfigPair(sc, x0, xp), 2.0, gamma=g[:5], coupling=False)
    full = exact_divergence(ConfigPair(long, x0, xp), 2.0, gamma=g, coupling=False)
    assert short.infinite_lo <= full.finite_T <= short.infinite_hi


@pytest.mark.parametrize("alpha", [1.0, 0.5, -2, float("nan"), float("inf"), "x"])
def test_bad_order(alpha):
    with pytest.raises(ParameterError) as ei:
        check_order(alpha)
    assert ei.value.parameter == "alpha"


def test_bad_shapes_and_hypotheses():
    sc = load_scenario("paper-privacy")
    with pytest.raises(ParameterError) as ei:
        ConfigPair.from_scenario(sc, np.zeros((4, 2)))
    assert ei.value.parameter == "other_initial_states"
    bad = sc.replace(
        allow_violations=True,
        step_size={"kind": "constant", "value": 0.2, "gamma_l": 0.2, "gamma_m": 0.2},
    )
    with pytest.raises(HypothesisViolation, match="gamma_l"):
        exact_divergence(ConfigPair.from_scenario(bad), 2.0, coupling=False)


# --------------------------------------------------------------------------- the formula's parts


def _direct_ratios(gamma, lam, ups):
    """(P_i(h)/σ(h))² for h = 0..T by products: P_i(h) = Π_{t<h}(1 − γ_i(t)), σ(h) = λυ^h."""
    T, nb = gamma.shape
    return np.array(
        [(np.prod(1.0 - gamma[:h], axis=0) / (lam * ups**h)) ** 2 for h in range(T + 1)]
    )


def test_shift_energy_is_the_sum_of_products():
    """M_T, the largest term of the last summed round h = T − 1 and r_i(T)², against the
    products written out (T ≠ n̄, λ ≠ 1)."""
    rng = np.random.default_rng(3)
    gamma = rng.uniform(0.2, 0.9, (4, 3))
    w = np.array([0.5, 2.0, 1.5])
    MT, last, rT2 = shift_energy(gamma, w, 1.7, 0.6)
    r2 = _direct_ratios(gamma, 1.7, 0.6)
    assert MT == pytest.approx(float((r2[:4] * w).sum()), rel=1e-12)
    assert last == pytest.approx(r2[3].max(), rel=1e-12)
    assert rT2 == pytest.approx(r2[4], rel=1e-12)


def test_shift_energy_of_one_round_and_of_none():
    """T = 1: M_1 = Σ_i w_i/λ², the last round is h = 0; T = 0: nothing summed, r(0)² = 1/λ²."""
    MT, last, rT2 = shift_energy(np.full((1, 2), 0.5), np.array([1.0, 3.0]), 2.0, 0.5)
    assert (MT, last) == (pytest.approx(1.0), pytest.approx(0.25))
    assert rT2 == pytest.approx([0.25, 0.25])  # (0.5 / (2 · 0.5))²
    MT, last, rT2 = shift_energy(np.zeros((0, 2)), np.ones(2), 2.0, 0.5)
    assert (MT, last) == (0.0, 0.0) and rT2 == pytest.approx([0.25, 0.25])


def test_tail_energy_is_the_geometric_series():
    """Σ_{k>=0} base·q^(2k), q = (1 − γ)/υ: the lower bound at γ = g_hi, the upper at g_lo;
    infinite where q >= 1 (also q = 1 exactly), zero when nothing is carried."""
    rT2, w = np.array([0.3, 1.1]), np.array([2.0, 0.5])
    base = 0.3 * 2.0 + 1.1 * 0.5

    def series(g):
        return sum(base * ((1.0 - g) / 0.8) ** (2 * k) for k in range(4000))

    lo, hi = tail_energy(rT2, w, 0.4, 0.7, 0.8)
    assert lo == pytest.approx(series(0.7), rel=1e-12) and hi == pytest.approx(series(0.4))
    assert lo < hi
    assert tail_energy(rT2, w, 0.5, 0.5, 0.5) == (math.inf, math.inf)  # q = 1
    lo, hi = tail_energy(rT2, w, 0.1, 0.6, 0.5)  # q = 1.8 (upper) and 0.8 (lower)
    assert lo == pytest.approx(base / (1 - 0.8**2)) and hi == math.inf
    assert tail_energy(rT2, np.zeros(2), 0.1, 0.1, 0.5) == (0.0, 0.0)


def test_divergence_from_shift_is_alpha_m_over_two():
    assert divergence_from_shift(3.0, 0.4) == pytest.approx(0.6)
    with pytest.raises(ParameterError):
        divergence_from_shift(1.0, 0.4)


# --------------------------------------------------------------------------- results and reports

_X0 = np.array([[0.0, 0.0], [1.0, 0.5], [0.2, 1.0]])


def test_report_json_carries_the_result():
    sc = _scenario(_X0, kind="constant", T=6)
    res = exact_divergence(ConfigPair(sc, _X0, _X0 + 0.1), 3.0, seed=4, run=1, coupling=False)
    assert res.exact and res.verdict == "consistent"  # constant γ: the tail is exact
    j = json.loads(json.dumps(res.to_json()))
    assert j["schema"] == "ppadrc.privacy_exact/v1" and j["method"] == "exact-coupling"
    assert (j["alpha"], j["estimate"], j["estimate_lo"], j["finite_T"]) == (
        3.0,
        res.infinite_hi,
        res.infinite_lo,
        res.finite_T,
    )
    assert j["bound"] == j["theorem4_bound"] == res.bound and (j["rho"], j["dist"]) == (
        res.rho,
        res.dist,
    )
    assert j["rho_dist2"] == pytest.approx(res.rho * res.dist**2)
    assert j["divergence_over_alpha"] == pytest.approx(res.infinite_hi / 3.0)
    assert j["worst_schedule"] == res.worst_schedule and j["margin"] == res.margin > 0
    assert (j["verdict"], j["reason"], j["hypotheses_failed"]) == ("consistent", res.reason, [])
    assert j["steps"] == [
        {"name": s.name, "value_over_alpha": s.value_over_alpha, "factor": s.factor, "note": s.note}
        for s in res.steps
    ]
    assert (j["coupling"], j["confidence"], j["n_samples"], j["seeds"], j["run"]) == (
        None,
        None,
        0,
        [4],
        1,
    )
    assert res.finite_T < res.infinite_lo  # the tail adds to the first T rounds


def test_uniform_step_sizes_give_an_interval_and_the_defaults():
    """Uniform γ: the tail is bounded, not exact. Defaults: α = 2 and the schedule of (seed 0,
    run 0); the coupling is checked on two runs and reported without its per-run records."""
    sc = _scenario(_X0, T=5)
    pair = ConfigPair(sc, _X0, _X0 + 0.1)
    res = exact_divergence(pair)
    assert not res.exact and res.infinite_lo < res.infinite_hi and res.alpha == 2.0
    g = build_run_inputs(sc, 0, 0).gamma
    same = exact_divergence(pair, 2.0, gamma=g, coupling=False)
    assert (same.infinite_lo, same.infinite_hi) == (res.infinite_lo, res.infinite_hi)
    other = exact_divergence(pair, 2.0, gamma=build_run_inputs(sc, 1, 0).gamma, coupling=False)
    assert other.infinite_hi != res.infinite_hi  # the schedule matters
    assert res.coupling["verified"] and res.coupling["n_runs"] == 2 and "runs" not in res.coupling


def test_a_schedule_below_gamma_l_is_refuted():
    """γ_i(t) < γ_l (passed as ``gamma``): the exact value exceeds αρ·dist²."""
    sc = _scenario(_X0, T=6)
    res = exact_divergence(
        ConfigPair(sc, _X0, _X0 + 0.1), 2.0, gamma=np.full((6, 3), 0.05), coupling=False
    )
    assert res.verdict == "refuted" and res.infinite_lo > res.bound
    assert res.margin == res.bound - res.infinite_lo < 0 and res.reason.startswith("exact D_α >=")


def test_an_unverified_coupling_gives_no_value():
    sc = _scenario(_X0, T=5)
    rep = CouplingReport(False, "a planted reason", 0, [], "t")
    res = exact_divergence(ConfigPair(sc, _X0, _X0 + 0.1), coupling=rep)
    assert res.verdict == "inapplicable" and "a planted reason" in res.reason
    assert math.isnan(res.infinite_hi) and math.isnan(res.worst_schedule) and res.margin is None
    j = res.to_json()
    assert (j["estimate"], j["margin"], j["coupling"]["verified"]) == ("nan", None, False)


def test_noise_free_shift_reports_infinity_and_the_failed_hypothesis():
    sc = _scenario(_X0, dims=[0], T=5)
    res = exact_divergence(
        ConfigPair(sc, _X0, _X0 + np.array([[0.0, 0.1], [0, 0], [0, 0]])), coupling=False
    )
    assert "noise-free dimension" in res.reason and "Theorem 4's hypotheses fail" in res.reason
    j = res.to_json()
    assert (j["estimate"], j["finite_T"], j["margin"], j["verdict"]) == (
        "inf",
        "inf",
        None,
        "inapplicable",
    )


def test_a_violated_fault_condition_makes_the_result_inapplicable():
    """Two faulty of n = 7 on the complete graph: 3·2 < 6 fails; the value is still computed."""
    sc = load_scenario("paper-privacy")
    bad = sc.replace(
        allow_violations=True, iterations=5, faulty={**sc.to_json()["faulty"], "count": 2}
    )
    pair = ConfigPair.from_scenario(bad)
    assert theorem4_hypotheses(pair) == []  # no graphs given: only the noise is checked
    res = exact_divergence(pair, coupling=False)
    assert res.hypotheses_failed and "graph / faulty" in res.hypotheses_failed[0]
    assert res.verdict == "inapplicable" and math.isfinite(res.infinite_hi)
    assert res.infinite_hi <= res.bound and "Theorem 4's hypotheses fail" in res.reason
    assert res.reason.startswith("exact D_α <=")  # the value's reason comes first


def test_a_schedule_of_the_wrong_shape_is_refused():
    sc = _scenario(_X0, T=5)
    with pytest.raises(ParameterError) as ei:
        exact_divergence(ConfigPair(sc, _X0, _X0 + 0.1), gamma=np.zeros((5, 2)), coupling=False)
    assert ei.value.parameter == "gamma"


def test_a_constant_step_inside_its_range_has_an_exact_tail():
    """γ_i(t) ≡ 0.5 with [γ_l, γ_m] = [0.4, 0.7]: the tail is summed with the constant, so the
    infinite Y's value is exact, α/2 Σ_i ‖δ_i‖² / (λ²(1 − (0.5/υ)²))."""
    step = {"kind": "constant", "value": 0.5, "gamma_l": 0.4, "gamma_m": 0.7}
    sc = _scenario(_X0, T=5, lam=1.5, step_size=step)
    res = exact_divergence(ConfigPair(sc, _X0, _X0 + 0.1), coupling=False)
    expected = 2.0 / 2 * (3 * 0.02) / (1.5**2 * (1.0 - (0.5 / 0.8) ** 2))
    assert res.exact and res.infinite_hi == pytest.approx(expected, rel=1e-12)
    kappa = 0.8**2 / (1.5**2 * (0.8**2 - 0.6**2))  # step 1: γ → γ_l = 0.4
    assert res.worst_schedule == pytest.approx(2.0 / 2 * (3 * 0.02) * kappa, rel=1e-12)
    assert res.margin == res.bound - res.infinite_hi > 0


def test_gamma_l_within_rounding_of_one_minus_upsilon_gives_an_infinite_bound():
    """γ_l = 0.25000000000000006 > 1 − υ = 0.25, but υ² − (1 − γ_l)² rounds to 0: κ and ρ are
    infinite (the paper's bound says nothing); the exact value (constant γ = 0.5) is finite."""
    gl = 0.25000000000000006
    step = {"kind": "constant", "value": 0.5, "gamma_l": gl, "gamma_m": 0.7}
    sc = _scenario(_X0, T=5, ups=0.75, step_size=step)
    res = exact_divergence(ConfigPair(sc, _X0, _X0 + 0.1), coupling=False)
    assert res.bound == res.worst_schedule == res.steps[-1].value_over_alpha == math.inf
    assert math.isfinite(res.infinite_hi) and res.verdict == "consistent"


def test_a_value_above_the_bound_outside_the_hypotheses_is_inapplicable():
    """γ_i(t) < γ_l with noise on dimension 0 only (δ on it): above αρ·dist², but Theorem 4's
    full-noise hypothesis fails, so the verdict is inapplicable, not refuted."""
    sc = _scenario(_X0, T=6, dims=[0])
    shift = np.array([[0.1, 0.0], [0.1, 0.0], [0.0, 0.0]])
    res = exact_divergence(
        ConfigPair(sc, _X0, _X0 + shift), gamma=np.full((6, 3), 0.05), coupling=False
    )
    assert res.infinite_lo > res.bound and res.margin < 0
    assert res.verdict == "inapplicable" and any("noise.dims" in h for h in res.hypotheses_failed)


def test_identical_configurations_have_divergence_zero_at_the_bound():
    """x̄₀ = x̄₀′ (δ = 0, dist = 0): the exact D_α is 0 and equals the bound αρ·dist² = 0, which
    is consistent (the bound is not exceeded); every loosening step is 0, with factor 1."""
    sc = _scenario(_X0, T=5)
    res = exact_divergence(ConfigPair(sc, _X0, _X0.copy()), coupling=False)
    assert res.infinite_lo == res.infinite_hi == res.bound == 0.0
    assert res.verdict == "consistent" and res.margin == 0.0
    assert [s.value_over_alpha for s in res.steps] == [0.0] * len(res.steps)
    assert [s.factor for s in res.steps] == [1.0] * len(res.steps)
