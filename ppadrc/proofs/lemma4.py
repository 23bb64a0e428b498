"""Lemma 4 (``lm:variance``) and Lemma 5 (``lm:accuracy``), step by step.

ξ is x̄(T) averaged over the normal agents (they agree up to the disagreement at T); per run,
ψ is the average row of Ψ_{T,0} (its rows agree as T grows, ``step/T1-weak-ergodicity``), so
ξ − ψ x̄₀ is the agent-average of the noise term of eq1. The variance chain

    var(ξ_k) <= (1/n̄) lim Σ_q Σ_j [Ψ_{t+1,q}ᵀ Ψ_{t+1,q}]_jj var([v]_jk(q))   (first step)
             =  λ²/(1 − υ²)                                                 (second step)

is checked term by term: the first inequality by Monte Carlo (the right side is random here:
its expectation over runs), the second per run with a rigorous upper bound of the limit from a
finite transcript: (1/n̄)‖Ψ_{t+1,q}‖_F² <= max_i ‖[Ψ_{T,q}]_i‖² for t + 1 >= T (rows of Ψ_{t+1,q}
are convex combinations of those of Ψ_{T,q}) and <= 1 for q >= T.
"""

from __future__ import annotations

import math

import numpy as np

from ..claims.base import Evidence
from ..claims.sampling import scenario_of
from ..claims.stats import (
    clopper_pearson_upper,
    mean_bounds,
    variance_lower_bound,
    variance_upper_bound,
)
from .base import exact_evidence
from .cases import preset_case
from .theorem1 import MCScenarioStep, confirm_mean_zero, explore_mean_zero, summaries


def _sb2(sc) -> float:
    return sc.noise_scale**2 / (1.0 - sc.noise_decay**2)


# ------------------------------------------------------------------------------------------
# core checks
# ------------------------------------------------------------------------------------------


def check_var_first(xi_k: np.ndarray, b_k: np.ndarray, alpha: float) -> Evidence:
    """var(ξ_k) <= E[b_k] with b_k = (1/n̄) Σ_q ‖Ψ_{T,q}‖_F² var([v]_jk(q)) per run: refuted iff
    the lower confidence bound of var(ξ_k) (α/2) exceeds the upper bound of E[b_k] (α/2)."""
    s2, vlo = variance_lower_bound(xi_k, alpha / 2)
    if np.ptp(b_k) == 0:
        mb, bhi = float(b_k[0]), float(b_k[0])
    else:
        mb, _, _, bhi = mean_bounds(b_k, alpha / 2)
    return Evidence(
        estimate={"var(xi_k)": s2, "E[chain term]": mb},
        bound={"lower var(xi_k)": vlo, "upper E[chain term]": bhi},
        claimed={"var(xi_k) <= E[(1/n) sum_q sum_j [Psi^T Psi]_jj var(v_jk(q))]": True},
        margin=bhi - vlo,
        method="variance lower bound (chi-square / fourth moment) and Student t upper bound, "
        "α/2 each",
        alpha=alpha,
        n=int(xi_k.size),
    )


def check_var_equality(b_upper: np.ndarray, target: float) -> Evidence:
    """The chain's '=': lim (1/n̄) Σ_q Σ_j [ΨᵀΨ]_jj var(v_jk(q)) = λ²/(1 − υ²). ``b_upper``: per
    run a rigorous upper bound of that limit (module docstring). Refuted iff some run's bound
    is below λ²/(1 − υ²) by more than 1e-12 relative (then '=' fails for that realisation;
    '<=' is what holds)."""
    worst = float(np.min(b_upper))
    margin = worst - target * (1 - 1e-12)
    return exact_evidence(
        {"max_run upper bound of the limit": float(np.max(b_upper)), "min_run": worst},
        {"lambda^2/(1-upsilon^2)": target},
        margin,
        "per run: Σ_{q<T} σ_q² max_i ‖[Ψ_{T,q}]_i‖² + λ²υ^{2T}/(1-υ²) >= the limit",
        n=int(b_upper.size),
        ratio=worst / target,
    )


def check_lk(x: np.ndarray, lo: float, hi: float, side: str, alpha: float) -> Evidence:
    """l_k >= 0, i.e. E[ξ_k] ∈ [min_k, max_k]: on the side fixed on exploration runs, refuted
    iff the one-sided Student t bound of E[ξ_k] lies beyond min_k (upper bound < min_k) or
    max_k (lower bound > max_k)."""
    m, _, lcb, ucb = mean_bounds(x, alpha)
    margin = ucb - lo if side == "min" else hi - lcb
    return Evidence(
        estimate={"E[xi_k]": m, "l_k": min(m - lo, hi - m)},
        bound={"upper" if side == "min" else "lower": ucb if side == "min" else lcb},
        claimed={"[min_k, max_k]": [lo, hi]},
        margin=margin,
        method="one-sided Student t bound of E[ξ_k] on the side fixed on exploration runs",
        alpha=alpha,
        n=int(np.size(x)),
        details={"side": side},
    )


def check_chebyshev_centre(x: np.ndarray, c0: np.ndarray, c: float, alpha: float) -> Evidence:
    """P{|ξ_k − c0| <= c} >= 1 − var(ξ_k)/c² (per-run centres ``c0``): refuted iff the
    Clopper-Pearson upper bound (α/2) of the probability is below 1 − (upper bound (α/2) of
    var(ξ_k))/c²."""
    hits = int(np.count_nonzero(np.abs(x - c0) <= c))
    ucb = clopper_pearson_upper(hits, x.size, alpha / 2)
    v, vhi = variance_upper_bound(x, alpha / 2)
    claimed = 1 - vhi / (c * c)
    return Evidence(
        estimate={"P": hits / x.size, "var(xi_k)": v, "E[xi_k - centre]": float(np.mean(x - c0))},
        bound={"upper P": ucb, "upper var": vhi},
        claimed={"1 - var/c^2": claimed},
        margin=ucb - claimed,
        method="Clopper-Pearson upper bound and variance upper bound, α/2 each",
        alpha=alpha,
        n=int(x.size),
        details={"c": c},
    )


# ------------------------------------------------------------------------------------------
# the steps
# ------------------------------------------------------------------------------------------


class L4Mean(MCScenarioStep):
    id = "step/L4-mean"
    number = "Lemma 4"
    label = "lm:variance (proof)"
    statement = (
        r"by using the independence and zero mean of the noise, along with the strong ergodicity "
        r"[...] we can obtain that $\mathbb{E}\left[\xi_k\right]=\lim\limits_{t\rightarrow "
        r"\infty}\mathbb{E}\left[[\Psi_{t+1,0}]_i[\overline{\mathbf{x}}_0]^k\right]=\psi "
        r"[\overline{\mathbf{x}}_0]^k.$"
    )
    reading = (
        "E[ξ_k − ψ x̄₀^k] = 0 with ψ the average row of Ψ_{T,0} per run: exploration picks k "
        "and the sign, confirmation a one-sided Student t bound (refuted iff > 0)"
    )

    def explore(self, case):
        s = summaries(case, "explore")
        D = np.array([r["xi"] - r["psi"] @ scenario_of(case).initial_states for r in s])
        return explore_mean_zero(D)

    def confirm(self, case, params, alpha):
        s = summaries(case, "confirm")
        x0 = scenario_of(case).initial_states
        D = np.array([r["xi"] - r["psi"] @ x0 for r in s])
        k = int(params["coord"])
        ev = confirm_mean_zero(D[:, k], float(params["sign"]), alpha, "xi_k - psi x0^k")
        ev.details.update(
            {
                "k": k,
                "E[xi]": np.array([r["xi"] for r in s]).mean(axis=0),
                "E[psi x0]": np.array([r["psi"] @ x0 for r in s]).mean(axis=0),
            }
        )
        return ev


class L4VarFirst(MCScenarioStep):
    id = "step/L4-var-first"
    number = "Lemma 4"
    label = "lm:variance (proof)"
    statement = (
        r"Then for the variance, using $\mathbf{H}(t)\leq \mathbf{M}(t)$, one derives "
        r"$\operatorname{var}(\xi_k)\leq\frac{1}{\overline{n}}\lim\limits_{t\rightarrow \infty}"
        r"\sum_{q=0}^{t} \sum_{j=1}^{\overline{n}}\left[\Psi_{t+1,q}^T\Psi_{t+1,q}\right]_{jj}"
        r"\text{var}([\mathbf{v}]_{jk}(q))$"
    )
    reading = (
        "t + 1 = T, the right side per run (random here: the weights depend on the noise and on "
        "the faulty messages) and its expectation over runs; every k (also noise-free ones, "
        "where the right side is 0). Exploration picks k with the largest var/right side"
    )
    default_preset = "paper-2d-partial"

    def explore(self, case):
        s = summaries(case, "explore")
        X = np.array([r["xi"] for r in s])
        B = np.array([r["b"] for r in s])
        v = X.var(axis=0, ddof=1)
        score = v - B.mean(axis=0)
        k = int(np.argmax(score))
        return float(score[k]), {"k": k}

    def confirm(self, case, params, alpha):
        s = summaries(case, "confirm")
        k = int(params["k"])
        ev = check_var_first(
            np.array([r["xi"][k] for r in s]), np.array([r["b"][k] for r in s]), alpha
        )
        ev.details.update({"k": k, "noisy": k in scenario_of(case).noisy_dims})
        return ev


class L4VarFirstCoupled(L4VarFirst):
    id = "step/L4-var-first-coupled"
    reading = L4VarFirst.reading + (
        "; on paper-2d-partial with the noise as the only randomness (complete graph, faulty "
        "agents at a fixed point, constant γ): the centerpoint couples the coordinates, so the "
        "noise-free ξ_1 varies while the chain gives it variance 0"
    )

    def default_case(self, profile: str = "default"):
        case = preset_case(self.default_preset, profile)
        case["scenario"]["faulty"] = {
            "count": 2,
            "strategy": {"kind": "fixed", "point": [-0.5, 0.5]},
        }
        case["scenario"]["graph"] = {"kind": "complete"}
        return case


class L4VarEquality(MCScenarioStep):
    id = "step/L4-var-equality"
    number = "Lemma 4"
    label = "lm:variance (proof)"
    monte_carlo = False
    statement = (
        r"$\frac{1}{\overline{n}}\lim\limits_{t\rightarrow \infty}\sum_{q=0}^{t} "
        r"\sum_{j=1}^{\overline{n}}\left[\Psi_{t+1,q}^T\Psi_{t+1,q}\right]_{jj}\text{var}"
        r"([\mathbf{v}]_{jk}(q))=\frac{\lambda^2}{1-\upsilon^2}.$"
    )
    reading = (
        "per run of the case's transcripts, for a noisy k: a rigorous upper bound of the limit "
        "(module docstring) against λ²/(1-υ²); refuted iff below it"
    )

    def confirm(self, case, params, alpha):
        sc = scenario_of(case)
        s = summaries({**case, "runs_confirm": case["transcripts"]}, "confirm")
        k = int(sc.noisy_dims[0])
        ev = check_var_equality(np.array([r["b_limit_upper"][k] for r in s]), _sb2(sc))
        ev.details["k"] = k
        return ev


class L5LK(MCScenarioStep):
    id = "step/L5-l_k"
    number = "Lemma 5"
    label = "lm:accuracy"
    statement = (
        r"where $l_k=\operatorname{min}\{\psi [\overline{\mathbf{x}}_0]^k-[\overline{\mathbf{x}}"
        r"_{0}]^k_{\operatorname{min}},[\overline{\mathbf{x}}_{0}]^k_{\operatorname{max}}-\psi"
        r"[\overline{\mathbf{x}}_0]^k\}$ [Remark: Since $\psi$ is a row vector with elements "
        r"summing to one, $\psi [\overline{\mathbf{x}}_0]^k$ must lie within the range bounded by "
        r"the maximum and minimum values of $[\overline{\mathbf{x}}_0]^k$]"
    )
    reading = (
        "l_k >= 0 with ψ x̄₀^k = E[ξ_k] (Lemma 4): exploration picks k and the side; "
        "confirmation: refuted iff the one-sided bound of E[ξ_k] lies beyond min_k (upper "
        "bound below it) or max_k (lower bound above it)"
    )

    def explore(self, case):
        s = summaries(case, "explore")
        x0 = scenario_of(case).initial_states
        X = np.array([r["xi"] for r in s])
        m, se = X.mean(axis=0), X.std(axis=0, ddof=1) / math.sqrt(X.shape[0])
        lo = (x0.min(axis=0) - m) / np.where(se > 0, se, 1.0)
        hi = (m - x0.max(axis=0)) / np.where(se > 0, se, 1.0)
        k_lo, k_hi = int(np.argmax(lo)), int(np.argmax(hi))
        if lo[k_lo] >= hi[k_hi]:
            return float(lo[k_lo]), {"k": k_lo, "side": "min"}
        return float(hi[k_hi]), {"k": k_hi, "side": "max"}

    def confirm(self, case, params, alpha):
        s = summaries(case, "confirm")
        x0 = scenario_of(case).initial_states
        k, side = int(params["k"]), params["side"]
        x = np.array([r["xi"][k] for r in s])
        ev = check_lk(x, float(x0[:, k].min()), float(x0[:, k].max()), side, alpha)
        ev.details["k"] = k
        return ev


def _c_grid(sb: float, l_k: float) -> list[float]:
    lo = max(sb, l_k)  # r_k > max{0, sb - l_k}  <=>  c = l_k + r_k > max{l_k, sb}
    return [lo * f for f in (1.0001, 1.02, 1.1, 1.5, 2.0)]


class L5Chebyshev(MCScenarioStep):
    id = "step/L5-chebyshev"
    number = "Lemma 5"
    label = "eq:hau_pr (proof)"
    statement = (
        r"By Chebyshev's inequality, we determine the one-dimensional convergence accuracy, "
        r"$\mathrm{P}\{|\xi_k-\psi [\overline{\mathbf{x}}_0]^k|\leq (l_k+r_k)\}\geq1-\frac{"
        r"\operatorname{var}({\xi_k})}{(l_k+r_k)^2}$ [...] where $r_k>\max\{0,\lambda \sqrt{"
        r"\frac{1}{1-\upsilon^2}}-l_k\}$"
    )
    reading = (
        "per run the centre ψ x̄₀^k (ψ: the run's average row of Ψ_{T,0}); l_k from the "
        "exploration mean of ψ x̄₀^k; c = l_k + r_k on a grid of admissible r_k (the lemma's "
        "condition). Confirmation: Clopper-Pearson upper bound (α/2) of P{|ξ_k − ψx̄₀^k| <= c} "
        "against 1 − (upper bound (α/2) of var(ξ_k))/c²"
    )

    def explore(self, case):
        sc = scenario_of(case)
        s = summaries(case, "explore")
        x0 = sc.initial_states
        sb = math.sqrt(_sb2(sc))
        best = None
        for k in range(sc.dimension):
            c0 = np.array([r["psi"] @ x0[:, k] for r in s])
            x = np.array([r["xi"][k] for r in s])
            m = float(c0.mean())
            l_k = max(0.0, min(m - x0[:, k].min(), x0[:, k].max() - m))
            v = float(x.var(ddof=1))
            for c in _c_grid(sb, l_k):
                gap = (1 - v / (c * c)) - float(np.mean(np.abs(x - c0) <= c))
                if best is None or gap > best[0]:
                    best = (gap, {"k": k, "c": c, "l_k": l_k})
        return best

    def confirm(self, case, params, alpha):
        sc = scenario_of(case)
        s = summaries(case, "confirm")
        k, c = int(params["k"]), float(params["c"])
        x = np.array([r["xi"][k] for r in s])
        c0 = np.array([r["psi"] @ sc.initial_states[:, k] for r in s])
        ev = check_chebyshev_centre(x, c0, c, alpha)
        ev.details.update(params)
        return ev


STEPS = (L4Mean, L4VarFirst, L4VarFirstCoupled, L4VarEquality, L5LK, L5Chebyshev)
