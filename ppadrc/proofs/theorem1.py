"""Theorem 1 (``th:consensus``), step by step.

* ``step/T1-lower-bound``: the lower bound min(1 − γ_m, γ_l a_l) on the non-zero entries of
  M(t), with a_l the smallest observed weight (LP max-min weights), per quarter of the horizon;
* ``step/T1-scrambling``: the ergodicity mechanism behind Theorem V.2 of [park2017fault]: with a
  positive diagonal, the product of M(t) over n̄ − 1 consecutive jointly reachable windows is
  scrambling (any two rows share a positive column), exactly on the support pattern;
* ``step/T1-weak-ergodicity`` (Monte Carlo, a limit): τ(Ψ_{t,0}) → 0, rows of Ψ agree;
* ``step/T1-noise-term`` (Monte Carlo): E[x̄(t+1)] = E[Ψ_{t+1,0} x̄(0)], i.e. the noise term
  Σ_q Ψ_{t+1,q+1} H(q) v(q) has mean zero (README F3 is its failure);
* ``step/T1-increments`` (Monte Carlo, a limit): E‖x_i(t+1) − x_i(t)‖² → 0 (eq. ``weak``).

Monte Carlo steps explore on runs EXPLORE_BASE.. of ``seed`` and confirm once on runs
CONFIRM_BASE.. of ``confirm_seed`` at the level α given to ``check``.
"""

from __future__ import annotations

import functools
import json
import math
from typing import Any

import numpy as np

from ..claims.base import Evidence
from ..claims.sampling import scenario_hypotheses, scenario_of
from ..claims.stats import mean_bounds
from . import ltv
from .base import exact_evidence
from .cases import preset_case
from .lemma1 import H_ALG, H_GRAPH, H_STEP, ScenarioStep

#: weights below this (relative to 1) count as zero in support patterns (LP/solve accuracy)
SUPPORT_TOL = 1e-12
#: accuracy of the LP (CLARABEL) weights against its optimum τ*
LP_TOL = 1e-8


class MCScenarioStep(ScenarioStep):
    monte_carlo = True

    def check_hypotheses(self, case):
        return scenario_hypotheses(case)


# ------------------------------------------------------------------------------------------
# per-run summaries for the Monte Carlo steps (simplex weights)
# ------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=8192)
def _summary(blob: str, seed: int, run: int) -> dict[str, Any]:
    sc = scenario_of({"scenario": json.loads(blob)})
    dec = ltv._decomposition(blob, seed, run, "simplex")
    T = dec.M.shape[0]
    half = max(1, T // 2)
    P = ltv.backward_products(dec.M, T)  # Ψ_{T,q}
    u = ltv.noise_term(dec, T)
    x0 = dec.X[0]
    s2 = ltv.sigma2(sc, T)
    mask = ltv.noisy_mask(sc)
    fro = np.einsum("qij,qij->q", P[:T], P[:T]) / sc.n_normal  # (1/n̄) Σ_j [ΨᵀΨ]_jj
    rowmax = np.einsum("qij,qij->qi", P[:T], P[:T]).max(axis=1)
    lam2, ups2 = sc.noise_scale**2, sc.noise_decay**2
    tail = lam2 * ups2**T / (1.0 - ups2)
    Ph = ltv.backward_products(dec.M[:half], half)[0]
    dx = dec.X[1:] - dec.X[:-1]
    inc = np.einsum("tik,tik->ti", dx, dx)  # ‖x_i(t+1) − x_i(t)‖²
    return {
        "final": dec.X[T],
        "xi": dec.X[T].mean(axis=0),
        "psi": P[0].mean(axis=0),
        "psi_x0": P[0] @ x0,
        "u": u,
        "tau_T": ltv.ergodicity_coefficient(P[0]),
        "tau_half": ltv.ergodicity_coefficient(Ph),
        "b": float(np.sum(fro * s2)) * mask,
        "b_limit_upper": (float(np.sum(rowmax * s2)) + tail) * mask,
        "inc_T": inc[T - 1],
        "inc_half": inc[half - 1],
        "T": T,
        "half": half,
    }


@functools.lru_cache(maxsize=8192)
def _increments(blob: str, seed: int, run: int) -> tuple[np.ndarray, np.ndarray]:
    """(‖x_i(T/2) − x_i(T/2−1)‖², ‖x_i(T) − x_i(T−1)‖²) per normal agent i of one run, from
    its transcript (the same x̄(t) as :func:`_summary`'s ``inc_half`` / ``inc_T``, without
    the decomposition's LPs)."""
    sc = scenario_of({"scenario": json.loads(blob)})
    tr, _ = ltv._transcript(blob, seed, run)
    X = np.concatenate([tr.X, tr.final[None]], axis=0)
    T = sc.iterations
    half = max(1, T // 2)
    dx = X[1:] - X[:-1]
    inc = np.einsum("tik,tik->ti", dx, dx)
    return inc[half - 1], inc[T - 1]


def summaries(case: dict[str, Any], phase: str) -> list[dict[str, Any]]:
    blob = json.dumps(case["scenario"], sort_keys=True)
    n = int(case["runs_explore" if phase == "explore" else "runs_confirm"])
    out = []
    for k in range(n):
        seed, run = ltv.run_index(case, phase, k)
        out.append(_summary(blob, seed, run))
    return out


# ------------------------------------------------------------------------------------------
# core checks
# ------------------------------------------------------------------------------------------


def check_lower_bound(
    decs: list[ltv.Decomposition],
    gamma_l: float,
    gamma_m: float,
    certified_zero: list[dict[str, Any]] | None = None,
) -> Evidence:
    """a_l = the smallest LP optimum τ*(t, i) (max-min weight) over the horizon, excluding
    rounding-level centerpoints; the bound β = min(1 − γ_m, γ_l a_l) must be > 0 and below every
    non-zero entry of M(t). Margin: min(β, min non-zero entry − β + LP_TOL) (the LP's
    accuracy: its weights can sit 1e-10 below its τ*); −1 when some
    a_ij(t) = 0 is certified exactly (``certified_zero``: then a_l = 0 and the bound is not
    positive). Also a_l per quarter of the horizon (a uniform bound over all t is what the
    proof needs; a finite horizon only shows the trend)."""
    taus, entries = [], []
    for dec in decs:
        tau = np.where(dec.rounding, np.inf, dec.tau)
        taus.append(tau)
        M = dec.M
        nz = M[M > SUPPORT_TOL]
        entries.append(float(nz.min()) if nz.size else math.inf)
    tau = np.concatenate(taus, axis=1)
    a_l = float(np.min(tau))
    T = tau.shape[0]
    quarters = [
        float(np.min(tau[(q * T) // 4 : max((q + 1) * T // 4, (q * T) // 4 + 1)]))
        for q in range(4)
        if (q * T) // 4 < T
    ]
    certified_zero = certified_zero or []
    if certified_zero:
        a_l = 0.0
    beta = min(1.0 - gamma_m, gamma_l * max(a_l, 0.0))
    e_min = min(entries)
    margin = -1.0 if certified_zero else min(beta, e_min - beta + LP_TOL)
    return exact_evidence(
        {"a_l": a_l, "min nonzero entry of M": e_min, "a_l per quarter": quarters},
        {"min(1 - gamma_m, gamma_l a_l) > 0 and <= every nonzero entry": beta},
        margin,
        "LP max-min weights per (t, i); entries of M(t) built from them",
        n=int(tau.size),
        zero_tau_rounds=int(np.count_nonzero(tau <= 1e-9)),
        certified_zero_weights=len(certified_zero),
        first_certificate=certified_zero[0] if certified_zero else None,
    )


def scrambling_groups(boundaries: tuple[int, ...], nb: int) -> list[tuple[int, int]]:
    """Consecutive groups of n̄ − 1 jointly reachable windows [T_j, T_{j+1}) as (start, stop)."""
    k = max(nb - 1, 1)
    out = []
    for j in range(0, len(boundaries) - k, k):
        out.append((boundaries[j], boundaries[j + k]))
    return out


def check_scrambling(dec: ltv.Decomposition, groups: list[tuple[int, int]]) -> Evidence:
    """For each group [a, b): the support pattern of M(b−1)⋯M(a) (boolean products, exact)
    must be scrambling. Margin: min over groups of 1 − τ(product) (numeric), −1 if a pattern
    is not scrambling; inconclusive without a complete group."""
    if not groups:
        return exact_evidence(
            {"groups": 0},
            {"scrambling": True},
            0.0,
            "no complete group of n̄ − 1 windows in the horizon",
            n=0,
            inconclusive=True,
        )
    nb = dec.M.shape[1]
    worst, bad = math.inf, None
    for a, b in groups:
        pat = np.eye(nb, dtype=bool)
        P = np.eye(nb)
        for t in range(a, b):
            St = dec.M[t] > SUPPORT_TOL
            pat = (pat.astype(np.int64) @ St.astype(np.int64)) > 0
            P = P @ dec.M[t]
        common = (pat.astype(np.int64) @ pat.T.astype(np.int64)) > 0
        if not common.all():
            bad = {"window": [a, b], "rows without a common column": np.argwhere(~common)[:5]}
            worst = -1.0
            break
        worst = min(worst, 1.0 - ltv.ergodicity_coefficient(P))
    return exact_evidence(
        {"min 1 - tau(window product)": worst},
        {"scrambling over every n̄-1 windows": True},
        worst if bad is None else -1.0,
        "support patterns of M(t) (weights > 1e-12), boolean products (exact); 1 - τ numeric",
        n=len(groups),
        counterexample=bad,
    )


def confirm_mean_zero(x: np.ndarray, sign: float, alpha: float, what: str) -> Evidence:
    """H0: E[x] = 0. One-sided test in the direction ``sign`` fixed on exploration runs:
    refuted iff the lower confidence bound of E[sign·x] is > 0 (Student t, CLT)."""
    m, se, lcb, _ = mean_bounds(sign * np.asarray(x), alpha)
    return Evidence(
        estimate={f"E[{what}]": sign * m, "se": se},
        bound={f"lower bound of E[sign·{what}]": lcb},
        claimed={f"E[{what}]": 0.0},
        margin=-lcb,
        method="one-sided Student t lower bound (CLT), direction fixed on exploration runs",
        alpha=alpha,
        n=int(np.size(x)),
        details={"sign": sign},
    )


def explore_mean_zero(samples: np.ndarray) -> tuple[float, dict[str, Any]]:
    """samples (R, K): the coordinate and sign with the largest |t| statistic."""
    m = samples.mean(axis=0)
    se = samples.std(axis=0, ddof=1) / math.sqrt(samples.shape[0])
    t = np.where(se > 0, np.abs(m) / np.where(se > 0, se, 1.0), np.where(m != 0, np.inf, 0.0))
    k = int(np.argmax(t))
    return float(t[k]), {"coord": k, "sign": 1.0 if m[k] >= 0 else -1.0}


def check_decreasing(early: np.ndarray, late: np.ndarray, alpha: float, floor: float, what: str):
    """A limit statement at a finite horizon: consistent when the upper bound of E[late] is
    below the lower bound of E[early] (still decreasing) or below ``floor``; else
    inconclusive. Never refuted."""
    if not np.any(late):
        return exact_evidence({f"E[{what}(T)]": 0.0}, {"limit": 0.0}, 0.0, "exact: 0", n=late.size)
    mT, _, _, ucb = mean_bounds(late, alpha / 2)
    mH, _, lcb, _ = mean_bounds(early, alpha / 2)
    ok = ucb < lcb or ucb <= floor
    return Evidence(
        estimate={f"E[{what}(T)]": mT, f"E[{what}(T/2)]": mH},
        bound={"upper E(T)": ucb, "lower E(T/2)": lcb},
        claimed={"limit": 0.0},
        margin=lcb - ucb,
        method="one-sided Student t bounds at α/2 each",
        alpha=alpha,
        n=int(late.size),
        details={"floor": floor, "inconclusive": not ok},
    )


# ------------------------------------------------------------------------------------------
# the steps
# ------------------------------------------------------------------------------------------


class T1LowerBound(ScenarioStep):
    id = "step/T1-lower-bound"
    number = "Theorem 1"
    label = "th:consensus (proof)"
    statement = (
        r"we first establish a positive lower bound for the nonzero entries of $\mathbf{M}(t)$ "
        r"for $t \geq 0$. [...] Defining $a_l$ as the minimum value among all $a_{ij}(t)$, we "
        r"obtain a lower bound of "
        r"$\gamma_l a_l$ for the non-diagonal entries. Thus, the overall lower bound for the "
        r"nonzero entries of $\mathbf{M}(t)$ is $\min(1-\gamma_m, \gamma_l a_l)$."
    )
    reading = (
        "as observed on the case's transcripts (t < 15): a_l = min of the LP max-min weights "
        "τ*(t, i); refuted iff the bound is not positive (a weight a_ij(t) must be 0: the "
        "proof's a_l = 0) or some non-zero entry is below it; a_l per quarter of the horizon "
        "in the evidence"
    )
    hypotheses = (H_ALG, H_STEP, H_GRAPH)
    max_rounds = 15
    default_changes = {"iterations": 15}

    def confirm(self, case, params, alpha):
        from ..claims.exact_hull import boundary_certificate

        sc = scenario_of(case)
        decs = self.decompositions(case, "lp")
        cert = []
        for k, dec in enumerate(decs):
            tr, _ = ltv.transcript(case, "confirm", k)
            for t, i in zip(*np.nonzero((dec.tau <= 1e-9) & ~dec.rounding)):
                nbrs = ltv.received_normal(sc, tr.adj, int(t), int(i))
                b = boundary_certificate(tr.Y[t, nbrs], tr.S[t, i])
                if b is not None:
                    cert.append({"run": k, "t": int(t), "i": int(i), **b})
        return check_lower_bound(decs, sc.gamma_l, sc.gamma_m, cert)


class T1Scrambling(ScenarioStep):
    id = "step/T1-scrambling"
    number = "Theorem 1"
    label = "th:consensus (proof)"
    statement = (
        r"Then, by using repeatedly reachable graph sequence, we can establish the weak "
        r"ergodicity of $\{\mathbf{M}(t),t\geq 0\}$ according to the Theorem V.2 in "
        r"\cite{park2017fault}"
    )
    reading = (
        "the finite-horizon mechanism of that theorem: over every n̄ − 1 consecutive jointly "
        "reachable windows of Ḡ(t) (the windows of the repeated-reachability check), the "
        "product of M(t) is scrambling, on the support pattern of the weights (exact)"
    )

    def check_hypotheses(self, case):
        return scenario_hypotheses(case)

    def confirm(self, case, params, alpha):
        from ..network.from_scenario import hypothesis_report

        sc = scenario_of(case)
        evs = []
        for k in range(int(case["transcripts"])):
            tr, _ = ltv.transcript(case, "confirm", k)
            rep = hypothesis_report(sc, tr.adj)
            groups = scrambling_groups(rep.reachability.boundaries, sc.n_normal)
            evs.append(check_scrambling(ltv.decomposition(case, "confirm", k, "simplex"), groups))
        return min(evs, key=lambda e: (not e.details.get("inconclusive"), e.margin))


class T1WeakErgodicity(MCScenarioStep):
    id = "step/T1-weak-ergodicity"
    number = "Theorem 1"
    label = "th:consensus (proof)"
    statement = (
        r"Weak ergodicity implies the rows of a backward product of row-stochastic matrices "
        r"become identical as time approaches infinity [...] we only need to prove weak "
        r"ergodicity."
    )
    reading = (
        "τ(Ψ_{t,0}) = ½ max_{i,j} ‖[Ψ]_i − [Ψ]_j‖₁ over runs: consistent when the upper bound "
        "of E[τ(Ψ_{T,0})] lies below the lower bound of E[τ(Ψ_{T/2,0})] or below 1e-12; "
        "otherwise inconclusive (a limit)"
    )

    def confirm(self, case, params, alpha):
        s = summaries(case, "confirm")
        return check_decreasing(
            np.array([r["tau_half"] for r in s]),
            np.array([r["tau_T"] for r in s]),
            alpha,
            1e-12,
            "tau(Psi)",
        )

    def decide(self, ev):
        return "inconclusive" if ev.details.get("inconclusive") else "consistent"


class T1NoiseTerm(MCScenarioStep):
    id = "step/T1-noise-term"
    number = "Theorem 1"
    label = "eq1 / th:consensus (proof)"
    statement = (
        r"Additionally, by the independence and zero-mean properties of noise, we obtain "
        r"$\mathbb{E}\left[\overline{\mathbf{x}}(t+1)\right]=\mathbb{E}\left[\Psi_{t+1,0}"
        r"\overline{\mathbf{x}}(0)\right]$."
    )
    reading = (
        "t + 1 = T: the noise term u = Σ_q Ψ_{T,q+1}H(q)v(q) of eq1 (weights: simplex averages; "
        "any valid choice gives Ψ_{T,0}x̄(0) ∈ conv(x̄₀), so a mean of x̄(T) outside the hull "
        "refutes every choice). Exploration picks the agent, coordinate and sign with the "
        "largest |t|; confirmation: one-sided lower bound of E[sign·u_ik] > 0 refutes"
    )

    def explore(self, case):
        s = summaries(case, "explore")
        U = np.array([r["u"].ravel() for r in s])
        score, p = explore_mean_zero(U)
        return score, p

    def confirm(self, case, params, alpha):
        s = summaries(case, "confirm")
        U = np.array([r["u"].ravel() for r in s])
        k = int(params["coord"])
        ev = confirm_mean_zero(U[:, k], float(params["sign"]), alpha, "u_ik")
        nb, d = s[0]["u"].shape
        fin = np.array([r["final"] for r in s])
        px = np.array([r["psi_x0"] for r in s])
        ev.details.update(
            {
                "agent": k // d,
                "coordinate": k % d,
                "mean x_i(T)": fin.mean(axis=0)[k // d],
                "mean Psi_{T,0} x(0) row i": px.mean(axis=0)[k // d],
                "T": s[0]["T"],
            }
        )
        return ev


class T1NoiseTermNoFaults(T1NoiseTerm):
    id = "step/T1-noise-term-nofaults"
    reading = T1NoiseTerm.reading + (
        "; on paper-2d without faulty agents: when is the noise term's mean non-zero?"
    )

    def default_case(self, profile: str = "default"):
        case = preset_case(self.default_preset, profile)
        case["scenario"]["faulty"] = {"count": 0, "strategy": {"kind": "silent"}}
        return case


class T1Increments(MCScenarioStep):
    id = "step/T1-increments"
    number = "Theorem 1"
    label = "eq:weak"
    statement = (
        r"$\lim\limits_{t\rightarrow\infty} \mathbb{E}\left[||x_{i,k}(t+1)-x_{i,k}(t)||_2^2"
        r"\right]=0.$ Hence, there must exists a random variable $\xi_k$ satisfying "
        r"$\lim\limits_{t\rightarrow \infty}\mathbb{E}\left[||x_{i,k}(t)-\xi_k||_2^2\right]=0$"
    )
    reading = (
        "D(t) = max_i ‖x_i(t+1) − x_i(t)‖²: consistent when the upper bound of E[D(T−1)] is "
        "below the lower bound of E[D(T/2−1)] or below the rounding floor; else inconclusive. "
        "(Vanishing increments alone do not imply convergence; the geometric decay of the "
        "noise is what makes them summable.)"
    )
    #: the least horizon of the generated cases
    min_horizon = 32

    def strategy(self, profile: str = "tiny"):
        """Scenario cases in d = 2 with horizons T in [H/2, H], H = max(profile's T,
        ``min_horizon``): a limit compared between T/2 and T is resolved only when the
        increments have had time to decay (at T = 1 the two are the same D(0)); d = 3 cases at
        such horizons cost the exact 3-D engine seconds per run."""
        from .cases import RUNS, scenario_cases

        h = max(int(RUNS[profile]["T"]), self.min_horizon)
        return scenario_cases(profile, d=2, min_iterations=h // 2, max_iterations=h)

    def confirm(self, case, params, alpha):
        blob = json.dumps(case["scenario"], sort_keys=True)
        inc = [
            _increments(blob, *ltv.run_index(case, "confirm", k))
            for k in range(int(case["runs_confirm"]))
        ]
        sc = scenario_of(case)
        scale = max(1.0, float(np.abs(sc.initial_states).max()))
        return check_decreasing(
            np.array([h.max() for h, _ in inc]),
            np.array([t.max() for _, t in inc]),
            alpha,
            (2.0**-40 * scale) ** 2,
            "D",
        )

    def decide(self, ev):
        return "inconclusive" if ev.details.get("inconclusive") else "consistent"


STEPS = (
    T1LowerBound,
    T1Scrambling,
    T1WeakErgodicity,
    T1NoiseTerm,
    T1NoiseTermNoFaults,
    T1Increments,
)
