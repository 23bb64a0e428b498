"""Theorem 4 (``th:cgp_rvs``), step by step, on the proof's own formulas.

* ``step/T4-noise-map``: the coupling eq. ``eq:privacy_noise`` η_i′(h) = η_i(h) − Π_{t<h}(1 −
  γ_i(t)) δ_i gives x_i′(h) = x_i(h) + Π_{t<h}(1 − γ_i(t)) δ_i and y′(h) = y(h) for every h —
  the induction checked in exact rational arithmetic along a run (its recorded centerpoints,
  step sizes and noise), plus the floating-point gap of the kernel fed the mapped noise;
* ``step/T4-shift-bound``: Σ_i ‖Δη_i(h)‖² <= n̄ (1 − γ_l)^{2h} dist(x̄₀, x̄₀′)² (exact);
* ``step/T4-exponent-identity``: the completed square of eq. ``renyi_inter2``, pointwise, exact;
* ``step/T4-exponent-integral``: the Gaussian integral it leads to, by numeric integration;
* ``step/T4-geometric-sum``: Σ_h (1 − γ_l)^{2h}/υ^{2h} = υ²/(υ² − (1 − γ_l)²), numerically;
* ``step/T4-condition``: that sum is finite iff υ > 1 − γ_l (Algorithm 1's γ_l > 1 − υ).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..claims.base import Hypothesis, HypothesisResult
from ..claims.sampling import scenario_of
from .base import Step, exact_evidence
from .cases import preset_case, scenario_cases
from .lemma1 import ScenarioStep

F = Fraction


def _fr(x) -> Fraction:
    return x if isinstance(x, Fraction) else Fraction(str(x)) if isinstance(x, str) else F(float(x))


# ------------------------------------------------------------------------------------------
# the coupling
# ------------------------------------------------------------------------------------------


def check_noise_map(
    x0: np.ndarray,
    delta: np.ndarray,
    S: np.ndarray,
    gamma: np.ndarray,
    eta: np.ndarray,
    product: bool = True,
) -> Any:
    """The induction of Theorem 4's proof in exact rational arithmetic. With s_i(h) the run's
    centerpoints (a function of the transmitted y(h) only), x(h+1) = γ s(h) + (1 − γ) x(h) from
    x̄₀ and x′ likewise from x̄₀ + δ with η′ of eq. ``eq:privacy_noise`` (``product`` False:
    η′(h) = η(h) − δ for every h, a planted wrong map). Every y′(h) = x′(h) + η′(h) must equal
    y(h) = x(h) + η(h) exactly, and x′(h) − x(h) = Π_{t<h}(1 − γ(t)) δ. Margin 0 if so, −1 at
    the first mismatch."""
    T, nb, d = eta.shape
    x = [[_fr(v) for v in row] for row in x0]
    xp = [[x[i][k] + _fr(delta[i][k]) for k in range(d)] for i in range(nb)]
    P = [F(1)] * nb
    first = None
    for h in range(T):
        for i in range(nb):
            for k in range(d):
                e = _fr(eta[h, i, k])
                shift = (P[i] if product else F(1)) * _fr(delta[i][k])
                y = x[i][k] + e
                yp = xp[i][k] + (e - shift)
                if first is None and (yp != y or xp[i][k] - x[i][k] != P[i] * _fr(delta[i][k])):
                    first = {"h": h, "i": i, "k": k, "y - y'": float(y - yp)}
        for i in range(nb):
            g = _fr(gamma[h, i])
            for k in range(d):
                s = _fr(S[h, i, k])
                x[i][k] = g * s + (1 - g) * x[i][k]
                xp[i][k] = g * s + (1 - g) * xp[i][k]
            P[i] = P[i] * (1 - g)
    return exact_evidence(
        {"first mismatch": first},
        {"y'(h) = y(h), x'(h) - x(h) = prod_{t<h}(1 - gamma_i(t)) delta_i": True},
        -1.0 if first else 0.0,
        "exact rational arithmetic along the run (recorded s_i(h), γ_i(h), η_i(h))",
        n=T * nb * d,
        product=product,
    )


def kernel_gap(case: dict[str, Any], delta: np.ndarray) -> dict[str, Any]:
    """Floating point: the kernel from x̄₀′ fed z′ = z − Π(1−γ)δ/σ(h) (the proof's map) against
    the kernel from x̄₀ — max |y′ − y| relative to the largest |y| (rounding makes y′(0) differ
    from y(0) in the last bits; the centerpoint kernel may amplify that)."""
    from .. import dynamics
    from .ltv import run_index

    sc = scenario_of(case)
    seed, run = run_index(case, "confirm", 0)
    inp = dynamics.build_run_inputs(sc, seed, run)
    T = sc.iterations
    P = np.ones((T, sc.n_normal))
    P[1:] = np.cumprod(1.0 - inp.gamma[:-1], axis=0)
    sd = dynamics.noise_sd(sc)
    dims = list(sc.noisy_dims)
    shift = (P[:, :, None] * delta[None, :, :])[:, :, dims] / sd[:, None, None]
    inp2 = dynamics.RunInputs(inp.adj, inp.z - shift, inp.fault_u, inp.gamma)
    sc2 = sc.replace(initial_states=sc.initial_states + delta)
    _, rec, _, _ = dynamics._run_one(sc, inp, 1, run)
    _, rec2, _, _ = dynamics._run_one(sc2, inp2, 1, run)
    Y, Y2 = rec[2], rec2[2]
    gap = np.abs(Y2 - Y).max(axis=(1, 2))
    scale = max(float(np.abs(Y).max()), 1e-300)
    return {
        "max |y' - y| / max |y|": float(gap.max() / scale),
        "rounds with y' != y": int(np.count_nonzero(gap)),
        "T": T,
    }


def check_shift_bound(gamma: np.ndarray, delta: np.ndarray, gamma_l: float) -> Any:
    """Σ_i ‖Δη_i(h)‖² <= n̄ (1 − γ_l)^{2h} dist², Δη_i(h) = Π_{t<h}(1 − γ_i(t)) δ_i,
    dist = max_i ‖δ_i‖ (exact rationals). Margin: the smallest relative slack (rhs − lhs)/rhs
    over h (−1 if violated)."""
    T, nb = gamma.shape
    dq = [[_fr(v) for v in row] for row in delta]
    n2 = [sum(v * v for v in row) for row in dq]
    dist2 = max(n2)
    gl = _fr(gamma_l)
    P = [F(1)] * nb
    worst, bad = None, None
    for h in range(T):
        lhs = sum(P[i] * P[i] * n2[i] for i in range(nb))
        rhs = nb * (1 - gl) ** (2 * h) * dist2
        slack = (rhs - lhs) / rhs if rhs else F(0)
        if worst is None or slack < worst:
            worst = slack
        if lhs > rhs and bad is None:
            bad = h
        for i in range(nb):
            P[i] *= 1 - _fr(gamma[h, i])
    return exact_evidence(
        {"min (rhs - lhs)/rhs": float(worst)},
        {"sum_i ||Delta eta_i(h)||^2 <= nbar (1-gamma_l)^{2h} dist^2": True},
        -1.0 if bad is not None else float(worst),
        "exact rational arithmetic",
        n=T,
        first_violation=bad,
    )


# ------------------------------------------------------------------------------------------
# the divergence computation
# ------------------------------------------------------------------------------------------


def check_exponent_identity(alpha, eta, delta, sign: int = -1) -> Any:
    """Pointwise, exact: α‖η‖² + (1 − α)‖η + Δ‖² against the paper's completed square
    ‖η − (1 − α)Δ‖² − ‖(1 − α)Δ‖² + (1 − α)‖Δ‖² (``sign`` = −1, as printed) or the
    corrected ‖η + (1 − α)Δ‖² − ... (``sign`` = +1). Margin 0 if equal, −|difference| else."""
    a = _fr(alpha)
    e = [_fr(v) for v in eta]
    D = [_fr(v) for v in delta]

    def n2(v):
        return sum(c * c for c in v)

    lhs = a * n2(e) + (1 - a) * n2([x + y for x, y in zip(e, D)])
    shifted = [x + sign * (1 - a) * y for x, y in zip(e, D)]
    rhs = n2(shifted) - n2([(1 - a) * y for y in D]) + (1 - a) * n2(D)
    diff = lhs - rhs
    return exact_evidence(
        {"lhs": float(lhs), "rhs": float(rhs)},
        {"lhs = rhs": True},
        0.0 if diff == 0 else -abs(float(diff)),
        "exact rational arithmetic",
        difference=str(diff),
        predicted_difference=str(4 * (1 - a) * sum(x * y for x, y in zip(e, D)))
        if sign == -1
        else "0",
        sign=sign,
    )


def check_exponent_integral(
    alpha: float, delta: float, sigma: float, exponent_sign: float = 1.0
) -> Any:
    """∫ G(x; σ²)^α G(x + Δ; σ²)^{1−α} dx = exp(α(α − 1)Δ²/(2σ²)) by adaptive quadrature
    (scipy.integrate.quad over the real line split at the shifted mean); the per-coordinate
    factor of eq. ``renyi_inter3``. Refuted iff the relative difference exceeds 1e-8 plus
    quad's own error estimate."""
    from scipy.integrate import quad

    a, D, s = float(alpha), float(delta), float(sigma)

    def logg(x):
        return -0.5 * x * x / (s * s) - 0.5 * math.log(2 * math.pi * s * s)

    log_closed = exponent_sign * a * (a - 1) * D * D / (2 * s * s)

    def f(x):  # the integrand divided by the closed form, in log space (no overflow)
        return math.exp(a * logg(x) + (1 - a) * logg(x + D) - log_closed)

    c = -(1 - a) * D  # the Gaussian's centre after completing the square
    w = 40 * s
    i1, e1 = quad(f, c - w, c, limit=200)
    i2, e2 = quad(f, c, c + w, limit=200)
    ratio = i1 + i2
    tol = 1e-8 + e1 + e2
    return exact_evidence(
        {"integral / closed form": ratio},
        {"1": 1.0},
        tol - abs(ratio - 1.0),
        "scipy.integrate.quad on [c - 40σ, c + 40σ] (the tails beyond carry < e^-800)",
        log_closed_form=log_closed,
        renyi_per_coordinate=a * D * D / (2 * s * s),
        quad_error=e1 + e2,
    )


def check_geometric_sum(lam, ups, gamma_l, nbar, n, alpha=2.0, power: int = 2) -> Any:
    """Σ_{h>=0} α n̄ (1 − γ_l)^{2h}/(2λ²υ^{2h}) (the proof's bound, per unit dist²) against
    α n̄ υ²/(2λ²[υ² − (1 − γ_l)²]), and that this is <= αρ with ρ = nυ²/(2λ²[...]) (n >= n̄).
    Numerically: partial sums in double precision to h = H with the exact remainder
    q^{H+1}/(1 − q), q = ((1 − γ_l)/υ)² < 1. Margin: 1e-12 − relative difference. ``power``
    1 plants the closed form with υ, (1 − γ_l) instead of their squares."""
    q = ((1 - gamma_l) / ups) ** 2
    c = alpha * nbar / (2 * lam * lam)
    H = 0
    S, term = 0.0, 1.0
    while term > 1e-18 and H < 100000:
        S += term
        term *= q
        H += 1
    S_inf = S + term / (1 - q)
    closed = alpha * nbar * ups**power / (2 * lam * lam * (ups**power - (1 - gamma_l) ** power))
    rho = n * ups * ups / (2 * lam * lam * (ups * ups - (1 - gamma_l) ** 2))
    rel = abs(c * S_inf - closed) / closed
    margin = min(1e-12 - rel, alpha * rho - closed + 1e-15 * closed)
    return exact_evidence(
        {"sum": c * S_inf, "terms": H},
        {"closed form": closed, "alpha rho": alpha * rho},
        margin,
        "partial sums with the exact geometric remainder",
        q=q,
        relative_difference=rel,
    )


def check_condition(ups: float, gamma_l: float, H: int = 2000, claimed: bool | None = None) -> Any:
    """The sum Σ_h q^h, q = ((1 − γ_l)/υ)², is finite iff υ > 1 − γ_l: with the condition the
    partial sums stay below 1/(1 − q) (checked to h = H); without it every term is >= 1, the
    partial sums reach H + 1 and υ² − (1 − γ_l)² <= 0 (the ρ formula is then not a bound).
    Margin: the gap by which the observed behaviour matches the condition (> 0), −1 if not.
    ``claimed``: the convergence the check is told to expect (default: υ > 1 − γ_l; the
    opposite is a planted failure)."""
    q = ((1 - gamma_l) / ups) ** 2
    cond = ups > 1 - gamma_l if claimed is None else bool(claimed)
    with np.errstate(over="ignore"):
        partial = np.cumsum(q ** np.arange(H + 1.0))
    if cond:
        limit = 1.0 / (1.0 - q) if q < 1 else math.inf
        ok = q < 1 and bool(np.all(partial <= limit * (1 + 1e-12)))
        margin = float(limit * (1 + 1e-12) - partial.max()) / limit if ok else -1.0
    else:
        ok = bool(partial[-1] >= H + 1 - 1e-9) and ups * ups - (1 - gamma_l) ** 2 <= 0
        margin = 1.0 if ok else -1.0
    return exact_evidence(
        {"partial sum at H": float(partial[-1]), "q": q},
        {"finite iff upsilon > 1 - gamma_l": True},
        margin,
        f"partial sums to H = {H}",
        condition=cond,
    )


# ------------------------------------------------------------------------------------------
# the steps
# ------------------------------------------------------------------------------------------


def _privacy_case(profile: str = "default") -> dict[str, Any]:
    case = preset_case("paper-privacy", profile, iterations=30)
    sc = scenario_of(case)
    other = np.asarray(sc.notes["other_initial_states"], dtype=float)
    case["delta"] = (other - sc.initial_states).tolist()
    case["transcripts"] = 1
    return case


@st.composite
def coupling_cases(draw, profile: str = "tiny"):
    case = draw(scenario_cases(profile))
    sc = case["scenario"]
    nb, d = len(sc["initial_states"]), sc["dimension"]
    delta = draw(
        st.lists(st.lists(st.floats(-1, 1), min_size=d, max_size=d), min_size=nb, max_size=nb)
    )
    case["delta"] = delta
    return case


class T4NoiseMap(ScenarioStep):
    id = "step/T4-noise-map"
    number = "Theorem 4"
    label = "eq:privacy_noise"
    statement = (
        r"for any $\mathbf{N}_k \in  R_k$, we define $\mathbf{N}_k'$ by $\eta_i'(h)=\eta_i(h)-"
        r"\prod_{t=0}^{h-1}\left[1-\gamma_i(t)\right]\delta_i$ [...] By induction, we can easily "
        r"obtain that $x_i'(h)=x_i(h)+\prod_{t=0}^{h-1}\left[1-\gamma_i(t)\right]\delta_i, "
        r"h=1,2,\cdots,k$, followed by $y_i(h)=y_i'(h)$."
    )
    reading = (
        "exact rational arithmetic along the case's first transcript (noise on every "
        "dimension: with noise-free dimensions the map does not exist); the kernel's "
        "floating-point gap for the mapped noise is reported, not judged"
    )
    hypotheses = (
        Hypothesis("H-noise-all", r"$\Sigma(t)=\lambda^2\upsilon^{2t} I_d$ on every dimension"),
    )

    def default_case(self, profile: str = "default"):
        return _privacy_case(profile)

    def strategy(self, profile: str = "tiny"):
        return coupling_cases(profile)

    def check_hypotheses(self, case):
        sc = scenario_of(case)
        ok = len(sc.noisy_dims) == sc.dimension and sc.noise_scale > 0
        return [HypothesisResult("H-noise-all", ok, f"noisy dims {sc.noisy_dims}")]

    def confirm(self, case, params, alpha):
        from .ltv import transcript

        tr, gamma = transcript(case, "confirm", 0)
        delta = np.asarray(case["delta"], dtype=float)
        ev = check_noise_map(tr.X[0], delta, tr.S, gamma, tr.N)
        try:
            ev.details["kernel"] = kernel_gap(case, delta)
        except Exception as exc:  # the float gap is informative only
            ev.details["kernel"] = {"error": f"{type(exc).__name__}: {str(exc)[:200]}"}
        return ev


class T4ShiftBound(T4NoiseMap):
    id = "step/T4-shift-bound"
    label = "eq:renyi_inter3"
    statement = (
        r"$\lim_{k\to\infty}\sum\limits_{h=0}^k\bigg[\sum\limits_{i=1}^{\overline{n}}\frac{"
        r"\alpha ||\Delta \eta_i(h)||^2_2}{2\lambda^2\upsilon^{2h}}\bigg] \leq \bigg[\frac{\alpha "
        r"\overline{n}}{2\lambda^2}+\lim_{k\to\infty}\sum\limits_{h=1}^k \frac{\alpha \overline{"
        r"n}(1-\gamma_l)^{2h}}{2\lambda^2\upsilon^{2h}}\bigg]\mathrm{dist}(\overline{\mathbf{x}}"
        r"_0,\overline{\mathbf{x}}_0')^2$"
    )
    reading = "termwise: Σ_i ‖Δη_i(h)‖² <= n̄(1-γ_l)^{2h} dist² for every h, exact rationals"

    def check_hypotheses(self, case):
        return []

    def confirm(self, case, params, alpha):
        from .ltv import transcript

        _, gamma = transcript(case, "confirm", 0)
        return check_shift_bound(gamma, np.asarray(case["delta"]), scenario_of(case).gamma_l)


class T4ExponentIdentity(Step):
    id = "step/T4-exponent-identity"
    number = "Theorem 4"
    label = "eq:renyi_inter2"
    statement = (
        r"$\mathrm{exp}\left(-\frac{\alpha||\eta_i(h)||^2_2}{2\sigma^2(h)}\right)\cdot \mathrm{exp}"
        r"\left(-\frac{(1-\alpha)||\eta_i(h)+\Delta\eta_i(h)||^2_2}{2\sigma^2(h)}\right) = "
        r"\mathrm{exp}\left(-\frac{||\eta_i(h)-(1-\alpha)\Delta\eta_i(h)||^2_2-||(1-\alpha)\Delta"
        r"\eta_i(h)||^2_2+(1-\alpha)||\Delta\eta_i(h)||^2_2}{2\sigma^2(h)}\right)$"
    )
    reading = (
        "the exponents compared pointwise in exact rational arithmetic at random (α, η, Δη); "
        "the corrected sign (η + (1-α)Δη) is reported alongside"
    )

    def default_case(self, profile: str = "default"):
        return {"kind": "exponent", "alpha": "2", "eta": ["1", "1/2"], "delta": ["3/10", "-1/5"]}

    def strategy(self, profile: str = "tiny"):
        q = st.fractions(-5, 5, max_denominator=20).map(str)
        return st.builds(
            lambda a, d, e, D: {"kind": "exponent", "alpha": a, "eta": e[:d], "delta": D[:d]},
            st.fractions(1, 10, max_denominator=10).filter(lambda v: v > 1).map(str),
            st.integers(1, 3),
            st.lists(q, min_size=3, max_size=3),
            st.lists(q, min_size=3, max_size=3),
        )

    def confirm(self, case, params, alpha):
        ev = check_exponent_identity(case["alpha"], case["eta"], case["delta"], -1)
        corr = check_exponent_identity(case["alpha"], case["eta"], case["delta"], +1)
        ev.details["corrected_sign_margin"] = corr.margin
        return ev


class T4ExponentIntegral(Step):
    id = "step/T4-exponent-integral"
    number = "Theorem 4"
    label = "eq:renyi_inter3"
    statement = (
        r"$=\lim_{k\to\infty}\frac{1}{\alpha-1} \mathrm{log}\prod\limits_{h=0}^k\{\prod\limits_{"
        r"i=1}^{\overline{n}}\underset{\eta_i(h){\sim}G((1-\alpha)\Delta\eta_i(h),\sigma^2(h)"
        r"I_d)}{\mathbb{E}}\bigg[\mathrm{exp}\left(-\frac{-||(1-\alpha)\Delta\eta_i(h)||^2_2+(1-"
        r"\alpha)||\Delta\eta_i(h)||^2_2}{2\sigma^2(h)}\right)\bigg]\}=\lim_{k\to\infty}\sum"
        r"\limits_{h=0}^k\bigg[\sum\limits_{i=1}^{\overline{n}}\frac{\alpha ||\Delta \eta_i(h)||"
        r"^2_2}{2\lambda^2\upsilon^{2h}}\bigg]$"
    )
    reading = (
        "per coordinate: ∫ G(x;σ²)^α G(x+Δ;σ²)^{1-α} dx = exp(α(α-1)Δ²/(2σ²)) by numeric "
        "integration at random (α, Δ, σ); then (1/(α-1)) log of it is αΔ²/(2σ²)"
    )

    def default_case(self, profile: str = "default"):
        return {"kind": "integral", "alpha": 2.0, "delta": 0.2236, "sigma": 2.0}

    def strategy(self, profile: str = "tiny"):
        return st.builds(
            lambda a, D, s: {"kind": "integral", "alpha": a, "delta": D, "sigma": s},
            st.floats(1.01, 8.0),
            st.floats(-3.0, 3.0),
            st.floats(0.2, 5.0),
        )

    def confirm(self, case, params, alpha):
        return check_exponent_integral(case["alpha"], case["delta"], case["sigma"])


@st.composite
def rho_params(draw, condition: bool | None = True):
    ups = draw(st.floats(0.3, 0.99))
    if condition is None:
        condition = draw(st.booleans())
    if condition:
        gl = draw(st.floats(1 - ups + 1e-3, 0.99).filter(lambda g: g > 1 - ups + 1e-3))
    else:
        gl = draw(st.floats(0.01, max(0.011, 1 - ups)))
    nbar = draw(st.integers(1, 12))
    return {
        "kind": "rho",
        "lam": draw(st.floats(0.1, 5.0)),
        "ups": ups,
        "gamma_l": gl,
        "nbar": nbar,
        "n": nbar + draw(st.integers(0, 4)),
        "alpha": draw(st.floats(1.01, 10.0)),
    }


class T4GeometricSum(Step):
    id = "step/T4-geometric-sum"
    number = "Theorem 4"
    label = "eq:renyi_inter3"
    statement = (
        r"$\bigg[\frac{\alpha \overline{n}}{2\lambda^2}+\lim_{k\to\infty}\sum\limits_{h=1}^k "
        r"\frac{\alpha \overline{n}(1-\gamma_l)^{2h}}{2\lambda^2\upsilon^{2h}}\bigg]\mathrm{dist}"
        r"(\overline{\mathbf{x}}_0,\overline{\mathbf{x}}_0')^2 \leq \alpha\bigg[\frac{n\upsilon^2}"
        r"{2\lambda^2[\upsilon^2-(1-\gamma_l)^2]}\bigg]\mathrm{dist}(\overline{\mathbf{x}}_0,"
        r"\overline{\mathbf{x}}_0')^2.$"
    )
    reading = "numeric partial sums with the exact remainder, at random parameters with γ_l > 1-υ"
    hypotheses = (Hypothesis("H-step", r"$\gamma_l>1-\upsilon$"),)

    def default_case(self, profile: str = "default"):
        return {
            "kind": "rho",
            "lam": 2.0,
            "ups": 0.75,
            "gamma_l": 0.4,
            "nbar": 5,
            "n": 6,
            "alpha": 2.0,
        }

    def strategy(self, profile: str = "tiny"):
        return rho_params(True)

    def check_hypotheses(self, case):
        ok = case["gamma_l"] > 1 - case["ups"]
        return [HypothesisResult("H-step", ok, f"γ_l = {case['gamma_l']}, υ = {case['ups']}")]

    def confirm(self, case, params, alpha):
        return check_geometric_sum(
            case["lam"], case["ups"], case["gamma_l"], case["nbar"], case["n"], case["alpha"]
        )


class T4Condition(Step):
    id = "step/T4-condition"
    number = "Theorem 4"
    label = "alg:PP-ADRC"
    statement = (
        r"where $0<\gamma_l\leq \gamma_i(t)\leq \gamma_m<1$ and $\gamma_l>1-\upsilon$ [...] As "
        r"derived from the inequality above, there is a decay factor of $(1-\gamma_l)$. "
        r"Therefore, adding a decaying noise is sufficient to achieve privacy preservation."
    )
    reading = (
        "at random (υ, γ_l) on both sides of υ = 1 − γ_l: the proof's series converges iff "
        "υ > 1 − γ_l (partial sums to h = 2000), so the condition is what ρ needs"
    )

    def default_case(self, profile: str = "default"):
        return {
            "kind": "rho",
            "lam": 2.0,
            "ups": 0.75,
            "gamma_l": 0.4,
            "nbar": 5,
            "n": 6,
            "alpha": 2.0,
        }

    def strategy(self, profile: str = "tiny"):
        return rho_params(None)

    def confirm(self, case, params, alpha):
        return check_condition(case["ups"], case["gamma_l"])


STEPS = (
    T4NoiseMap,
    T4ShiftBound,
    T4ExponentIdentity,
    T4ExponentIntegral,
    T4GeometricSum,
    T4Condition,
)
