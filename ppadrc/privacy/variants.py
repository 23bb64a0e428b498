"""Modelling choices the paper leaves open, and which of them break the proof's coupling.

A pure-Python reference of Algorithm 1 (any d, any centerpoint algorithm of the registry) with
switches for the choices the coupling depends on:

* ``self_value``: what agent i puts in its own centerpoint set — ``"none"`` (the paper's reading,
  no self loop), ``"noisy"`` (its transmitted y_i(t), as the kernel's ``include_self``),
  ``"true"`` (its true state x_i(t));
* ``step_rule``: ``"schedule"`` (γ_i(t) given in advance, as in the kernel) or ``"state"``
  (γ_i(t) = γ_l + (γ_m − γ_l) min(1, ‖s_i(t) − x_i(t)‖): a state-dependent step size);
* ``adversary_sees``: ``"Y"`` (faulty agents observe the transmissions, as in the kernel) or
  ``"X"`` (they observe the true states): message to r = x̄ + factor (v_r − v̄), v = y or x.

The coupling check (``coupling_holds``): draw Y from x̄₀; run x̄₀′ on the *same* received
transmissions; the proof needs x′(h) − x(h) = P(h)δ with P the x̄₀-run's step sizes. Randomized
centerpoint algorithms get the same seed in both configurations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..geometry.registry import centerpoint

SELF_VALUES = ("none", "noisy", "true")
STEP_RULES = ("schedule", "state")
ADVERSARY_SEES = ("Y", "X")


@dataclass
class Variant:
    n_faulty: int = 1
    factor: float = 3.0
    lam: float = 1.0
    ups: float = 0.8
    gamma_l: float = 0.4
    gamma_m: float = 0.6
    self_value: str = "none"
    step_rule: str = "schedule"
    adversary_sees: str = "Y"
    algorithm: str = "exact"

    def __post_init__(self) -> None:
        for name, val, allowed in (
            ("self_value", self.self_value, SELF_VALUES),
            ("step_rule", self.step_rule, STEP_RULES),
            ("adversary_sees", self.adversary_sees, ADVERSARY_SEES),
        ):
            if val not in allowed:
                raise ParameterError(name, f"must be one of {allowed}; got {val!r}")


def _states_on(v: Variant, x0: np.ndarray, Y: np.ndarray, gamma: np.ndarray, seed: int):
    """States x(0..K) and used γ (K, n̄) when the transmissions are Y (K, n̄, d), complete graph."""
    K, nb, d = Y.shape
    X = np.empty((K + 1, nb, d))
    G = np.empty((K, nb))
    X[0] = x0
    for t in range(K):
        x, y = X[t], Y[t]
        obs = y if v.adversary_sees == "Y" else x
        ob = obs.mean(axis=0)
        for i in range(nb):
            pts = [y[j] for j in range(nb) if j != i]
            if v.self_value == "noisy":
                pts.append(y[i])
            elif v.self_value == "true":
                pts.append(x[i])
            pts += [ob + v.factor * (obs[i] - ob)] * v.n_faulty
            rng = np.random.default_rng([seed, t, i])
            s = centerpoint(np.asarray(pts), v.algorithm, rng=rng, verify=False).point
            if v.step_rule == "schedule":
                g = gamma[t, i]
            else:
                g = v.gamma_l + (v.gamma_m - v.gamma_l) * min(1.0, float(np.linalg.norm(s - x[i])))
            G[t, i] = g
            X[t + 1, i] = g * s + (1.0 - g) * x[i]
    return X, G


def run_variant(v: Variant, x0: np.ndarray, T: int, seed: int):
    """(X (T+1, n̄, d), Y (T, n̄, d), γ used) of one run from x0 with fresh noise."""
    x0 = np.asarray(x0, dtype=np.float64)
    nb, d = x0.shape
    rng = np.random.default_rng([seed, 10**6])
    z = rng.standard_normal((T, nb, d))
    gamma = rng.uniform(v.gamma_l, v.gamma_m, size=(T, nb))
    sd = v.lam * v.ups ** np.arange(T)
    X = np.empty((T + 1, nb, d))
    Y = np.empty((T, nb, d))
    G = np.empty((T, nb))
    X[0] = x0
    for t in range(T):  # transmissions depend on x(t), which depends on Y(<t): step by step
        Y[t] = X[t] + sd[t] * z[t]
        Xt, Gt = _states_on(v, x0, Y[: t + 1], gamma, seed)
        X[t + 1], G[t] = Xt[t + 1], Gt[t]
    return X, Y, G


def coupling_holds(v: Variant, x0, x0p, T: int = 6, seed: int = 0, tol: float = 1e-9):
    """(holds, max |x′(h) − x(h) − P(h)δ|): x′ from x̄₀′ on the x̄₀-run's transmissions."""
    x0 = np.asarray(x0, dtype=np.float64)
    x0p = np.asarray(x0p, dtype=np.float64)
    X, Y, G = run_variant(v, x0, T, seed)
    Xp, _ = _states_on(v, x0p, Y, G, seed)
    P = np.ones((T + 1, x0.shape[0]))
    P[1:] = np.cumprod(1.0 - G, axis=0)
    err = float(np.abs((Xp - X) - P[:, :, None] * (x0p - x0)[None]).max())
    scale = max(1.0, float(np.abs(X).max()))
    return err <= tol * scale, err
