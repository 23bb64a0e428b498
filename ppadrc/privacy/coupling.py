"""The noise coupling of Theorem 4's proof (eq. ``eq:privacy_noise``), built and checked.

The proof maps a noise sequence N of a run from x̄₀ to N′ of a run from x̄₀′,

    η_i′(h) = η_i(h) − P_i(h) δ_i,   P_i(h) = Π_{t<h} (1 − γ_i(t))  (P_i(0) = 1),

and claims by induction that x_i′(h) = x_i(h) + P_i(h) δ_i and y′(h) = y(h) for every h, so that
Y_{x̄₀}(N) = Y_{x̄₀′}(N′). This module builds that map on the dynamics' inputs and checks the
claim on actual runs of ``ppadrc.dynamics``:

* ``proof`` map: z′ = z − P δ / σ(h) fed to the kernel literally. In floating point y′(0) equals
  y(0) only to rounding (fl(x₀′ + σ z′) ≠ fl(x₀ + σ z) in the last bit), and the transcripts
  then agree only as far as the centerpoint kernel is continuous in its input at the ulp level;
  the measured gap is reported (``proof_map_max_dy``).
* ``coupled`` pair (the check): round by round, x(h) and x′(h) follow Algorithm 1 on the same
  transmitted doubles ỹ(h); ỹ(h) is the run's draw moved by at most a few hundred ulps to a
  double reachable from both x(h) and x′(h), and z̃, z̃′ are the noises that produce it in the
  kernel. Both kernel runs must transmit Ỹ bit for bit, and x′(h) − x(h) must equal the proof's
  P(h)δ to rounding; then z̃′ − z̃ = −P(h)δ/σ(h) up to rounding of the shift — the proof's map.
  Where this passes, Y from x̄₀′ is Y from x̄₀ with the noise shifted by c(h) = P(h)δ, and the
  exact divergence of ``exact.py`` applies (to the real-arithmetic mechanism).

Where the coupling cannot hold at all: δ with a component on a noise-free dimension (partial
noise, ``noise.dims``): y_i(0) then differs deterministically and D_α = ∞.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import RunInputs, _run_one, build_run_inputs, noise_sd
from ..errors import DegenerateInputError
from .inversion import invert
from .pair import ConfigPair

#: Rounding level for the realized shift x′(h) − x(h) against the proof's P(h)δ, relative to the
#: largest |state| (as ``dynamics.ROUNDING_TOL_REL``: 2⁻⁴⁰, about 4,096 ulps).
SHIFT_TOL_REL = 2.0**-40


def decay_products(gamma: np.ndarray) -> np.ndarray:
    """P_i(h) = Π_{t<h}(1 − γ_i(t)) for h = 0..T−1 (shape (T, n̄)), P_i(0) = 1."""
    g = np.asarray(gamma, dtype=np.float64)
    P = np.ones_like(g)
    if g.shape[0] > 1:
        P[1:] = np.cumprod(1.0 - g[:-1], axis=0)
    return P


def proof_shift(gamma: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """c_i(h) = P_i(h) δ_i, shape (T, n̄, d): the proof's x_i′(h) − x_i(h) and η_i(h) − η_i′(h)."""
    return decay_products(gamma)[:, :, None] * np.asarray(delta)[None, :, :]


def noise_free_components(pair: ConfigPair) -> list[tuple[int, int]]:
    """(agent, dimension) pairs where δ_i has a non-zero component on a noise-free dimension."""
    noisy = set(pair.sc.noisy_dims)
    return [(int(i), int(k)) for i, k in zip(*np.nonzero(pair.delta)) if int(k) not in noisy]


def proof_mapped_inputs(pair: ConfigPair, inputs: RunInputs) -> RunInputs:
    """The proof's N′ as kernel inputs: z′ = z − c(h)/σ(h) on the noisy dimensions."""
    sd = noise_sd(pair.sc)
    c = proof_shift(inputs.gamma, pair.delta)[:, :, pair.sc.noisy_dims]
    return RunInputs(inputs.adj, inputs.z - c / sd[:, None, None], inputs.fault_u, inputs.gamma)


def _solve_noise(a: np.ndarray, yt: np.ndarray, sig: float) -> tuple[np.ndarray, np.ndarray]:
    """z with fl(a + fl(sig * z)) == yt elementwise where found (mask ``ok``)."""
    if sig == 0.0:
        return np.zeros_like(a), a == yt
    z0 = (yt - a) / sig
    z, ok = z0.copy(), (a + sig * z0) == yt
    for k in (1, 2):
        for direction in (np.inf, -np.inf):
            cand = z0
            for _ in range(k):
                cand = np.nextafter(cand, direction)
            hit = (~ok) & ((a + sig * cand) == yt)
            z = np.where(hit, cand, z)
            ok |= hit
    return z, ok


def realized_mapped_inputs(
    pair: ConfigPair, inputs: RunInputs, Y: np.ndarray
) -> tuple[RunInputs, np.ndarray, int]:
    """z′ with fl(x′(h) + fl(σ(h) z′(h))) == y(h) on the noisy dimensions wherever such a double
    exists, x′ = Algorithm 1 from x̄₀′ on the received sets of Y (``inversion.invert``).

    Returns (inputs′, X′ (T + 1, n̄, d), number of unreachable entries). An entry is unreachable
    when no double b gives fl(x′ + b) == y: the doubles a floating-point Gaussian mechanism can
    transmit depend on its input (e.g. y ∈ [1, 2) with |b| ∈ [2, 4): fl(x + b) = x + b exactly,
    so the last bit of y is that of x; cf. Mironov 2012). There z′ is the nearest solution.
    """
    sc = pair.sc
    sd = noise_sd(sc)
    Xp = invert(sc, pair.x0_prime, inputs, Y)
    dims = sc.noisy_dims
    a = Xp[:-1][:, :, dims]
    yt = Y[:, :, dims]
    z = np.empty_like(a)
    unreachable = 0
    for h in range(a.shape[0]):
        z[h], ok = _solve_noise(a[h], yt[h], float(sd[h]))
        unreachable += int((~ok).sum())
    return RunInputs(inputs.adj, z, inputs.fault_u, inputs.gamma), Xp, unreachable


@dataclass
class RunCoupling:
    """The coupling on one run: see ``check_run``."""

    run: int
    ok: bool  # kernel ≡ Algorithm-1 stepper, and x′(h) − x(h) = P(h)δ to rounding
    kernel_matches_stepper: bool  # inverting the kernel's Y from x̄₀ gives its X bit for bit
    max_shift_error: float  # max_h |x′(h) − x(h) − P(h)δ| on the same received sets
    shift_error_ulps: float  # the same in ulps of the largest |state|
    unreachable_entries: int  # transmissions y no double noise can produce from x′ (float)
    end_to_end_max_dy: float  # max |Y′ − Y|, kernel from x̄₀′ on the realized z′
    end_to_end_first_round: int  # first round where that exceeds rounding level (-1: none)
    end_to_end_bitwise: bool
    proof_map_max_dy: float  # max |Y′ − Y|, kernel from x̄₀′ on the proof's z − Pδ/σ literally
    proof_map_first_round: int
    error: str | None = None

    def to_json(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class CouplingReport:
    """Whether the proof's coupling holds for a pair on the checked runs, and why not."""

    verified: bool
    reason: str
    seed: int
    runs: list[RunCoupling]
    scenario: str
    tolerance_rel: float = SHIFT_TOL_REL

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": "ppadrc.privacy_coupling/v1",
            "scenario": self.scenario,
            "verified": self.verified,
            "reason": self.reason,
            "seed": self.seed,
            "n_runs": len(self.runs),
            "tolerance_rel": self.tolerance_rel,
            "max_shift_error_ulps": max((r.shift_error_ulps for r in self.runs), default=None),
            "max_proof_map_dy": max((r.proof_map_max_dy for r in self.runs), default=None),
            "max_end_to_end_dy": max((r.end_to_end_max_dy for r in self.runs), default=None),
            "unreachable_entries": sum(r.unreachable_entries for r in self.runs),
            "runs": [r.to_json() for r in self.runs],
        }


def _gap(Y2: np.ndarray, Y: np.ndarray, tol: float) -> tuple[float, int]:
    dy = np.abs(Y2 - Y).reshape(Y.shape[0], -1).max(axis=1)
    bad = np.nonzero(dy > tol)[0]
    return float(dy.max()), int(bad[0]) if bad.size else -1


def check_run(pair: ConfigPair, inputs: RunInputs, run: int = 0) -> RunCoupling:
    """The proof's coupling on one run of the kernel.

    1. Kernel from x̄₀ with noise N → X, Y. Inverting Y from x̄₀ (Algorithm 1 on the received
       sets, ``inversion.invert``) must give X bit for bit: the stepper is the kernel.
    2. x′(h) = Algorithm 1 from x̄₀′ on the *same* received sets (what Y_x̄₀′(N′) = Y forces);
       the proof's induction claims x′(h) − x(h) = P(h)δ: checked to SHIFT_TOL_REL × scale.
    3. End to end (reported, not required): the kernel from x̄₀′ on the realized z′ and on the
       proof's literal z′ = z − Pδ/σ; the gap max |Y′ − Y| and its first round.
    """
    sc, scp = pair.sc, pair.sc_prime
    inf = math.inf
    try:
        _, rec0, _, _ = _run_one(sc, inputs, 1, run)
    except DegenerateInputError as exc:
        return RunCoupling(
            run, False, False, inf, inf, 0, inf, -2, False, inf, -2, f"x̄₀ run: {exc}"
        )
    X, Y = rec0[0], rec0[2]
    scale = max(float(np.abs(X).max()), float(np.abs(Y).max()), float(np.abs(pair.x0_prime).max()))
    tol = SHIFT_TOL_REL * scale
    X_inv = invert(sc, pair.x0, inputs, Y)
    same = bool(np.array_equal(X_inv[:-1], X))
    inp2, Xp, unreachable = realized_mapped_inputs(pair, inputs, Y)
    c = proof_shift(inputs.gamma, pair.delta)
    err = float(np.abs((Xp[:-1] - X) - c).max())
    try:
        _, rec2, _, _ = _run_one(scp, inp2, 1, run)
        e2e, e2e_first = _gap(rec2[2], Y, tol)
        bitwise = bool(np.array_equal(rec2[2], Y))
    except DegenerateInputError:
        e2e, e2e_first, bitwise = inf, -2, False
    try:
        _, recp, _, _ = _run_one(scp, proof_mapped_inputs(pair, inputs), 1, run)
        pm, pm_first = _gap(recp[2], Y, tol)
    except DegenerateInputError:
        pm, pm_first = inf, -2
    ok = same and err <= tol
    error = None
    if not same:
        error = "inverting the kernel's transcript does not reproduce its states (kernel ≠ stepper)"
    elif not ok:
        error = f"x′(h) − x(h) deviates from P(h)δ by {err:.3g} (> rounding level {tol:.3g})"
    return RunCoupling(
        run,
        ok,
        same,
        err,
        err / float(np.spacing(scale)),
        unreachable,
        e2e,
        e2e_first,
        bitwise,
        pm,
        pm_first,
        error,
    )


def check_coupling(pair: ConfigPair, seed: int = 0, runs: int = 3) -> CouplingReport:
    """Check the proof's coupling on ``runs`` runs (seed, run = 0..runs−1) of the scenario.

    Verified iff δ lives on the noisy dimensions and, on every run, the kernel is reproduced
    by the Algorithm-1 stepper and x′(h) − x(h) = P(h)δ within SHIFT_TOL_REL × (largest |state|)
    on the same received sets (steps 1-2 of ``check_run``). The end-to-end transcript gaps of
    the floating-point kernel are reported alongside.
    """
    sc = pair.sc
    nf = noise_free_components(pair)
    if nf:
        return CouplingReport(
            False,
            f"δ has components on noise-free dimensions (agent, dim) {nf[:5]}: y_i(0) differs "
            "deterministically between the configurations, so no noise map exists and "
            "D_α = ∞ for every α",
            seed,
            [],
            sc.name,
        )
    results = [check_run(pair, build_run_inputs(sc, seed, r), r) for r in range(runs)]
    bad = [r for r in results if not r.ok]
    if bad:
        return CouplingReport(False, f"run {bad[0].run}: {bad[0].error}", seed, results, sc.name)
    return CouplingReport(
        True,
        "on the same received sets x′(h) − x(h) = P(h)δ to rounding on every checked run (the "
        "kernel is the stepper, bit for bit)",
        seed,
        results,
        sc.name,
    )
