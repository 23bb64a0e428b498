"""Exact Rényi divergence D_α(Y_x̄₀ ‖ Y_x̄₀′) of PP-ADRC where the proof's coupling holds.

Under the coupling (``coupling.py``) Y from x̄₀′ is Y from x̄₀ with the noise shifted by
c_i(h) = P_i(h) δ_i, P_i(h) = Π_{t<h}(1 − γ_i(t)), and N ↦ Y is a bijection with unit Jacobian
(triangular: η(t) = y(t) − x(t), x(t) a function of y(<t)). Hence, for every α > 1,

    D_α(Y_x̄₀ ‖ Y_x̄₀′) = D_α(N ‖ N + c) = (α/2) Σ_h Σ_i ‖c_i(h)|_β‖² / σ(h)²,   σ(h) = λ υ^h,

(|_β: the noisy dimensions), i.e. D_α/α = M/2 does not depend on α — this is the paper's
eq. ``eq:renyi_inter3`` before its first inequality. If some δ_i has a component on a
noise-free dimension, y_i(0) differs deterministically and D_α = ∞ for every α.

The value is the divergence of Y given the run's non-noise inputs (graphs, faulty agents'
draws, step sizes γ_i(t)), which is the paper's Y_x̄₀(N) (Section III-D: "X and Y are uniquely
determined by the noise sequence N"); by data processing it bounds D_α of Y alone when those
inputs are random and unobserved. It is the divergence of the real-arithmetic mechanism.

Horizon: the first T rounds (the simulated transcript) are summed exactly; the rounds h >= T of
the paper's infinite Y are bounded with γ_l <= γ_i(t) <= γ_m (exact when the step size is
constant: γ_i(t) = γ for all t). The paper's bound αρ·dist² follows from the exact value by
four loosening steps, each reported (``steps``):

1. actual γ_i(t) → γ_l:            Σ_i ‖δ_i‖² Σ_h P_i(h)²/σ(h)²  <=  Σ_i ‖δ_i‖² κ,
                                    κ = υ² / (λ² [υ² − (1 − γ_l)²]);
2. noisy dims → all dims (partial noise only);
3. Σ_i ‖δ_i‖² → n̄ max_i ‖δ_i‖² = n̄ dist²;
4. n̄ → n.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..dynamics import build_run_inputs
from .coupling import CouplingReport, check_coupling, noise_free_components
from .pair import ConfigPair, check_order, check_theorem4_noise

SCHEMA = "ppadrc.privacy_exact/v1"


def _log_ratio(gamma: np.ndarray, lam: float, ups: float) -> np.ndarray:
    """log(P_i(h)/σ(h)) for h = 0..T (shape (T + 1, n̄)): P_i(T) is included for the tail."""
    T, nb = gamma.shape
    lp = np.zeros((T + 1, nb))
    lp[1:] = np.cumsum(np.log1p(-gamma), axis=0)
    h = np.arange(T + 1, dtype=np.float64)[:, None]
    return lp - math.log(lam) - h * math.log(ups)


def shift_energy(
    gamma: np.ndarray, w: np.ndarray, lam: float, ups: float
) -> tuple[float, float, np.ndarray]:
    """M_T = Σ_{h<T} Σ_i w_i P_i(h)²/σ(h)² and the per-agent r_i(T)² = (P_i(T)/σ(T))² used by
    the tail; w_i = ‖δ_i|_β‖². Computed in log space (no underflow of υ^h). Returns (M_T, max
    relative term at h = T−1, r(T)²)."""
    lr = _log_ratio(np.asarray(gamma, dtype=np.float64), lam, ups)
    r2 = np.exp(2.0 * lr)
    MT = float((r2[:-1] * w[None, :]).sum())
    return MT, float(r2[-2].max()) if r2.shape[0] > 1 else 0.0, r2[-1]


def tail_energy(rT2: np.ndarray, w: np.ndarray, g_lo: float, g_hi: float, ups: float):
    """Bounds on Σ_{h>=T} Σ_i w_i P_i(h)²/σ(h)² given γ_i(t) ∈ [g_lo, g_hi] for t >= T:
    Σ_i w_i r_i(T)² / (1 − q²) with q = (1 − γ)/υ, γ = g_hi (lower bound) and g_lo (upper)."""
    base = float((w * rT2).sum())
    q_hi, q_lo = (1.0 - g_lo) / ups, (1.0 - g_hi) / ups

    def geo(q: float) -> float:  # the geometric factor; infinite where q rounds to >= 1
        den = 1.0 - q**2
        return base / den if den > 0 else (0.0 if base == 0 else math.inf)

    return geo(q_lo), geo(q_hi)


@dataclass
class LooseningStep:
    """One step from the exact value to the paper's bound: D_α/α after the step."""

    name: str
    value_over_alpha: float
    factor: float  # value after / value before
    note: str

    def to_json(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class ExactResult:
    """Exact D_α for a pair (see module docstring). All D values are at order ``alpha``."""

    alpha: float
    finite_T: float  # D_α of the first T rounds (the simulated transcript), exact
    infinite_lo: float  # D_α of the infinite Y: lower bound (equal to _hi for constant γ)
    infinite_hi: float
    bound: float  # Theorem 4: α ρ dist²
    rho: float
    dist: float
    verdict: str
    margin: float | None
    reason: str
    steps: list[LooseningStep]
    worst_schedule: float  # D_α with γ_i(t) ≡ γ_l (sup over admissible schedules), infinite Y
    coupling: dict[str, Any] | None
    seed: int
    run: int
    hypotheses_failed: list[str] = field(default_factory=list)
    method: str = "exact-coupling"

    @property
    def exact(self) -> bool:
        return self.infinite_lo == self.infinite_hi

    def to_json(self) -> dict[str, Any]:
        def f(v):
            return None if v is None else (v if math.isfinite(v) else str(v))

        return {
            "schema": SCHEMA,
            "method": self.method,
            "alpha": self.alpha,
            "estimate": f(self.infinite_hi),
            "estimate_lo": f(self.infinite_lo),
            "finite_T": f(self.finite_T),
            "bound": f(self.bound),
            "theorem4_bound": f(self.bound),
            "rho": self.rho,
            "dist": self.dist,
            "rho_dist2": self.rho * self.dist**2,
            "divergence_over_alpha": f(self.infinite_hi / self.alpha),
            "worst_schedule": f(self.worst_schedule),
            "verdict": self.verdict,
            "margin": f(self.margin),
            "reason": self.reason,
            "hypotheses_failed": self.hypotheses_failed,
            "steps": [s.to_json() for s in self.steps],
            "coupling": self.coupling,
            "confidence": None,
            "n_samples": 0,
            "seeds": [self.seed],
            "run": self.run,
        }


def divergence_from_shift(alpha: float, energy: float) -> float:
    """D_α(N ‖ N + c) = α M / 2 for independent Gaussian noise, M = Σ ‖c‖²/σ²."""
    return check_order(alpha) * energy / 2.0


def theorem4_hypotheses(pair: ConfigPair, adj: np.ndarray | None = None) -> list[str]:
    """Theorem 4's hypotheses that fail (empty list: all hold). γ_l > 1 − υ and λ > 0 are
    checked first and raise (``check_theorem4_noise``); here: full noise Σ(t) = λ²υ^{2t} I_d,
    the fault condition eq. ``eq:neighbor`` and repeated reachability of Ḡ(t) (on ``adj``)."""
    sc = pair.sc
    failed = []
    if len(sc.noisy_dims) != sc.dimension:
        failed.append(
            f"noise.dims: Theorem 4 (Algorithm 1) adds noise with covariance λ²υ^(2t) I_d on all "
            f"d = {sc.dimension} dimensions; the scenario has noise on {sc.noisy_dims} only"
        )
    if adj is not None:
        from ..errors import HypothesisViolation
        from ..network.from_scenario import check_hypotheses

        try:
            check_hypotheses(sc.replace(allow_violations=False), adj)
        except HypothesisViolation as exc:
            failed.append(str(exc))
    return failed


def exact_divergence(
    pair: ConfigPair,
    alpha: float = 2.0,
    *,
    seed: int = 0,
    run: int = 0,
    gamma: np.ndarray | None = None,
    coupling: CouplingReport | None | bool = True,
    coupling_runs: int = 2,
) -> ExactResult:
    """Exact D_α(Y_x̄₀ ‖ Y_x̄₀′) for the γ schedule of (seed, run) (or ``gamma``, (T, n̄)).

    ``coupling``: True runs ``check_coupling`` on ``coupling_runs`` runs first; a CouplingReport
    uses that; False/None skips it (the caller asserts the coupling, e.g. in a benchmark). The
    exact value is returned only where the coupling was verified (or skipped); otherwise the
    verdict is ``inapplicable`` with the reason and no value (NaN). δ with a noise-free component
    gives D_α = ∞ (returned as such: it is exact).
    """
    a = check_order(alpha)
    sc = pair.sc
    check_theorem4_noise(sc)
    lam, ups, gl, gm = sc.noise_scale, sc.noise_decay, sc.gamma_l, sc.gamma_m
    rho = sc.rho()
    dist = pair.dist
    bound = a * rho * dist**2
    inputs = None
    if gamma is None:
        inputs = build_run_inputs(sc, seed, run)
        gamma = inputs.gamma
    gamma = np.asarray(gamma, dtype=np.float64)
    if gamma.shape != (sc.iterations, sc.n_normal):
        from ..errors import ParameterError

        raise ParameterError("gamma", f"must have shape (T, n̄) = {(sc.iterations, sc.n_normal)}")
    failed = theorem4_hypotheses(pair, None if inputs is None else inputs.adj)
    rep = None
    if coupling is True:
        rep = check_coupling(pair, seed, coupling_runs)
    elif isinstance(coupling, CouplingReport):
        rep = coupling
    rep_json = None if rep is None else rep.to_json()
    if rep_json is not None:
        rep_json.pop("runs", None)
    d = pair.delta
    w_all = (d**2).sum(axis=1)
    w = (d[:, sc.noisy_dims] ** 2).sum(axis=1)
    steps: list[LooseningStep] = []
    if noise_free_components(pair):
        inf = math.inf
        return ExactResult(
            a,
            inf,
            inf,
            inf,
            bound,
            rho,
            dist,
            "inapplicable" if failed else "refuted",
            None,
            "δ has a component on a noise-free dimension: D_α = ∞ for every α"
            + ("" if not failed else "; Theorem 4's hypotheses fail: " + "; ".join(failed)),
            steps,
            inf,
            rep_json,
            seed,
            run,
            failed,
        )
    if rep is not None and not rep.verified:
        nan = math.nan
        return ExactResult(
            a,
            nan,
            nan,
            nan,
            bound,
            rho,
            dist,
            "inapplicable",
            None,
            f"exact method not applicable: the proof's coupling was not verified ({rep.reason})",
            steps,
            nan,
            rep_json,
            seed,
            run,
            failed,
        )
    MT, _, rT2 = shift_energy(gamma, w, lam, ups)
    if sc.step_size["kind"] == "constant":
        g_lo = g_hi = float(sc.step_size["value"])
    else:
        g_lo, g_hi = gl, gm
    t_lo, t_hi = tail_energy(rT2, w, g_lo, g_hi, ups)
    den = lam**2 * (ups**2 - (1.0 - gl) ** 2)
    kappa = ups**2 / den if den > 0 else math.inf  # γ_l within rounding of 1 - υ
    D_T = a * MT / 2.0
    D_lo, D_hi = a * (MT + t_lo) / 2.0, a * (MT + t_hi) / 2.0
    worst = a * float(w.sum()) * kappa / 2.0
    nb, n = sc.n_normal, sc.n_agents
    vals = [
        ("exact (actual γ_i(t), first T rounds summed, tail bounded)", D_hi / a, ""),
        ("γ_i(t) → γ_l", worst / a, "P_i(h) <= (1 − γ_l)^h; sum of the geometric series"),
        ("noisy dims → all dims", float(w_all.sum()) * kappa / 2.0, "partial noise only"),
        ("Σ_i ‖δ_i‖² → n̄ dist²", nb * dist**2 * kappa / 2.0, f"n̄ = {nb}"),
        ("n̄ → n (Theorem 4's ρ)", n * dist**2 * kappa / 2.0, f"n = {n}"),
    ]
    prev = None
    for name, v, note in vals:
        fac = 1.0 if prev is None or prev == 0 else v / prev
        steps.append(LooseningStep(name, v, fac, note))
        prev = v
    if D_lo > bound:
        verdict, margin = ("inapplicable" if failed else "refuted"), bound - D_lo
        reason = f"exact D_α >= {D_lo:.6g} > αρ·dist² = {bound:.6g}"
    else:
        verdict = "inapplicable" if failed or D_hi > bound else "consistent"
        margin = bound - D_hi
        reason = f"exact D_α <= {D_hi:.6g} <= αρ·dist² = {bound:.6g} (for every α > 1: D_α/α fixed)"
    if failed:
        reason += "; Theorem 4's hypotheses fail: " + "; ".join(failed)
    return ExactResult(
        a,
        D_T,
        D_lo,
        D_hi,
        bound,
        rho,
        dist,
        verdict,
        margin,
        reason,
        steps,
        worst,
        rep_json,
        seed,
        run,
        failed,
    )
