"""Privacy auditors: estimate D_α(Y_x̄₀ ‖ Y_x̄₀′) from samples, with a one-sided lower bound.

Each auditor returns an ``AuditResult``: the estimate, a lower confidence bound (LCB) at the
stated confidence, the Theorem 4 bound αρ·dist² and a verdict — ``refuted`` when the LCB
exceeds the bound (a certified violation at that confidence), else ``consistent`` (margin =
bound − LCB). By data processing a divergence computed on a statistic (or on the first H
rounds) of Y is at most that of Y, so an LCB for it is an LCB for D_α of the whole transcript.

* ``white_box``: sees Y from x̄₀ and the mechanism (x̄₀, x̄₀′, the run's graphs, faulty draws
  and step sizes). Inverts every sample from both configurations (``inversion.invert``) and forms
  the privacy-loss variable L = log p_x̄₀(Y)/p_x̄₀′(Y) = Σ_h Σ_i (‖y − x′‖² − ‖y − x‖²)/(2σ(h)²)
  over the first H well-conditioned rounds (σ(h) >= 2⁻²⁶ × scale: there the inversion's rounding
  is negligible, below it the float transcript no longer carries the noise). D_α =
  (1/(α−1)) log E exp((α−1)L); estimate from the moments, D̂ = mean(L) + (α−1) var(L)/2 (exact
  when L is Gaussian — which it is where the coupling holds: L is affine in N). LCB: Bonferroni
  of the exact Student-t bound on the mean and the χ² bound on the variance (each at level
  (1 − confidence)/2): exact (conservative) when L is Gaussian.
* ``gaussian``: sees a low-dimensional statistic of Y from both configurations. ``y0``: the
  round-0 transmissions of the agents with δ_i ≠ 0 (Gaussian with known covariance λ²I, so
  ‖Δ̂‖²/v ~ χ'²_k(‖Δ‖²/v), v = λ²(1/R₁ + 1/R₂): exact LCB by inverting the noncentral χ²
  survival function). ``final``: the final values ξ (mean over normal agents of x̄(T)), with
  unknown covariance: Hotelling T² ~ noncentral F — exact only if ξ is Gaussian (it need not
  be: declared ``exact_if_gaussian``).
* ``knn``: the Póczos–Schneider k-NN Rényi estimator on the ``y0`` statistic with a delete-one
  jackknife normal LCB (no finite-sample guarantee: its coverage is measured, see the report).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize, special, stats

from ..dynamics import _run_one, build_run_inputs, noise_sd
from ..errors import ParameterError
from .inversion import invert
from .pair import ConfigPair, check_order, check_theorem4_noise

SCHEMA = "ppadrc.privacy_audit/v1"
METHODS = ("white-box", "gaussian", "knn")


@dataclass
class AuditResult:
    method: str
    alpha: float
    estimate: float
    lcb: float
    confidence: float
    bound: float
    n_samples: tuple[int, int]
    seed: int
    statistic: str
    guarantee: str
    rounds: int | None = None
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def verdict(self) -> str:
        return "refuted" if self.lcb > self.bound else "consistent"

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": SCHEMA,
            "method": self.method,
            "alpha": self.alpha,
            "estimate": self.estimate,
            "bound": self.lcb,
            "bound_kind": "lower confidence bound",
            "lcb": self.lcb,
            "confidence": self.confidence,
            "theorem4_bound": self.bound,
            "verdict": self.verdict,
            "margin": self.bound - self.lcb,
            "n_samples": list(self.n_samples),
            "seeds": [self.seed],
            "statistic": self.statistic,
            "guarantee": self.guarantee,
            "rounds": self.rounds,
            "details": self.details,
        }


# ------------------------------------------------------------------------------------------
# sampling
# ------------------------------------------------------------------------------------------


def _check_runs(runs: int) -> int:
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 2:
        raise ParameterError("runs", f"need at least 2 samples per configuration; got {runs!r}")
    return int(runs)


def _check_confidence(c: float) -> float:
    c = float(c)
    if not 0.0 < c < 1.0:
        raise ParameterError("confidence", f"must lie in (0, 1); got {c}")
    return c


def sample_runs(
    pair: ConfigPair,
    which: int,
    seed: int,
    runs: int,
    *,
    rounds: int | None = None,
    progress: bool = False,
):
    """Transcripts of ``runs`` runs from x̄₀ (which = 0; run indices 0..R−1) or x̄₀′ (which = 1;
    run indices R..2R−1, so the two samples are independent). Yields (inputs, X, Y, final) with
    Y cut to the first ``rounds`` rounds."""
    sc = pair.sc if which == 0 else pair.sc_prime
    base = 0 if which == 0 else runs
    for k in range(runs):
        r = base + k
        inputs = build_run_inputs(sc, seed, r)
        final, rec, _, _ = _run_one(sc, inputs, 1, r)
        K = sc.iterations if rounds is None else rounds
        if progress and (k + 1) % max(1, runs // 20) == 0:
            print(f"  config {which}: {k + 1}/{runs} runs", file=sys.stderr, flush=True)
        yield inputs, rec[0][:K], rec[2][:K], final


def well_conditioned_rounds(pair: ConfigPair) -> int:
    """H: the rounds with σ(h) >= 2⁻²⁶ × max(1, |x̄₀|, |x̄₀′|) (at least 1)."""
    sd = noise_sd(pair.sc)
    scale = max(1.0, float(np.abs(pair.x0).max()), float(np.abs(pair.x0_prime).max()))
    return max(1, int(np.sum(sd >= 2.0**-26 * scale)))


def bound_of(pair: ConfigPair, alpha: float) -> float:
    return alpha * pair.sc.rho() * pair.dist**2


# ------------------------------------------------------------------------------------------
# (a) white box
# ------------------------------------------------------------------------------------------


def privacy_loss(pair: ConfigPair, inputs, Y: np.ndarray) -> float:
    """L = log p_x̄₀(Y) − log p_x̄₀′(Y) over the rounds of Y (unit-Jacobian inversion)."""
    sc = pair.sc
    dims = sc.noisy_dims
    sd = noise_sd(sc)[: Y.shape[0]]
    X = invert(sc, pair.x0, inputs, Y)[:-1]
    try:
        Xp = invert(sc, pair.x0_prime, inputs, Y)[:-1]
    except ParameterError:
        return math.inf  # Y impossible from x̄₀′: density 0
    u = (X - Xp)[:, :, dims]
    v = (2.0 * Y - X - Xp)[:, :, dims]
    return float(((u * v).sum(axis=(1, 2)) / (2.0 * sd**2)).sum())


def gaussian_moment_lcb(L: np.ndarray, alpha: float, confidence: float) -> tuple[float, float]:
    """(D̂, LCB) for D_α = μ + (α − 1)σ²/2 of a Gaussian L from its sample: estimate with the
    unbiased variance; LCB = (t lower bound on μ) + (α−1)/2 (χ² lower bound on σ²), each at
    level (1 − confidence)/2 (Bonferroni: joint coverage >= confidence)."""
    R = L.size
    m, s2 = float(L.mean()), float(L.var(ddof=1))
    a2 = (1.0 - confidence) / 2.0
    mu_lo = m - stats.t.ppf(1.0 - a2, R - 1) * math.sqrt(s2 / R)
    s2_lo = (R - 1) * s2 / stats.chi2.ppf(1.0 - a2, R - 1)
    return m + (alpha - 1.0) * s2 / 2.0, mu_lo + (alpha - 1.0) * s2_lo / 2.0


def white_box(
    pair: ConfigPair,
    alpha: float = 2.0,
    runs: int = 200,
    *,
    seed: int = 0,
    confidence: float = 0.95,
    rounds: int | None = None,
    progress: bool = False,
) -> AuditResult:
    a = check_order(alpha)
    R = _check_runs(runs)
    conf = _check_confidence(confidence)
    check_theorem4_noise(pair.sc)
    H = well_conditioned_rounds(pair) if rounds is None else min(int(rounds), pair.sc.iterations)
    L = np.array(
        [
            privacy_loss(pair, inp, Y)
            for inp, _, Y, _ in sample_runs(pair, 0, seed, R, rounds=H, progress=progress)
        ]
    )
    if not np.all(np.isfinite(L)):
        est = lcb = math.inf
    else:
        est, lcb = gaussian_moment_lcb(L, a, conf)
    direct = (
        float(special.logsumexp((a - 1.0) * L) - math.log(R)) / (a - 1.0)
        if np.all(np.isfinite(L))
        else math.inf
    )
    return AuditResult(
        "white-box",
        a,
        est,
        lcb,
        conf,
        bound_of(pair, a),
        (R, 0),
        seed,
        f"privacy loss, H={H}",
        "exact (conservative) if the privacy-loss variable is Gaussian (true where the coupling "
        "holds); a bound on the first H rounds, hence on Y",
        rounds=H,
        details={
            "mean_L": float(L.mean()),
            "var_L": float(L.var(ddof=1)),
            "direct_estimate": direct,
            "kl_estimate": float(L.mean()),
        },
    )


# ------------------------------------------------------------------------------------------
# statistics for the black-box auditors
# ------------------------------------------------------------------------------------------


def _moved(pair: ConfigPair) -> list[int]:
    m = [int(i) for i in np.nonzero(np.any(pair.delta != 0, axis=1))[0]]
    if not m:
        raise ParameterError("other_initial_states", "x̄₀′ = x̄₀: nothing to audit")
    return m


def statistic_samples(
    pair: ConfigPair, statistic: str, seed: int, runs: int, progress: bool = False
) -> tuple[np.ndarray, np.ndarray, str]:
    """(S₀ (R, k), S₁ (R, k), description) for ``y0`` or ``final``."""
    if statistic == "y0":
        moved, dims = _moved(pair), pair.sc.noisy_dims
        p1 = ConfigPair(pair.sc.replace(iterations=1), pair.x0, pair.x0_prime)
        out = []
        for which in (0, 1):
            out.append(
                np.array(
                    [
                        Y[0][moved][:, dims].ravel()
                        for _, _, Y, _ in sample_runs(p1, which, seed, runs, rounds=1)
                    ]
                )
            )
        return out[0], out[1], f"y_i(0), i in {moved}, noisy dims {dims}"
    if statistic == "final":
        out = []
        for which in (0, 1):
            out.append(
                np.array(
                    [
                        f.mean(axis=0)
                        for _, _, _, f in sample_runs(
                            pair, which, seed, runs, rounds=1, progress=progress
                        )
                    ]
                )
            )
        return out[0], out[1], "final value ξ = mean_i x_i(T)"
    raise ParameterError("statistic", f"must be 'y0' or 'final'; got {statistic!r}")


# ------------------------------------------------------------------------------------------
# (b) plug-in Gaussian
# ------------------------------------------------------------------------------------------


def _nc_lower(cdf_sf, obs: float, conf: float) -> float:
    """Smallest noncentrality λ with sf(obs; λ) >= 1 − conf (sf increasing in λ): the exact
    one-sided lower confidence bound."""
    a = 1.0 - conf
    if cdf_sf(obs, 0.0) >= a:
        return 0.0
    hi = max(1.0, obs)
    while cdf_sf(obs, hi) < a:
        hi *= 2.0
    return float(optimize.brentq(lambda lam: cdf_sf(obs, lam) - a, 0.0, hi, xtol=1e-12))


def gaussian_known_sigma(S0, S1, sigma: float, alpha: float, conf: float):
    """(D̂, LCB) of α‖Δ‖²/(2σ²) for N(m₀, σ²I) vs N(m₁, σ²I) samples: unbiased estimate from
    ‖Δ̂‖² − k v, LCB from the noncentral χ² (exact)."""
    R0, k = S0.shape
    R1 = S1.shape[0]
    v = sigma**2 * (1.0 / R0 + 1.0 / R1)
    obs = float(((S0.mean(axis=0) - S1.mean(axis=0)) ** 2).sum() / v)
    nc_lo = _nc_lower(
        lambda x, lam: stats.ncx2.sf(x, k, lam) if lam > 0 else stats.chi2.sf(x, k), obs, conf
    )
    scale = alpha * v / (2.0 * sigma**2)
    return scale * (obs - k), scale * nc_lo


def gaussian_hotelling(S0, S1, alpha: float, conf: float):
    """(D̂, LCB) of αΔᵀΣ⁻¹Δ/2 for Gaussian samples with a common unknown covariance:
    F = T²(N − k − 1)/(k(N − 2)) ~ F'(k, N − k − 1; c ΔᵀΣ⁻¹Δ), c = R₀R₁/N."""
    R0, k = S0.shape
    R1 = S1.shape[0]
    N = R0 + R1
    d = S0.mean(axis=0) - S1.mean(axis=0)
    Sp = ((R0 - 1) * np.cov(S0.T).reshape(k, k) + (R1 - 1) * np.cov(S1.T).reshape(k, k)) / (N - 2)
    c = R0 * R1 / N
    T2 = c * float(d @ np.linalg.solve(Sp, d))
    nu2 = N - k - 1
    F = T2 * nu2 / (k * (N - 2))
    nc_hat = F * k * (nu2 - 2) / nu2 - k if nu2 > 2 else math.nan
    nc_lo = _nc_lower(
        lambda x, lam: stats.ncf.sf(x, k, nu2, lam) if lam > 0 else stats.f.sf(x, k, nu2), F, conf
    )
    return alpha * nc_hat / (2.0 * c), alpha * nc_lo / (2.0 * c)


def gaussian(
    pair: ConfigPair,
    alpha: float = 2.0,
    runs: int = 200,
    *,
    seed: int = 0,
    confidence: float = 0.95,
    statistic: str = "y0",
    progress: bool = False,
) -> AuditResult:
    a = check_order(alpha)
    R = _check_runs(runs)
    conf = _check_confidence(confidence)
    check_theorem4_noise(pair.sc)
    S0, S1, desc = statistic_samples(pair, statistic, seed, R, progress)
    if statistic == "y0":
        est, lcb = gaussian_known_sigma(S0, S1, pair.sc.noise_scale, a, conf)
        g = "exact: y_i(0) = x_i(0) + η_i(0) is Gaussian with known covariance λ²I"
    else:
        est, lcb = gaussian_hotelling(S0, S1, a, conf)
        g = "exact_if_gaussian: Hotelling T² / noncentral F; ξ need not be Gaussian"
    return AuditResult(
        "gaussian", a, est, lcb, conf, bound_of(pair, a), (R, R), seed, f"{statistic}: {desc}", g
    )


# ------------------------------------------------------------------------------------------
# (c) k-NN
# ------------------------------------------------------------------------------------------


def knn_renyi(X: np.ndarray, Y: np.ndarray, alpha: float, k: int) -> float:
    """Póczos–Schneider (2011) k-NN estimate of D_α(p ‖ q), X ~ p (n, d), Y ~ q (m, d):
    (1/(α−1)) log[(1/n) Σ_i ((n−1) ρ_k(i)^d / (m ν_k(i)^d))^{1−α} B_{k,α}],
    B = Γ(k)²/(Γ(k−α+1) Γ(k+α−1)); needs k > α − 1."""
    from scipy.spatial import cKDTree

    n, d = X.shape
    m = Y.shape[0]
    rho = cKDTree(X).query(X, k=k + 1)[0][:, -1]
    nu = cKDTree(Y).query(X, k=k)[0]
    nu = nu[:, -1] if nu.ndim == 2 else nu
    logB = 2 * special.gammaln(k) - special.gammaln(k - alpha + 1) - special.gammaln(k + alpha - 1)
    lr = math.log(n - 1) + d * np.log(rho) - math.log(m) - d * np.log(nu)
    return float((special.logsumexp((1.0 - alpha) * lr) - math.log(n) + logB) / (alpha - 1.0))


def knn(
    pair: ConfigPair,
    alpha: float = 2.0,
    runs: int = 200,
    *,
    seed: int = 0,
    confidence: float = 0.95,
    k: int | None = None,
    bootstrap: int = 200,
    progress: bool = False,
) -> AuditResult:
    a = check_order(alpha)
    R = _check_runs(runs)
    conf = _check_confidence(confidence)
    check_theorem4_noise(pair.sc)
    k = max(5, math.floor(a) + 1) if k is None else int(k)
    if not k > a - 1 or k >= R:
        raise ParameterError("k", f"the k-NN estimator needs α − 1 < k < runs; got k = {k}")
    S0, S1, desc = statistic_samples(pair, "y0", seed, R, progress)
    est = knn_renyi(S0, S1, a, k)
    # delete-one jackknife over both samples (a bootstrap would create duplicate points, for
    # which k-NN distances vanish); LCB = estimate − z · standard error (approximate)
    j0 = np.array([knn_renyi(np.delete(S0, i, 0), S1, a, k) for i in range(R)])
    j1 = np.array([knn_renyi(S0, np.delete(S1, i, 0), a, k) for i in range(R)])
    var = (R - 1) / R * (((j0 - j0.mean()) ** 2).sum() + ((j1 - j1.mean()) ** 2).sum())
    lcb = est - float(stats.norm.ppf(conf)) * math.sqrt(var)
    return AuditResult(
        "knn",
        a,
        est,
        lcb,
        conf,
        bound_of(pair, a),
        (R, R),
        seed,
        f"y0: {desc}",
        f"approximate: delete-one jackknife normal bound, k = {k} (coverage measured, not "
        "guaranteed)",
        details={"k": k, "jackknife_se": math.sqrt(var)},
    )


def audit(pair: ConfigPair, method: str, **kw) -> AuditResult:
    """Dispatch on ``method`` in METHODS."""
    if method == "white-box":
        return white_box(pair, **kw)
    if method == "gaussian":
        return gaussian(pair, **kw)
    if method == "knn":
        return knn(pair, **kw)
    raise ParameterError("method", f"must be one of {METHODS}; got {method!r}")


# ------------------------------------------------------------------------------------------
# the paper's experiment (Section VI-C): "fit the distribution" of all transmitted data
# ------------------------------------------------------------------------------------------


def _renyi_1d(m1, v1, m2, v2, alpha: float) -> np.ndarray:
    """D_α(N(m1, v1) ‖ N(m2, v2)) elementwise; ∞ where α v2 + (1 − α) v1 <= 0."""
    va = alpha * v2 + (1.0 - alpha) * v1
    with np.errstate(divide="ignore", invalid="ignore"):
        out = alpha * (m1 - m2) ** 2 / (2.0 * va) - (
            np.log(va) - (1.0 - alpha) * np.log(v1) - alpha * np.log(v2)
        ) / (2.0 * (alpha - 1.0))
    return np.where(va > 0, out, np.inf)


def paper_fit(
    pair: ConfigPair,
    alpha: float = 2.0,
    runs: int = 1000,
    *,
    seed: int = 0,
    rounds: int | None = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Section VI-C as far as the paper describes it: all transmissions y_i(h) of R runs per
    configuration, a Gaussian fitted to the data, D_α of the fits. The paper does not say which
    Gaussian; two readings are computed: ``diagonal`` (independent coordinates, D summed over
    every coordinate of every round < ``rounds``) and ``per_round`` (a 10-dim Gaussian per round
    with a pooled covariance, summed over rounds). No guarantee: this shows what such a number
    can be, next to the exact value."""
    a = check_order(alpha)
    R = _check_runs(runs)
    K = pair.sc.iterations if rounds is None else int(rounds)
    Ys = []
    for which in (0, 1):
        Ys.append(
            np.array(
                [
                    Y.reshape(K, -1)
                    for _, _, Y, _ in sample_runs(pair, which, seed, R, rounds=K, progress=progress)
                ]
            )
        )
    A, B = Ys
    m1, m2 = A.mean(axis=0), B.mean(axis=0)
    v1, v2 = A.var(axis=0, ddof=1), B.var(axis=0, ddof=1)
    diag = _renyi_1d(m1, v1, m2, v2, a)
    per_round = []
    for h in range(K):
        d = m1[h] - m2[h]
        S = (np.cov(A[:, h].T) + np.cov(B[:, h].T)) / 2.0
        try:
            per_round.append(a * float(d @ np.linalg.solve(S, d)) / 2.0)
        except np.linalg.LinAlgError:
            per_round.append(math.inf)
    H = well_conditioned_rounds(pair)
    return {
        "schema": "ppadrc.privacy_paper_fit/v1",
        "alpha": a,
        "runs": R,
        "rounds": K,
        "seed": seed,
        "diagonal_all_rounds": float(diag.sum()),
        "diagonal_first_H_rounds": float(diag[:H].sum()),
        "per_round_all_rounds": float(np.sum(per_round)),
        "per_round_first_H_rounds": float(np.sum(per_round[:H])),
        "H": H,
        "diagonal_round0": float(diag[0].sum()),
    }
