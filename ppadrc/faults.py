"""Byzantine fault strategies.

A faulty agent may send a different vector to each normal out-neighbour at every round. A
strategy is a deterministic function of (round t, recipient r, what it has observed — the
transmitted noisy states y(t) of the round — and its own RNG stream). The per-run RNG draws are
made up front (``draw_fault_randomness``) so that the dynamics kernel is a pure function of its
array inputs; the message rule itself is :func:`faulty_message` (numba), used by the kernel and
by :func:`messages_for_round`. ``tests/reference.py`` re-implements the rules from this
docstring alone and must agree bit for bit.

Kinds (scenario ``faulty.strategy.kind``), codes and message of faulty agent f to normal
recipient r at round t. Floating point is evaluated exactly in the order written, coordinate by
coordinate (k = 0..d-1); ȳ_k = (Σ_j y_jk) / n̄ with the sum taken in ascending j from 0.0;
‖v‖ = sqrt(Σ_k v_k²) with the sum in ascending k from 0.0:

0 ``fixed``            msg_k = point_k
1 ``uniform_box``      msg_k = low_k + (high_k - low_k) * U[t, f, r, k]   (U uniform on [0, 1),
                       fresh per round, faulty agent, recipient and coordinate)
2 ``equivocate``       msg = points[(r + t) % len(points)]   (different per recipient)
3 ``adaptive_target``  msg_k = ȳ_k + (factor * max(spread, 1e-12)) * u_k, with
                       spread = max_j ‖y_j - ȳ‖ (0.0 if no j), u_k = (target_k - ȳ_k) / ‖target - ȳ‖
                       (u = 0 when target = ȳ); drags centerpoints toward the target, by at least
                       factor·1e-12 even when the transmitted states have collapsed
4 ``adaptive_outward`` msg_k = ȳ_k + factor * (y_rk - ȳ_k)   (pushes each recipient outward)
5 ``silent``           crash: sends nothing

``factor`` defaults to 2.0. A faulty agent sends only to the normal agents it is linked to in
G(t) (``adj[t, r, f]``); the rule above is evaluated for those.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from .errors import ParameterError, reject_unknown

FAULT_KINDS = (
    "fixed",
    "uniform_box",
    "equivocate",
    "adaptive_target",
    "adaptive_outward",
    "silent",
)

#: the parameters each kind accepts (scenario ``faulty.strategy``)
STRATEGY_FIELDS = {
    "fixed": ("point",),
    "uniform_box": ("low", "high"),
    "equivocate": ("points",),
    "adaptive_target": ("target", "factor"),
    "adaptive_outward": ("factor",),
    "silent": (),
}


def _finite(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def validate_strategy(strat: Any, d: int) -> None:
    """Check a scenario's ``faulty.strategy`` for dimension d; ParameterError naming the field."""
    if not isinstance(strat, dict):
        raise ParameterError("faulty.strategy", f"must be an object; got {type(strat).__name__}")
    kind = strat.get("kind")
    if kind not in FAULT_KINDS:
        raise ParameterError("faulty.strategy.kind", f"must be one of {FAULT_KINDS}; got {kind!r}")
    reject_unknown(strat, ("kind", *STRATEGY_FIELDS[kind]), "faulty.strategy.")

    def vec(key: str) -> None:
        v = np.asarray(strat.get(key), dtype=float)
        if v.shape != (d,) or not np.all(np.isfinite(v)):
            raise ParameterError(f"faulty.strategy.{key}", f"must be a finite {d}-vector")

    if kind == "fixed":
        vec("point")
    elif kind == "uniform_box":
        vec("low")
        vec("high")
        if np.any(np.asarray(strat["low"]) > np.asarray(strat["high"])):
            raise ParameterError("faulty.strategy.low", "must be <= high componentwise")
    elif kind == "equivocate":
        pts = np.asarray(strat.get("points"), dtype=float)
        if pts.ndim != 2 or pts.shape[1] != d or pts.shape[0] < 1 or not np.all(np.isfinite(pts)):
            raise ParameterError("faulty.strategy.points", f"must be a finite (k, {d}) array")
    elif kind == "adaptive_target":
        vec("target")
    if kind in ("adaptive_target", "adaptive_outward"):
        fac = strat.get("factor", 2.0)
        if not _finite(fac):
            raise ParameterError("faulty.strategy.factor", "must be finite")


KIND_CODES = {
    "fixed": 0,
    "uniform_box": 1,
    "equivocate": 2,
    "adaptive_target": 3,
    "adaptive_outward": 4,
    "silent": 5,
}


def strategy_arrays(strategy: dict, d: int) -> tuple[int, np.ndarray, float]:
    """(kind code, parameter rows (k, d), factor) for the numba kernel."""
    kind = strategy["kind"]
    code = KIND_CODES[kind]
    if kind == "fixed":
        params = np.asarray([strategy["point"]], dtype=np.float64)
    elif kind == "uniform_box":
        params = np.asarray([strategy["low"], strategy["high"]], dtype=np.float64)
    elif kind == "equivocate":
        params = np.asarray(strategy["points"], dtype=np.float64)
    elif kind == "adaptive_target":
        params = np.asarray([strategy["target"]], dtype=np.float64)
    else:
        params = np.zeros((1, d))
    return code, np.ascontiguousarray(params.reshape(-1, d)), float(strategy.get("factor", 2.0))


def draw_fault_randomness(
    strategy: dict, rng: np.random.Generator, T: int, n_faulty: int, n_normal: int, d: int
) -> np.ndarray:
    """The faulty agents' own random draws for one run: U of shape (T, |F|, n̄, d) for
    ``uniform_box`` (uniform on [0, 1)), an empty (1, 1, 1, 1) array otherwise."""
    if strategy["kind"] == "uniform_box" and n_faulty > 0:
        return rng.random((T, n_faulty, n_normal, d))
    return np.zeros((1, 1, 1, 1))


@njit(cache=True)
def faulty_message(code, params, factor, U, t, f, r, y, x, adj_t, prev, out):
    """Write faulty agent f's message to recipient r at round t into ``out``; False if silent.

    Observation model (the arguments an adversary may read):
    y: (n̄, d) transmitted noisy states y(t) of the round (rushing: seen before it sends);
    adj_t: (n, n) graph G(t); prev: (max(|F|, 1), n̄, d) the faulty agents' own messages of round
    t − 1 (NaN where none was sent, all NaN at t = 0); U: its own random draws. x: (n̄, d) the
    true states x(t) — readable only by rules of the separate, labelled ``true_states`` threat
    model (none of the six kinds above reads it).
    """
    d = out.shape[0]
    if code == 5:
        return False
    if code == 0:
        out[:] = params[0]
    elif code == 1:
        for k in range(d):
            out[k] = params[0, k] + (params[1, k] - params[0, k]) * U[t, f, r, k]
    elif code == 2:
        out[:] = params[(r + t) % params.shape[0]]
    else:
        nb = y.shape[0]
        ybar = np.zeros(d)
        for j in range(nb):
            for k in range(d):
                ybar[k] += y[j, k]
        for k in range(d):
            ybar[k] /= nb
        if code == 3:
            spread = 0.0
            for j in range(nb):
                s = 0.0
                for k in range(d):
                    dv = y[j, k] - ybar[k]
                    s += dv * dv
                spread = max(spread, math.sqrt(s))
            nrm = 0.0
            for k in range(d):
                dv = params[0, k] - ybar[k]
                nrm += dv * dv
            nrm = math.sqrt(nrm)
            for k in range(d):
                u = (params[0, k] - ybar[k]) / nrm if nrm > 0 else 0.0
                out[k] = ybar[k] + factor * max(spread, 1e-12) * u
        else:
            for k in range(d):
                out[k] = ybar[k] + factor * (y[r, k] - ybar[k])
    return True


def messages_for_round(
    strategy: dict,
    U: np.ndarray,
    t: int,
    y: np.ndarray,
    n_faulty: int,
    x: np.ndarray | None = None,
    adj_t: np.ndarray | None = None,
    prev: np.ndarray | None = None,
):
    """All messages of a round as a (|F|, n̄, d) array (NaN where silent); reference helper.
    x defaults to y, adj_t to the complete graph, prev to no previous messages."""
    nb, d = y.shape
    code, params, factor = strategy_arrays(strategy, d)
    out = np.full((n_faulty, nb, d), np.nan)
    buf = np.empty(d)
    x = y if x is None else x
    n = nb + n_faulty
    adj_t = np.ones((n, n), dtype=np.bool_) if adj_t is None else adj_t
    prev = np.full((max(n_faulty, 1), nb, d), np.nan) if prev is None else prev
    for f in range(n_faulty):
        for r in range(nb):
            if faulty_message(code, params, factor, U, t, f, r, y, x, adj_t, prev, buf):
                out[f, r] = buf
    return out
