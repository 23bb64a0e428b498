"""Objectives of the adversary search (registry), each with one-sided confidence bounds.

An objective maps the final values of a batch of runs, ``finals`` (R, n̄, d) = x̄(T) per run,
to a number the adversary wants to make large. ξ_T = (1/n̄) Σ_i x_i(T) per run (the final value
of ``ppadrc.montecarlo.summarize``; a finite-horizon stand-in for the paper's ξ, no residual).
A = conv(x̄₀) (normal initial states).

================  ====================================================  ========================
name              value                                                 confidence bounds
================  ====================================================  ========================
``hull_distance`` dist(ξ̂, A), ξ̂ = sample mean of ξ_T over runs:          dist(·, A) is
                  how far E[ξ] is pushed outside the normal hull          1-Lipschitz: dist(ξ̂) ∓ ρ,
                  (Theorem 1 safety / Lemma 4 mean, finding F3)           ρ = ‖(t·se_k)_k‖ with
                                                                          Student t at α/(2d) per
                                                                          side and coordinate
``variance``      max_k var(ξ_T,k) (sample variance, ddof 1): the       max_k of the per-
                  largest coordinate variance (Lemma 4 variance)          coordinate bounds at
                                                                          α/d (min/max of chi-
                                                                          square and fourth-
                                                                          moment bounds)
``outside_C``     P{ξ_T ∉ C}, C = Definition 10/11's hull of x̄₀ swept   Clopper-Pearson (exact)
                  by r_k on the noisy coordinates, r_k = λ/√(1-υ²)
                  (Theorem 3; membership within hull_contains' 1e-9)
================  ====================================================  ========================

Every bound is one-sided at level α: P(lower > true value) <= α, P(upper < true value) <= α
(exact for Clopper-Pearson; under the CLT for the Student t and fourth-moment bounds).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from ..claims.stats import (
    clopper_pearson_lower,
    clopper_pearson_upper,
    variance_lower_bound,
    variance_upper_bound,
)
from ..errors import ParameterError
from ..geometry.hull import distance_to_hull, hull_C, hull_contains
from ..scenario import Scenario


@dataclass(frozen=True)
class Objective:
    """An objective: ``samples`` (per-run statistics from finals), ``value`` (point estimate),
    ``lower`` / ``upper`` (one-sided confidence bounds at level α) of the samples."""

    name: str
    description: str
    samples: Callable[[Scenario, np.ndarray], np.ndarray]
    value: Callable[[Scenario, np.ndarray], float]
    lower: Callable[[Scenario, np.ndarray, float], float]
    upper: Callable[[Scenario, np.ndarray, float], float]

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "description": self.description}


def xi_T(finals: np.ndarray) -> np.ndarray:
    """ξ_T per run: the mean over the normal agents of x_i(T), shape (R, d)."""
    f = np.asarray(finals, dtype=np.float64)
    if f.ndim != 3 or f.shape[0] < 1:
        raise ParameterError("finals", f"must have shape (R >= 1, n̄, d); got {f.shape}")
    return f.mean(axis=1)


# ---------------------------------------------------------------------------------- hull distance


def _mean_radius(xi: np.ndarray, alpha: float) -> float:
    """ρ with P(‖E[ξ] - ξ̂‖ > ρ) <= α: per-coordinate two-sided Student t at α/d."""
    R, d = xi.shape
    if R < 2:
        raise ParameterError("runs", f"a confidence bound needs >= 2 runs; got {R}")
    se = xi.std(axis=0, ddof=1) / math.sqrt(R)
    q = float(stats.t.ppf(1.0 - alpha / (2 * d), R - 1))
    return float(np.linalg.norm(q * se))


def _hd_value(sc: Scenario, xi: np.ndarray) -> float:
    return float(distance_to_hull(sc.initial_states, xi.mean(axis=0)))


def _hd_lower(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    return max(0.0, _hd_value(sc, xi) - _mean_radius(xi, alpha))


def _hd_upper(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    return _hd_value(sc, xi) + _mean_radius(xi, alpha)


# ---------------------------------------------------------------------------------- variance


def _var_value(sc: Scenario, xi: np.ndarray) -> float:
    if xi.shape[0] < 2:
        raise ParameterError("runs", f"a variance needs >= 2 runs; got {xi.shape[0]}")
    return float(np.max(xi.var(axis=0, ddof=1)))


def _var_lower(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    d = xi.shape[1]
    return max(max(0.0, variance_lower_bound(xi[:, k], alpha / d)[1]) for k in range(d))


def _var_upper(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    d = xi.shape[1]
    return max(variance_upper_bound(xi[:, k], alpha / d)[1] for k in range(d))


# ---------------------------------------------------------------------------------- P{ξ ∉ C}


def c_radius(sc: Scenario) -> list[float]:
    """r_k = λ/√(1-υ²) on every noisy coordinate (the C of the ``outside_C`` objective)."""
    r = sc.noise_scale / math.sqrt(1.0 - sc.noise_decay**2)
    return [r] * len(sc.noisy_dims)


def _outside(sc: Scenario, xi: np.ndarray) -> np.ndarray:
    C = hull_C(sc.initial_states, sc.noisy_dims, c_radius(sc))
    return ~hull_contains(C, xi)


def _oc_value(sc: Scenario, xi: np.ndarray) -> float:
    return float(_outside(sc, xi).mean())


def _oc_lower(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    return clopper_pearson_lower(int(_outside(sc, xi).sum()), xi.shape[0], alpha)


def _oc_upper(sc: Scenario, xi: np.ndarray, alpha: float) -> float:
    return clopper_pearson_upper(int(_outside(sc, xi).sum()), xi.shape[0], alpha)


def _xi_samples(sc: Scenario, finals: np.ndarray) -> np.ndarray:
    return xi_T(finals)


OBJECTIVES: dict[str, Objective] = {
    o.name: o
    for o in (
        Objective(
            "hull_distance",
            "dist(mean of ξ_T over runs, conv(x̄₀)): E[ξ] pushed outside the normal hull",
            _xi_samples,
            _hd_value,
            _hd_lower,
            _hd_upper,
        ),
        Objective(
            "variance",
            "max_k var(ξ_T,k): the largest coordinate variance of the final value",
            _xi_samples,
            _var_value,
            _var_lower,
            _var_upper,
        ),
        Objective(
            "outside_C",
            "P{ξ_T ∉ C}, C the hull of x̄₀ swept by r_k = λ/√(1-υ²) on the noisy coordinates",
            _xi_samples,
            _oc_value,
            _oc_lower,
            _oc_upper,
        ),
    )
}


def get_objective(name: Any) -> Objective:
    """The registered objective ``name``; ParameterError naming ``objective`` otherwise."""
    if not isinstance(name, str) or name not in OBJECTIVES:
        raise ParameterError(
            "objective", f"unknown objective {name!r}; known: {sorted(OBJECTIVES)}"
        )
    return OBJECTIVES[name]
