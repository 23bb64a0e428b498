"""Algorithm 1 (PP-ADRC) exactly, as a pure function of (scenario, seed, run index).

For every round t = 0..T-1 and every normal agent i:

* transmission: y_i(t) = x_i(t) + η_i(t), η_i(t) ~ N(0, λ² υ^{2t} I) on the noisy dimensions
  (``noise.dims``; the other coordinates get no noise), computed as λ·υ^t·z with z standard normal;
* calculation: s_i(t) = centerpoint of what agent i receives: y_j(t) for j ∈ N̄_i^in(t) (ascending
  j), its own y_i(t) if ``include_self``, then the messages of its faulty in-neighbours (ascending);
* update: x_i(t+1) = γ_i(t) s_i(t) + (1 - γ_i(t)) x_i(t).

Randomness: the run's streams come from ``SeedSequence(seed, spawn_key=(run,))`` spawned into
four children — graph, noise, faults, step sizes — and are drawn up front; the numba kernel is then
a deterministic function of arrays. Results depend only on (scenario, seed, run index): the same
bits whatever the batch size, worker count or order (tested).

Every centerpoint comes with its exact Tukey depth; a set where no representable point of the
guaranteed depth exists stops the run with :class:`~ppadrc.errors.DegenerateInputError` naming
(run, t, i) — never a silent wrong answer.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numba import njit

from ._validate import check_seed
from .errors import DegenerateInputError, ParameterError
from .faults import draw_fault_randomness, faulty_message, strategy_arrays
from .geometry.kernels import centerpoint_2d, centerpoint_3d
from .network.from_scenario import build_graphs, check_hypotheses, graph_is_random
from .scenario import Scenario

STREAMS = ("graph", "noise", "faults", "steps")

#: Version of the results: bump whenever a change makes any run (scenario, seed, run index)
#: produce different bits (kernel, random draws, fault rules, centerpoint kernels). Checkpoints
#: record it (``ppadrc.montecarlo``), so a resume never mixes results of different versions.
#: 2: σ(t) correctly rounded (was numpy's ``power``).
KERNEL_VERSION = 2

#: A centerpoint whose real depth region contains no floating-point point is accepted only
#: within this distance of the region, relative to the set's largest |coordinate| (2**-40,
#: about 4096 ulps): rounding level, far below any quantity the paper's claims are about.
#: Observed: ~2 ulps in 2-D (clipping estimate); in 3-D the bound used is the diagonal of the
#: bounding box of the collapsed cluster (rigorous but crude), observed up to ~400 ulps.
ROUNDING_TOL_REL = 2.0**-40


def noise_sd(sc: Scenario) -> np.ndarray:
    """σ(t) = λ υ^t for t = 0..T-1 (the noise standard deviation; Σ(t) = σ(t)² I).

    Each σ(t) is the correctly rounded double of the exact real λυ^t (for the doubles λ, υ of
    the scenario), so it does not depend on the CPU or the library computing powers (numpy's
    vectorised ``power`` differs from the C library's ``pow`` by an ulp in about 5% of the
    t = 0..1999 here, and neither is correctly rounded). Prefix-stable in T by construction."""
    return _noise_sd(float(sc.noise_scale), float(sc.noise_decay), int(sc.iterations)).copy()


@functools.lru_cache(maxsize=32)
def _noise_sd(lam: float, ups: float, T: int, bits: int = 128) -> np.ndarray:
    # λυ^t = ln·an^t / (ld·2^(s t)) exactly (λ = ln/ld, υ = an/2^s as binary fractions). Track
    # it in an integer interval [lo, hi]·2^-e kept to ~``bits`` bits (floor/ceil on every
    # truncation); when both ends round to the same double, that is the correctly rounded
    # value (rounding is monotone). Otherwise (probability ~t·2^-75) use the exact fraction.
    out = np.zeros(T)
    if lam == 0.0:
        return out
    an, ad = ups.as_integer_ratio()
    ln, ld = lam.as_integer_ratio()
    s, e = ad.bit_length() - 1, ld.bit_length() - 1
    lo = hi = ln
    for t in range(T):
        a = lo / (1 << e) if e >= 0 else float(lo << -e)
        b = hi / (1 << e) if e >= 0 else float(hi << -e)
        if a != b:
            a = float(Fraction(ln * an**t, ld * ad**t))
        out[t] = a
        if b == 0.0:  # λυ^t decreases: every later value rounds to 0 too
            break
        lo, hi, e = lo * an, hi * an, e + s
        excess = lo.bit_length() - bits
        if excess > 0:
            lo, hi, e = lo >> excess, -((-hi) >> excess), e - excess
    out.flags.writeable = False
    return out


def run_streams(seed: int, run: int) -> dict[str, np.random.Generator]:
    """The independent RNG streams of one run (a pure function of seed and run index)."""
    seed = check_seed(seed)
    if isinstance(run, bool) or not isinstance(run, int | np.integer) or run < 0:
        raise ParameterError("run_index", f"must be an int >= 0; got {run!r}")
    ss = np.random.SeedSequence(seed, spawn_key=(int(run),))
    return {name: np.random.default_rng(c) for name, c in zip(STREAMS, ss.spawn(len(STREAMS)))}


# ------------------------------------------------------------------------------------------------
# graphs
# ------------------------------------------------------------------------------------------------


# ------------------------------------------------------------------------------------------------
# per-run inputs
# ------------------------------------------------------------------------------------------------


@dataclass
class RunInputs:
    """All random inputs of one run, drawn up front from the run's streams."""

    adj: np.ndarray  # (T, n, n) bool
    z: np.ndarray  # (T, n̄, |noisy dims|) standard normal
    fault_u: np.ndarray  # (T, |F|, n̄, d) uniform or (1,1,1,1)
    gamma: np.ndarray  # (T, n̄)


def build_run_inputs(sc: Scenario, seed: int, run: int, shared_adj: np.ndarray | None = None):
    st = run_streams(seed, run)
    T, nb, d = sc.iterations, sc.n_normal, sc.dimension
    if graph_is_random(sc):
        adj = build_graphs(sc, st["graph"])
    else:
        adj = shared_adj if shared_adj is not None else build_graphs(sc)
    z = st["noise"].standard_normal((T, nb, len(sc.noisy_dims)))
    fu = draw_fault_randomness(
        sc.faulty.get("strategy", {"kind": "silent"}), st["faults"], T, sc.n_faulty, nb, d
    )
    ss = sc.step_size
    if ss["kind"] == "constant":
        gamma = np.full((T, nb), float(ss["value"]))
    else:
        gamma = st["steps"].uniform(ss["gamma_l"], ss["gamma_m"], size=(T, nb))
    return RunInputs(adj=adj, z=z, fault_u=fu, gamma=gamma)


# ------------------------------------------------------------------------------------------------
# the kernel
# ------------------------------------------------------------------------------------------------


@njit(cache=True)
def _settled(x, t0, T, z, noisy_dims, sd, gamma):
    """True iff x(T) = x(t0) provably: all normal states are bit-identical (= x*), every future
    transmission is exactly x* (x* + λυ^t z == x* in floating point, checked on the run's actual
    noise draws) and x* is a fixed point of every future update fl(γ x* + (1 - γ) x*). Then the
    multiplicity rule of the centerpoint kernel returns s_i(t) = x* exactly (under the fault
    condition x* has multiplicity m - n_f >= ceil(m/3) in every set), so nothing changes."""
    nb, d = x.shape
    for i in range(1, nb):
        for k in range(d):
            if x[i, k] != x[0, k]:
                return False
    for t in range(t0, T):
        sig = sd[t]
        for i in range(nb):
            for kk in range(noisy_dims.shape[0]):
                k = noisy_dims[kk]
                if x[0, k] + sig * z[t, i, kk] != x[0, k]:
                    return False
            g = gamma[t, i]
            for k in range(d):
                if g * x[0, k] + (1.0 - g) * x[0, k] != x[0, k]:
                    return False
    return True


@njit(cache=True)
def run_kernel(
    x0,
    adj,
    z,
    noisy_dims,
    sd,
    gamma,
    fcode,
    fparams,
    ffactor,
    fault_u,
    include_self,
    rec_every,
    recX,
    recN,
    recY,
    recS,
    recF,
    recD,
    recV,
    fail_set,
    early_exit,
):
    """Algorithm 1 for one run.

    Returns (final states (n̄, d), status, t_fail, i_fail, n_approx, max_violation).
    status 0 = ok; 1 = no acceptable centerpoint at (t_fail, i_fail) (``fail_set`` holds the
    set). n_approx counts the centerpoints whose depth region held no floating-point point of
    the guaranteed depth; they lie within max_violation * scale (<= ROUNDING_TOL_REL * scale)
    of it. Recording arrays (first axis = recorded rounds t = 0, rec_every, ...) are filled
    when rec_every > 0: recX x(t), recN η(t), recY y(t), recS s_i(t), recF faulty messages (NaN
    if none), recD depths, recV (NaN where the depth is >= ceil(m/3), else the rounding-level
    violation estimate).
    """
    T, n, _ = adj.shape
    nb, d = x0.shape
    nf = n - nb
    x = x0.copy()
    xn = np.empty_like(x)
    y = np.empty_like(x)
    eta = np.zeros_like(x)
    msg = np.empty((max(nf, 1), nb, d))
    prev = np.full((max(nf, 1), nb, d), np.nan)
    has = np.zeros((max(nf, 1), nb), dtype=np.bool_)
    mbuf = np.empty(d)
    cap = n + 1
    buf = np.empty((cap, d))
    ws = np.empty((5, 4 + cap * (cap - 1)))
    idx = np.empty(cap, dtype=np.int64)
    ang = np.empty(cap)
    half = np.empty(cap, dtype=np.int64)
    nl = np.zeros((cap, cap), dtype=np.int64)
    nr = np.zeros((cap, cap), dtype=np.int64)
    px = np.empty(cap)
    py = np.empty(cap)
    s = np.empty(d)
    ndn = noisy_dims.shape[0]
    n_approx = 0
    max_viol = 0.0
    next_exit_check = 0
    for t in range(T):
        if early_exit and rec_every == 0 and t >= next_exit_check:
            if _settled(x, t, T, z, noisy_dims, sd, gamma):
                return x, 0, -1, -1, n_approx, max_viol
            next_exit_check = t + 16
        sig = sd[t]
        for i in range(nb):
            for k in range(d):
                eta[i, k] = 0.0
            for kk in range(ndn):
                eta[i, noisy_dims[kk]] = sig * z[t, i, kk]
            for k in range(d):
                y[i, k] = x[i, k] + eta[i, k]
        for f in range(nf):
            for r in range(nb):
                has[f, r] = False
                if adj[t, r, nb + f]:
                    if faulty_message(
                        fcode, fparams, ffactor, fault_u, t, f, r, y, x, adj[t], prev, mbuf
                    ):
                        has[f, r] = True
                        msg[f, r] = mbuf
        rec = rec_every > 0 and t % rec_every == 0
        ri = t // rec_every if rec_every > 0 else 0
        for i in range(nb):
            m = 0
            for j in range(nb):
                if adj[t, i, j] or (include_self and j == i):
                    buf[m] = y[j]
                    m += 1
            for f in range(nf):
                if has[f, i]:
                    buf[m] = msg[f, i]
                    m += 1
            if m == 0:
                # nobody heard (possible only outside the hypotheses): keep the state
                for k in range(d):
                    s[k] = x[i, k]
                dep, kk, viol = 0, 0, 0.0
            else:
                if d == 2:
                    dep, viol, scale, kk = centerpoint_2d(
                        buf, m, ws, idx, ang, half, nl, nr, px, py, s
                    )
                else:
                    dep, kk, viol = centerpoint_3d(buf, m, s)
                    scale = np.abs(buf[:m]).max()
                if dep < kk:
                    # rounding-level centerpoint (see ROUNDING_TOL_REL) or a genuine failure
                    if not viol <= scale * ROUNDING_TOL_REL:
                        fail_set[:m] = buf[:m]
                        fail_set[m:] = np.nan
                        return x, 1, t, i, n_approx, max_viol
                    n_approx += 1
                    max_viol = max(max_viol, viol / scale)
            g = gamma[t, i]
            for k in range(d):
                xn[i, k] = g * s[k] + (1.0 - g) * x[i, k]
            if rec:
                recS[ri, i] = s
                recD[ri, i] = dep
                recV[ri, i] = viol if dep < kk else np.nan
        if rec:
            recX[ri] = x
            recN[ri] = eta
            recY[ri] = y
            for f in range(nf):
                for r in range(nb):
                    if has[f, r]:
                        recF[ri, f, r] = msg[f, r]
                    else:
                        recF[ri, f, r] = np.nan
        for f in range(nf):
            for r in range(nb):
                if has[f, r]:
                    prev[f, r] = msg[f, r]
                else:
                    prev[f, r] = np.nan
        x, xn = xn, x
    return x, 0, -1, -1, n_approx, max_viol


# ------------------------------------------------------------------------------------------------
# public API
# ------------------------------------------------------------------------------------------------


@dataclass
class Transcript:
    """One run's record. Recorded rounds are ``rounds`` (every ``record_every``-th t < T).

    X: x̄(t) (K, n̄, d); N: η(t); Y: y(t); S: s_i(t); F: faulty messages (K, |F|, n̄, d), NaN where
    none was sent; depth: exact depth of each s_i(t) (K, n̄); violation: NaN where that depth
    reaches ceil(m/3), else the rounding-level distance to the depth region (K, n̄); final: x̄(T)
    (n̄, d); adj: G(t) (T, n, n); n_approx / max_violation: rounding-level centerpoints (see
    ``run_kernel``).
    """

    rounds: np.ndarray
    X: np.ndarray
    N: np.ndarray
    Y: np.ndarray
    S: np.ndarray
    F: np.ndarray
    depth: np.ndarray
    violation: np.ndarray
    final: np.ndarray
    adj: np.ndarray | None = None
    n_approx: int = 0
    max_violation: float = 0.0


def centerpoint_of_received_set(points: np.ndarray) -> tuple[np.ndarray, int, int, float, float]:
    """s_i(t) exactly as the kernel computes it for one received set (m, d), d = 2, 3, in the
    order given: (s, exact depth, guaranteed depth k = ceil(m/(d+1)), violation, scale).

    violation is 0 when depth >= k, else the kernel's bound on the distance of s to the depth
    region D_k (accepted iff <= ROUNDING_TOL_REL * scale; scale = max |coordinate|). For
    replaying or checking a transcript (tests/reference.py uses it to tie the recorded s_i(t)
    to the received set it re-assembles)."""
    pts = np.ascontiguousarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3) or pts.shape[0] < 1:
        raise ParameterError("points", f"must have shape (m >= 1, d in (2, 3)); got {pts.shape}")
    m, d = pts.shape
    s = np.empty(d)
    if d == 2:
        cap = m
        dep, viol, scale, k = centerpoint_2d(
            pts.copy(),
            m,
            np.empty((5, 4 + cap * (cap - 1))),
            np.empty(cap, dtype=np.int64),
            np.empty(cap),
            np.empty(cap, dtype=np.int64),
            np.zeros((cap, cap), dtype=np.int64),
            np.zeros((cap, cap), dtype=np.int64),
            np.empty(cap),
            np.empty(cap),
            s,
        )
    else:
        dep, k, viol = centerpoint_3d(pts.copy(), m, s)
        scale = np.abs(pts).max()
    return s, int(dep), int(k), float(viol), float(scale)


def _kernel_args(sc: Scenario):
    strat = sc.faulty.get("strategy", {"kind": "silent"})
    fcode, fparams, ffac = strategy_arrays(strat, sc.dimension)
    return fcode, fparams, ffac


#: the centerpoint algorithm the kernel runs in each dimension
KERNEL_ALGORITHM = {2: "exact2d", 3: "exact"}


def _check_supported(sc: Scenario) -> None:
    alg = KERNEL_ALGORITHM.get(sc.dimension)
    if alg is None:
        raise ParameterError(
            "dimension", f"the dynamics kernel supports d = 2, 3; got d = {sc.dimension}"
        )
    if sc.centerpoint != alg:
        raise ParameterError(
            "centerpoint",
            f"the dynamics kernel runs {alg!r} for d = {sc.dimension}; got {sc.centerpoint!r} "
            f'(set "centerpoint": "{alg}" in the scenario)',
        )


def _run_one(sc: Scenario, inputs: RunInputs, record_every: int, run: int):
    T, nb, d, nf = sc.iterations, sc.n_normal, sc.dimension, sc.n_faulty
    fcode, fparams, ffac = _kernel_args(sc)
    if record_every > 0:
        K = (T - 1) // record_every + 1
        rec = (
            np.zeros((K, nb, d)),
            np.zeros((K, nb, d)),
            np.zeros((K, nb, d)),
            np.zeros((K, nb, d)),
            np.zeros((K, nf, nb, d)),
            np.zeros((K, nb), np.int64),
            np.full((K, nb), np.nan),
        )
    else:
        rec = (np.zeros((1, nb, d)),) * 4 + (
            np.zeros((1, nf, nb, d)),
            np.zeros((1, nb), np.int64),
            np.zeros((1, nb)),
        )
    fail_set = np.full((sc.n_agents + 1, d), np.nan)
    early_exit = not sc.allow_violations
    final, status, tf, i_f, n_approx, max_viol = run_kernel(
        np.ascontiguousarray(sc.initial_states),
        inputs.adj,
        inputs.z,
        np.asarray(sc.noisy_dims, dtype=np.int64),
        noise_sd(sc),
        inputs.gamma,
        fcode,
        fparams,
        ffac,
        inputs.fault_u,
        sc.include_self,
        record_every,
        *rec,
        fail_set,
        early_exit,
    )
    if status == 1:
        pts = fail_set[~np.isnan(fail_set[:, 0])]
        err = DegenerateInputError(
            f"run {run}: no representable centerpoint of the guaranteed depth at t={tf}, "
            f"agent {i_f}; point set (hex floats): {[[v.hex() for v in p] for p in pts]}"
        )
        err.point_set = pts
        raise err
    return final, rec, int(n_approx), float(max_viol)


def run(sc: Scenario, seed: int = 0, run_index: int = 0, *, record_every: int = 1) -> Transcript:
    """One run of Algorithm 1 with full (or thinned) transcript. Pure in (scenario, seed, run)."""
    _check_supported(sc)
    inputs = build_run_inputs(sc, seed, run_index)
    check_hypotheses(sc, inputs.adj)
    if record_every < 1:
        raise ParameterError("record_every", f"must be >= 1; got {record_every}")
    final, rec, n_approx, max_viol = _run_one(sc, inputs, record_every, run_index)
    rounds = np.arange(0, sc.iterations, record_every)
    return Transcript(
        rounds, *rec, final=final, adj=inputs.adj, n_approx=n_approx, max_violation=max_viol
    )


def run_batch(sc: Scenario, seed: int, run_indices, *, check: bool = True):
    """Final states x̄(T) of the given runs, shape (R, n̄, d), with per-run rounding-level
    centerpoint counts and violations (R,). Pure in (scenario, seed, run)."""
    _check_supported(sc)
    runs = [int(r) for r in np.atleast_1d(run_indices)]
    shared = None if graph_is_random(sc) else build_graphs(sc)
    if shared is not None and check:
        check_hypotheses(sc, shared)
    out = np.empty((len(runs), sc.n_normal, sc.dimension))
    n_approx = np.zeros(len(runs), dtype=np.int64)
    viol = np.zeros(len(runs))
    for k, r in enumerate(runs):
        inputs = build_run_inputs(sc, seed, r, shared_adj=shared)
        if shared is None and check:
            check_hypotheses(sc, inputs.adj)
        out[k], _, n_approx[k], viol[k] = _run_one(sc, inputs, 0, r)
    return out, n_approx, viol
