"""Section V-B: (ε, δ)-DP of PP-ADRC — Lemma 6 summed over rounds vs the tight composition.

Neighbouring configurations (Definition 12): one agent's initial state moves by ‖δ‖ <= ℓ. Under
the proof's coupling the transcript is the composition of Gaussian mechanisms with
sensitivities Δ_h = ℓ P(h) <= ℓ(1 − γ_l)^h and noise σ(h) = λυ^h, so it is exactly μ-GDP with

    μ² = Σ_h Δ_h²/σ(h)²  (worst schedule γ ≡ γ_l, infinite horizon: μ² = (ℓ/λ)²/(1 − q²),
    q = (1 − γ_l)/υ), and its tight privacy curve is δ(ε) = Φ(−ε/μ + μ/2) − e^ε Φ(−ε/μ − μ/2).

* ``lemma6``: the paper's per-round ε(h) = √(2 log(1.25/δ(h))) ℓ(1−γ_l)^h/(λυ^h) (Dwork–Roth
  Theorem A.1, valid only for ε(h) < 1, flagged), summed with δ = Σ_h δ(h), δ(h) = δ/T.
* ``tight``: the GDP curve above (exact for the composition; ε(δ) by root finding).
* ``cgp_to_dp``: from D_α <= α r (r = ρ ℓ² for Theorem 4's ρ, or r = μ²/2 exact):
  ε = r + 2√(r log(1/δ)) (the classical zCDP conversion) and the sharper
  ε = min_α [α r + (log(1/δ) + (α−1) log(1 − 1/α) − log α)/(α − 1)] (Canonne–Kamath–Steinke
  2020, Prop. 12).
* ``crosscheck_dp_accounting``: the same composition with Google's dp-accounting PLD and RDP
  accountants (optional extra ``crosscheck``; ImportError names it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize, stats

from ..errors import ParameterError
from ..scenario import Scenario
from .pair import check_theorem4_noise

SCHEMA = "ppadrc.privacy_dp/v1"


def _check_delta(delta: float) -> float:
    d = float(delta)
    if not 0.0 < d < 1.0:
        raise ParameterError("delta", f"δ must lie in (0, 1); got {delta!r}")
    return d


def _check_ell(ell: float) -> float:
    e = float(ell)
    if not (math.isfinite(e) and e > 0):
        raise ParameterError("ell", f"the neighbouring distance ℓ must be > 0; got {ell!r}")
    return e


def sensitivities(sc: Scenario, ell: float, horizon: int | None = None) -> np.ndarray:
    """Δ_h/σ(h) = ℓ(1 − γ_l)^h/(λ υ^h) for h < horizon (default T)."""
    check_theorem4_noise(sc)
    H = sc.iterations if horizon is None else int(horizon)
    q = (1.0 - sc.gamma_l) / sc.noise_decay
    return ell / sc.noise_scale * q ** np.arange(H, dtype=np.float64)


def gdp_mu(sc: Scenario, ell: float, horizon: int | None = None) -> float:
    """μ of the composition: √(Σ_h (Δ_h/σ_h)²); horizon None = infinite (closed form)."""
    check_theorem4_noise(sc)
    ell = _check_ell(ell)
    if horizon is None:
        q = (1.0 - sc.gamma_l) / sc.noise_decay
        return ell / sc.noise_scale / math.sqrt(1.0 - q * q)
    return float(np.sqrt((sensitivities(sc, ell, horizon) ** 2).sum()))


def gdp_delta(mu: float, eps: float) -> float:
    """Tight δ(ε) of μ-GDP."""
    if mu == 0:
        return 0.0
    return float(
        stats.norm.cdf(-eps / mu + mu / 2) - math.exp(eps) * stats.norm.cdf(-eps / mu - mu / 2)
    )


def gdp_epsilon(mu: float, delta: float) -> float:
    """Smallest ε >= 0 with δ(ε) <= δ for μ-GDP (δ(ε) decreasing)."""
    delta = _check_delta(delta)
    if gdp_delta(mu, 0.0) <= delta:
        return 0.0
    hi = 1.0
    while gdp_delta(mu, hi) > delta:
        hi *= 2.0
    return float(optimize.brentq(lambda e: gdp_delta(mu, e) - delta, 0.0, hi, xtol=1e-12))


def lemma6(sc: Scenario, ell: float, delta: float, horizon: int | None = None) -> dict[str, Any]:
    """Σ_h ε(h) with δ(h) = δ/H over H = T rounds (the paper's 'simply sum')."""
    delta = _check_delta(delta)
    H = sc.iterations if horizon is None else int(horizon)
    r = sensitivities(sc, _check_ell(ell), H)
    dh = delta / H
    eps_h = math.sqrt(2.0 * math.log(1.25 / dh)) * r
    return {
        "epsilon": float(eps_h.sum()),
        "delta": delta,
        "delta_per_round": dh,
        "rounds": H,
        "max_epsilon_h": float(eps_h.max()),
        "theorem_A1_valid": bool(eps_h.max() < 1.0),
        "note": "Dwork-Roth Theorem A.1 needs ε(h) < 1 for every round",
    }


def cgp_to_dp(r: float, delta: float) -> dict[str, float]:
    """ε from D_α <= α r for all α > 1: classical and Canonne–Kamath–Steinke conversions."""
    delta = _check_delta(delta)
    L = math.log(1.0 / delta)
    classical = r + 2.0 * math.sqrt(r * L)

    def f(a: float) -> float:
        return a * r + (L + (a - 1.0) * math.log1p(-1.0 / a) - math.log(a)) / (a - 1.0)

    a0 = 1.0 + math.sqrt(L / r) if r > 0 else 1e6
    res = optimize.minimize_scalar(f, bounds=(1.0 + 1e-9, max(10.0 * a0, 10.0)), method="bounded")
    return {"classical": classical, "cks": float(min(res.fun, classical))}


@dataclass
class DPReport:
    scenario: str
    ell: float
    delta: float
    rows: list[dict[str, Any]]
    crosscheck: dict[str, Any] | None = None
    params: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": SCHEMA,
            "scenario": self.scenario,
            "ell": self.ell,
            "delta": self.delta,
            "params": self.params,
            "table": self.rows,
            "crosscheck": self.crosscheck,
        }


def dp_report(
    sc: Scenario, ell: float, delta: float = 1e-5, *, crosscheck: bool = False
) -> DPReport:
    """The DP comparison table at one δ for the scenario's λ, υ, γ_l, n, T."""
    delta, ell = _check_delta(delta), _check_ell(ell)
    check_theorem4_noise(sc)
    T = sc.iterations
    mu_T, mu_inf = gdp_mu(sc, ell, T), gdp_mu(sc, ell, None)
    rho = sc.rho()
    l6 = lemma6(sc, ell, delta)
    conv_paper = cgp_to_dp(rho * ell**2, delta)
    conv_exact = cgp_to_dp(mu_inf**2 / 2.0, delta)
    rows = [
        {
            "method": "Lemma 6, summed over T rounds (δ(h) = δ/T)",
            "epsilon": l6["epsilon"],
            "delta": delta,
            "valid": l6["theorem_A1_valid"],
            "detail": l6,
        },
        {
            "method": "Theorem 4 ρ → DP (classical zCDP conversion)",
            "epsilon": conv_paper["classical"],
            "delta": delta,
            "r": rho * ell**2,
        },
        {
            "method": "Theorem 4 ρ → DP (Canonne–Kamath–Steinke)",
            "epsilon": conv_paper["cks"],
            "delta": delta,
            "r": rho * ell**2,
        },
        {
            "method": "exact Rényi (μ²/2) → DP (CKS)",
            "epsilon": conv_exact["cks"],
            "delta": delta,
            "r": mu_inf**2 / 2.0,
        },
        {
            "method": "tight: Gaussian DP composition, T rounds",
            "epsilon": gdp_epsilon(mu_T, delta),
            "delta": delta,
            "mu": mu_T,
        },
        {
            "method": "tight: Gaussian DP composition, infinite horizon",
            "epsilon": gdp_epsilon(mu_inf, delta),
            "delta": delta,
            "mu": mu_inf,
        },
    ]
    cc = crosscheck_dp_accounting(sc, ell, delta) if crosscheck else None
    return DPReport(
        sc.name,
        ell,
        delta,
        rows,
        cc,
        {
            "lambda": sc.noise_scale,
            "upsilon": sc.noise_decay,
            "gamma_l": sc.gamma_l,
            "n": sc.n_agents,
            "T": T,
            "rho": rho,
        },
    )


def crosscheck_dp_accounting(
    sc: Scenario, ell: float, delta: float, *, tail_tol: float = 1e-12
) -> dict[str, Any]:
    """ε at δ from dp-accounting's PLD and RDP accountants for the composition of the Gaussian
    rounds h < H, H the first round with Σ_{h>=H} (Δ_h/σ_h)² <= tail_tol · μ² (the rest is
    below the accountants' discretisation)."""
    try:
        import dp_accounting
        from dp_accounting import pld, rdp
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "the dp-accounting cross-check needs the optional 'crosscheck' extra "
            "(pip install 'ppadrc[crosscheck]' or pip install dp-accounting)"
        ) from exc
    import importlib.metadata as md

    r = sensitivities(sc, ell, sc.iterations)
    c = np.cumsum((r**2)[::-1])[::-1]
    H = int(np.argmax(c <= tail_tol * c[0])) if np.any(c <= tail_tol * c[0]) else r.size
    events = [dp_accounting.GaussianDpEvent(float(1.0 / v)) for v in r[:H]]
    ev = dp_accounting.ComposedDpEvent(events)
    acc = pld.PLDAccountant(value_discretization_interval=1e-4)
    acc.compose(ev)
    orders = [1 + x / 10.0 for x in range(1, 100)] + list(range(11, 200))
    racc = rdp.RdpAccountant(orders)
    racc.compose(ev)
    return {
        "dp_accounting_version": md.version("dp-accounting"),
        "rounds_composed": H,
        "pld_epsilon": float(acc.get_epsilon(delta)),
        "rdp_epsilon": float(racc.get_epsilon(delta)),
        "gdp_epsilon_same_rounds": gdp_epsilon(float(np.sqrt((r[:H] ** 2).sum())), delta),
    }


def plot_epsilon_delta(sc: Scenario, ell: float, path: str, deltas=None) -> str:
    """ε-versus-δ plot of the rows of ``dp_report`` (PNG at ``path``). Needs matplotlib (the
    optional ``plots`` extra)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError(
            "plotting needs matplotlib, in the optional 'plots' extra: pip install 'ppadrc[plots]'"
        ) from exc
    ds = np.logspace(-12, -2, 41) if deltas is None else np.asarray(deltas, dtype=float)
    reps = [dp_report(sc, ell, float(d)) for d in ds]
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, row in enumerate(reps[0].rows):
        ax.loglog(ds, [r.rows[k]["epsilon"] for r in reps], label=row["method"])
    ax.set_xlabel("δ")
    ax.set_ylabel("ε")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
