"""The object Theorem 4 is about: a scenario and two initial configurations x̄₀, x̄₀′.

``ConfigPair`` holds the scenario (everything but the initial states), x̄₀ and x̄₀′, the per-agent
differences δ_i = x_i′(0) − x_i(0) and dist(x̄₀, x̄₀′) = max_i ‖δ_i‖₂ (the paper's distance of
n̄-tuples, Section II). ``check_order`` validates a Rényi order α > 1, ``theorem4_hypotheses``
checks Theorem 4's hypotheses and returns the ones that fail (for the ``inapplicable`` verdict).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import HypothesisViolation, ParameterError
from ..scenario import Scenario, load_scenario


def check_order(alpha: float, parameter: str = "alpha") -> float:
    """α as a float; ParameterError unless α is a finite number > 1 (Definition 5 needs α > 1)."""
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise ParameterError(
            parameter, f"the Rényi order α must be a number > 1; got {alpha!r}"
        ) from None
    if not (math.isfinite(a) and a > 1.0):
        raise ParameterError(parameter, f"the Rényi order α must be finite and > 1; got {alpha!r}")
    return a


def check_theorem4_noise(sc: Scenario) -> None:
    """Raise unless Theorem 4's ρ is finite: λ > 0 and γ_l > 1 − υ (Algorithm 1's condition).

    HypothesisViolation names ``step_size.gamma_l`` when γ_l <= 1 − υ (ρ = ∞, and the proof's
    geometric series diverges); ParameterError names ``noise.scale`` when λ = 0 (no noise).
    """
    lam, ups, gl = sc.noise_scale, sc.noise_decay, sc.gamma_l
    if not lam > 0:
        raise ParameterError("noise.scale", f"Theorem 4 needs noise, λ > 0; got λ = {lam}")
    if not gl > 1.0 - ups:
        raise HypothesisViolation(
            f"step_size.gamma_l: Theorem 4 needs γ_l > 1 − υ = {1.0 - ups:.6g}; got γ_l = {gl} "
            "(ρ = nυ²/(2λ²[υ² − (1 − γ_l)²]) is not finite)"
        )


@dataclass
class ConfigPair:
    """A scenario with two initial configurations x̄₀ (``sc.initial_states``) and x̄₀′."""

    sc: Scenario
    x0: np.ndarray
    x0_prime: np.ndarray

    def __post_init__(self) -> None:
        self.x0 = np.array(self.x0, dtype=np.float64)
        xp = np.asarray(self.x0_prime, dtype=np.float64)
        if xp.shape != self.x0.shape:
            raise ParameterError(
                "other_initial_states",
                f"x̄₀′ must have the shape of x̄₀ {self.x0.shape} (n̄, d); got {xp.shape}",
            )
        if not np.all(np.isfinite(xp)):
            raise ParameterError("other_initial_states", "x̄₀′ contains NaN or inf")
        self.x0_prime = np.array(xp)

    # -------------------------------------------------------------------------- derived
    @property
    def delta(self) -> np.ndarray:
        """δ_i = x_i′(0) − x_i(0), shape (n̄, d)."""
        return self.x0_prime - self.x0

    @property
    def dist(self) -> float:
        """dist(x̄₀, x̄₀′) = max_i ‖δ_i‖₂."""
        return float(np.max(np.linalg.norm(self.delta, axis=1)))

    @property
    def sc_prime(self) -> Scenario:
        """The scenario started from x̄₀′ (everything else identical)."""
        return self.sc.replace(initial_states=self.x0_prime.tolist())

    def swapped(self) -> ConfigPair:
        return ConfigPair(self.sc_prime, self.x0_prime, self.x0)

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.sc.name,
            "scenario_digest": self.sc.digest(),
            "x0": self.x0.tolist(),
            "x0_prime": self.x0_prime.tolist(),
            "dist": self.dist,
        }

    # -------------------------------------------------------------------------- constructors
    @classmethod
    def from_scenario(cls, sc: Scenario, other: Any = None) -> ConfigPair:
        """x̄₀ from ``sc``; x̄₀′ from ``other``: an (n̄, d) array, a Scenario, a preset name or
        file, or (None) the scenario's ``notes.other_initial_states`` (the privacy presets)."""
        if other is None:
            if "other_initial_states" not in sc.notes:
                raise ParameterError(
                    "other_initial_states",
                    f"scenario {sc.name!r} has no notes.other_initial_states; give x̄₀′",
                )
            xp = sc.notes["other_initial_states"]
        elif isinstance(other, Scenario):
            _check_same_except_x0(sc, other)
            xp = other.initial_states
        elif isinstance(other, str):
            o = load_scenario(other)
            _check_same_except_x0(sc, o)
            xp = o.initial_states
        else:
            xp = other
        try:
            arr = np.asarray(xp, dtype=np.float64)
        except (TypeError, ValueError):
            raise ParameterError("other_initial_states", "x̄₀′ is not a numeric array") from None
        return cls(sc, sc.initial_states, arr)


def _check_same_except_x0(a: Scenario, b: Scenario) -> None:
    ja, jb = a.to_json(), b.to_json()
    for key in (
        "dimension",
        "faulty",
        "graph",
        "noise",
        "step_size",
        "iterations",
        "centerpoint",
        "include_self",
    ):
        if ja[key] != jb[key]:
            raise ParameterError(
                "other_initial_states",
                f"the second configuration's scenario differs in {key!r} "
                f"({ja[key]!r} vs {jb[key]!r}); only the initial states may differ",
            )
