"""Lemma 1's linear time-varying form rebuilt from transcripts: weights a_ij(t), M(t), H(t), Ψ.

For every round t and normal agent i of a run, the weights a_ij(t) write the recorded centerpoint
s_i(t) as a convex combination of the noisy states y_j(t) of i's normal in-neighbours
(j ∈ N̄_i^in(t); also i itself when the scenario has ``include_self``, which is outside the paper's
reading). Two constructions, both valid convex weights:

* ``lp``: the LP (cvxpy) maximising the smallest weight τ = min_j a_ij(t) — the choice with every
  a_ij(t) > 0 whenever s_i(t) lies in the relative interior, as the proof needs; τ* is reported.
* ``simplex``: the average of the barycentric coordinates of s_i(t) in every (d+1)-subset of the
  received normal states whose simplex contains it (positive on every point when s_i(t) is
  interior, by Carathéodory along the ray from each point through s_i(t)); fast, used by the
  Monte Carlo steps. Falls back to ``lp`` when no simplex contains s_i(t).

Both are polished by a minimum-norm least-squares correction of [Yᵀ; 1ᵀ] a = [s; 1] (kept only
while the weights stay non-negative), so that Σ_j a_ij y_j reproduces s_i(t) to rounding; the
residual is measured and carried into every tolerance.

Then [M(t)]_ii = 1 − γ_i(t), [M(t)]_ij = γ_i(t) a_ij(t), H(t) = M(t) off the diagonal, v(t) = the
noise η(t), and Ψ_{t,t_s} = M(t−1)⋯M(t_s) (eq. ``eq1``).
"""

from __future__ import annotations

import functools
import itertools
import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import dynamics
from ..claims.base import CONFIRM_BASE, EXPLORE_BASE
from ..claims.sampling import scenario_of
from ..scenario import Scenario

EPS = float(np.finfo(np.float64).eps)


# ------------------------------------------------------------------------------------------
# convex weights
# ------------------------------------------------------------------------------------------


def _normalise(Y: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    c0 = Y.mean(axis=0)
    sc = max(float(np.abs(Y - c0).max()), float(np.abs(s - c0).max()), 1e-300)
    return (Y - c0) / sc, (s - c0) / sc, sc


def _correct(A: np.ndarray, b: np.ndarray, a: np.ndarray) -> np.ndarray:
    for _ in range(3):
        r = b - A @ a
        rn = float(np.abs(r).max())
        if rn == 0.0:
            break
        sup = a > 0
        da = np.zeros(a.size)
        da[sup] = np.linalg.lstsq(A[:, sup], r, rcond=None)[0]
        a2 = a + da
        if a2.min() < 0 or float(np.abs(b - A @ a2).max()) >= rn:
            break
        a = a2
    return a


def polish(Y: np.ndarray, s: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Minimum-norm corrections of [Yᵀ; 1ᵀ] a = [s; 1] on the support of a, each kept only
    while a >= 0 and the residual decreases; weights below 1e-12 ... 1e-5 (relative) are also
    tried as zero (an LP solution carries solver-level dust), the smallest residual wins."""
    m = Y.shape[0]
    A = np.vstack([Y.T, np.ones((1, m))])
    b = np.append(s, 1.0)
    best, best_r = a, float(np.abs(b - A @ a).max())
    for thr in (0.0, 1e-12, 1e-9, 1e-7, 1e-5):
        w = np.where(a > thr * a.max(), a, 0.0)
        w = _correct(A, b, w / w.sum())
        rn = float(np.abs(b - A @ w).max())
        if w.min() >= 0 and rn < best_r:
            best, best_r = w, rn
    return best


def _polish_batch(Yb: np.ndarray, sb: np.ndarray, a: np.ndarray) -> np.ndarray:
    """:func:`polish` for a batch (N, m, d) of sets with all-positive weights (normal
    equations; sets with a singular Gram matrix are left as they are)."""
    N, m, _ = Yb.shape
    A = np.concatenate([np.transpose(Yb, (0, 2, 1)), np.ones((N, 1, m))], axis=1)
    b = np.concatenate([sb, np.ones((N, 1))], axis=1)
    G = A @ np.transpose(A, (0, 2, 1))
    ok = np.abs(np.linalg.det(G)) > 1e-12 * np.abs(G).max(axis=(1, 2)) ** G.shape[1]
    Gs = np.where(ok[:, None, None], G, np.eye(G.shape[1])[None])
    for _ in range(3):
        r = b - np.einsum("nkm,nm->nk", A, a)
        da = np.einsum("nkm,nk->nm", A, np.linalg.solve(Gs, r[..., None])[..., 0])
        a2 = a + da
        r2 = b - np.einsum("nkm,nm->nk", A, a2)
        better = ok & (a2.min(axis=1) >= 0) & (np.abs(r2).max(axis=1) < np.abs(r).max(axis=1))
        if not np.any(better):
            break
        a = np.where(better[:, None], a2, a)
    return a


@functools.lru_cache(maxsize=64)
def _lp_problem(m: int, d: int):
    import cvxpy as cp

    Yp = cp.Parameter((d, m))
    sp = cp.Parameter(d)
    a = cp.Variable(m)
    tau = cp.Variable()
    prob = cp.Problem(cp.Maximize(tau), [Yp @ a == sp, cp.sum(a) == 1, a >= tau, tau <= 1.0 / m])
    return prob, Yp, sp, a, tau


@functools.lru_cache(maxsize=64)
def _qp_problem(m: int, d: int):
    import cvxpy as cp

    Yp = cp.Parameter((d, m))
    sp = cp.Parameter(d)
    a = cp.Variable(m, nonneg=True)
    prob = cp.Problem(cp.Minimize(cp.sum_squares(Yp @ a - sp)), [cp.sum(a) == 1])
    return prob, Yp, sp, a


def lp_weights(Y: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, float, bool]:
    """(a, τ*, feasible): the LP (cvxpy, CLARABEL) max_a min_j a_j s.t. Σ a_j y_j = s, Σ a_j = 1
    (a_j >= τ; τ may be negative), in coordinates centred and scaled to the set; polished.
    τ* < −1e-9 or no solution (s outside conv(Y) beyond that tolerance): the nearest convex
    combination (QP), τ* = −inf, feasible False."""
    import cvxpy as cp

    Y = np.asarray(Y, dtype=np.float64)
    s = np.asarray(s, dtype=np.float64)
    m, d = Y.shape
    Yn, sn, _ = _normalise(Y, s)
    prob, Yp, sp, a, tau = _lp_problem(m, d)
    Yp.value, sp.value = Yn.T, sn
    try:
        prob.solve(solver=cp.CLARABEL)
        ok = prob.status in ("optimal", "optimal_inaccurate") and a.value is not None
        # τ* < 0: no non-negative weights reproduce s (s outside conv(Y) beyond the tolerance)
        ok = ok and float(tau.value) >= -1e-9
    except cp.error.SolverError:
        ok = False
    if ok:
        w = np.clip(np.asarray(a.value, dtype=np.float64), 0.0, None)
        w = w / w.sum()
        return polish(Y, s, w), float(tau.value), True
    q, Yq, sq, aq = _qp_problem(m, d)
    Yq.value, sq.value = Yn.T, sn
    q.solve(solver=cp.CLARABEL)
    w = np.clip(np.asarray(aq.value, dtype=np.float64), 0.0, None)
    w = w / w.sum()
    return polish(Y, s, w), -np.inf, False


@functools.lru_cache(maxsize=256)
def _combos(m: int, k: int) -> np.ndarray:
    return np.array(list(itertools.combinations(range(m), k)), dtype=np.intp).reshape(-1, k)


def simplex_weights(Y: np.ndarray, s: np.ndarray) -> np.ndarray | None:
    """The average of s's barycentric coordinates over every non-degenerate (d+1)-simplex of
    points of Y that contains s (to 1e-12 in coordinates centred and scaled to the set),
    polished; None if no simplex contains s (lower-dimensional hull, or s on/outside the
    boundary up to that tolerance)."""
    return simplex_weights_batch([np.asarray(Y, dtype=np.float64)], [np.asarray(s)])[0]


#: a received set whose normalised singular values fall below this fraction of the largest is
#: treated in its numerical affine span (thin sets: e.g. noise-free coordinates near consensus)
THIN = 1e-8


def simplex_weights_batch(Ys: list[np.ndarray], ss: list[np.ndarray]) -> list[np.ndarray | None]:
    """:func:`simplex_weights` for many sets at once (grouped by size, batched solves). A set
    that is numerically lower-dimensional (singular values < THIN × the largest) is handled in
    its principal r-dimensional span (s projected onto it); the residual of the omitted
    thickness is measured by the caller like any other."""
    out: list[np.ndarray | None] = [None] * len(Ys)
    groups: dict[tuple[int, int], list[tuple[int, np.ndarray, np.ndarray]]] = {}
    for (m, d), ks in _by_shape(Ys).items():
        Yb = np.stack([np.asarray(Ys[k], dtype=np.float64) for k in ks])
        sb = np.stack([np.asarray(ss[k], dtype=np.float64) for k in ks])
        c0 = Yb.mean(axis=1, keepdims=True)
        sc = np.maximum(
            np.maximum(np.abs(Yb - c0).max(axis=(1, 2)), np.abs(sb - c0[:, 0]).max(axis=1)),
            1e-300,
        )
        Yn = (Yb - c0) / sc[:, None, None]
        sn = (sb - c0[:, 0]) / sc[:, None]
        _, S, Vt = np.linalg.svd(Yn, full_matrices=False)
        rank = np.sum(S > THIN * np.maximum(S[:, :1], 1e-300), axis=1)
        for j, k in enumerate(ks):
            r = int(rank[j])
            if r == 0:  # all points equal: any convex weights
                out[k] = np.full(m, 1.0 / m)
                continue
            if r == d:
                groups.setdefault((m, d), []).append((k, Yn[j], sn[j]))
            else:
                V = Vt[j, :r]
                groups.setdefault((m, r), []).append((k, Yn[j] @ V.T, V @ sn[j]))
    for (m, r), items in groups.items():
        if m < r + 1:
            continue
        Yn = np.stack([it[1] for it in items])
        sn = np.stack([it[2] for it in items])
        a, good = _barycentric_average(Yn, sn)
        idx = [it[0] for it in items]
        sel = np.flatnonzero(good)
        if sel.size:
            Yo = np.stack([np.asarray(Ys[idx[j]], dtype=np.float64) for j in sel])
            so = np.stack([np.asarray(ss[idx[j]], dtype=np.float64) for j in sel])
            a[sel] = _polish_batch(Yo, so, a[sel])
        for j in sel:
            out[idx[j]] = a[j]
    return out


def _by_shape(Ys: list[np.ndarray]) -> dict[tuple[int, int], list[int]]:
    groups: dict[tuple[int, int], list[int]] = {}
    for k, Y in enumerate(Ys):
        groups.setdefault(tuple(np.shape(Y)), []).append(k)
    return groups


def _barycentric_average(Yn: np.ndarray, sn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(weights (N, m), found (N,)): averages of the barycentric coordinates of sn over every
    non-degenerate (r+1)-simplex of Yn (N, m, r) containing it (to 1e-12)."""
    N, m, r = Yn.shape
    idx = _combos(m, r + 1)
    K = idx.shape[0]
    P = Yn[:, idx]  # (N, K, r+1, r)
    B = np.concatenate([np.transpose(P, (0, 1, 3, 2)), np.ones((N, K, 1, r + 1))], axis=2)
    keep = np.abs(np.linalg.det(B)) > 1e-10
    Bs = np.where(keep[..., None, None], B, np.eye(r + 1))
    rhs = np.concatenate([sn, np.ones((N, 1))], axis=1)
    lam = np.linalg.solve(Bs, np.broadcast_to(rhs[:, None, :, None], (N, K, r + 1, 1)))[..., 0]
    inside = keep & (lam.min(axis=2) >= -1e-12)
    w = np.where(inside[..., None], np.clip(lam, 0.0, None), 0.0)
    a = np.zeros((N, m))
    for p in range(r + 1):
        np.add.at(a, (slice(None), idx[:, p]), w[:, :, p])
    tot = a.sum(axis=1)
    good = inside.any(axis=1) & (tot > 0)
    a[good] /= tot[good, None]
    return a, good


# ------------------------------------------------------------------------------------------
# transcripts and the decomposition
# ------------------------------------------------------------------------------------------


def _blob(case: dict[str, Any]) -> str:
    return json.dumps(case["scenario"], sort_keys=True)


def run_index(case: dict[str, Any], phase: str, k: int) -> tuple[int, int]:
    """(seed, run index) of the k-th run of a phase: ``explore`` runs EXPLORE_BASE + k of
    ``seed``; ``confirm`` (and the per-transcript steps) runs CONFIRM_BASE + k of
    ``confirm_seed``."""
    if phase == "explore":
        return int(case["seed"]), EXPLORE_BASE + k
    if phase == "confirm":
        return int(case["confirm_seed"]), CONFIRM_BASE + k
    raise ValueError(phase)  # pragma: no cover - internal


@functools.lru_cache(maxsize=256)
def _transcript(blob: str, seed: int, run: int):
    sc = scenario_of({"scenario": json.loads(blob)})
    tr = dynamics.run(sc, seed, run, record_every=1)
    gamma = dynamics.build_run_inputs(sc, seed, run).gamma
    return tr, gamma


def transcript(case: dict[str, Any], phase: str, k: int):
    """(Transcript, γ (T, n̄)) of the k-th run of the phase (cached)."""
    seed, run = run_index(case, phase, k)
    return _transcript(_blob(case), seed, run)


@dataclass
class Decomposition:
    """Lemma 1's form of one run. M, H: (T, n̄, n̄); v = η: (T, n̄, d); X: x̄(0..T) (T+1, n̄, d);
    gamma: (T, n̄); tau: per (t, i) the LP optimum τ* (``lp``) or the smallest weight
    (``simplex``); resid: ‖s_i(t) − Σ_j a_ij y_j‖_∞ + |1 − Σ_j a_ij| scale; rounding: (t, i) where
    the kernel accepted a rounding-level centerpoint (README F2); m: received normal states;
    scale: per t the largest |coordinate| of x, y, s; outside: (t, i) where the LP found s_i(t)
    outside conv(y_j) beyond its tolerance."""

    M: np.ndarray
    H: np.ndarray
    v: np.ndarray
    X: np.ndarray
    gamma: np.ndarray
    tau: np.ndarray
    resid: np.ndarray
    rounding: np.ndarray
    m: np.ndarray
    scale: np.ndarray
    outside: np.ndarray
    include_self: bool


def received_normal(sc: Scenario, adj: np.ndarray, t: int, i: int) -> np.ndarray:
    """Normal senders whose y_j(t) agent i's centerpoint uses (ascending; i itself with
    ``include_self``)."""
    nb = sc.n_normal
    mask = adj[t, i, :nb].copy()
    if sc.include_self:
        mask[i] = True
    return np.flatnonzero(mask)


def decompose(sc: Scenario, tr, gamma: np.ndarray, method: str = "simplex") -> Decomposition:
    """Weights for every (t, i), then M(t), H(t), v(t) (module docstring)."""
    T, nb, d = tr.X.shape
    M = np.zeros((T, nb, nb))
    H = np.zeros((T, nb, nb))
    tau = np.zeros((T, nb))
    resid = np.zeros((T, nb))
    msize = np.zeros((T, nb), dtype=np.int64)
    outside = np.zeros((T, nb), dtype=bool)
    scale = np.maximum.reduce([np.abs(a).max(axis=(1, 2)) for a in (tr.X, tr.Y, tr.S)])
    scale = np.maximum(scale, 1e-300)
    keys, Ys, ss, nbrs_of = [], [], [], {}
    for t in range(T):
        for i in range(nb):
            nbrs = received_normal(sc, tr.adj, t, i)
            msize[t, i] = nbrs.size
            nbrs_of[t, i] = nbrs
            if nbrs.size == 0:  # outside the hypotheses: the kernel keeps the state
                M[t, i, i] = 1.0
                tau[t, i] = -np.inf
                outside[t, i] = True
                continue
            keys.append((t, i))
            Ys.append(tr.Y[t, nbrs])
            ss.append(tr.S[t, i])
    ws = simplex_weights_batch(Ys, ss) if method == "simplex" else [None] * len(keys)
    for (t, i), Y, s, a in zip(keys, Ys, ss, ws):
        if a is None:
            a, tstar, feasible = lp_weights(Y, s)
            outside[t, i] = not feasible
            tau[t, i] = tstar if method == "lp" else float(a.min())
        else:
            tau[t, i] = float(a.min())
        resid[t, i] = float(np.abs(s - a @ Y).max()) + abs(1.0 - float(a.sum())) * scale[t]
        g = gamma[t, i]
        row = np.zeros(nb)
        row[nbrs_of[t, i]] = g * a
        H[t, i] = row
        M[t, i] = row
        M[t, i, i] += 1.0 - g
        if not sc.include_self:
            H[t, i, i] = 0.0
    X = np.concatenate([tr.X, tr.final[None]], axis=0)
    return Decomposition(
        M=M,
        H=H,
        v=np.array(tr.N),
        X=X,
        gamma=np.array(gamma),
        tau=tau,
        resid=resid,
        rounding=~np.isnan(tr.violation),
        m=msize,
        scale=scale,
        outside=outside,
        include_self=bool(sc.include_self),
    )


@functools.lru_cache(maxsize=512)
def _decomposition(blob: str, seed: int, run: int, method: str) -> Decomposition:
    sc = scenario_of({"scenario": json.loads(blob)})
    tr, gamma = _transcript(blob, seed, run)
    return decompose(sc, tr, gamma, method)


def decomposition(case: dict[str, Any], phase: str, k: int, method: str) -> Decomposition:
    seed, run = run_index(case, phase, k)
    return _decomposition(_blob(case), seed, run, method)


# ------------------------------------------------------------------------------------------
# backward products
# ------------------------------------------------------------------------------------------


def backward_products(M: np.ndarray, t: int) -> np.ndarray:
    """Ψ_{t,q} for q = 0..t (shape (t+1, n̄, n̄)); Ψ_{t,t} = I, Ψ_{t,q} = Ψ_{t,q+1} M(q)."""
    nb = M.shape[1]
    out = np.empty((t + 1, nb, nb))
    out[t] = np.eye(nb)
    for q in range(t - 1, -1, -1):
        out[q] = out[q + 1] @ M[q]
    return out


def ergodicity_coefficient(P: np.ndarray) -> float:
    """τ(P) = ½ max_{i,j} Σ_k |P_ik − P_jk| (Dobrushin); 0 iff all rows agree."""
    diff = np.abs(P[:, None, :] - P[None, :, :]).sum(axis=-1)
    return 0.5 * float(diff.max())


def noise_term(dec: Decomposition, t: int) -> np.ndarray:
    """Σ_{q<t} Ψ_{t,q+1} H(q) v(q) (n̄, d), by the recursion u(q+1) = M(q) u(q) + H(q) v(q)."""
    u = np.zeros(dec.v.shape[1:])
    for q in range(t):
        u = dec.M[q] @ u + dec.H[q] @ dec.v[q]
    return u


def sigma2(sc: Scenario, T: int) -> np.ndarray:
    """var([v]_jk(q)) = λ²υ^{2q} for q = 0..T−1 (the kernel's σ(q)², from ``noise_sd``)."""
    sd = dynamics.noise_sd(sc.replace(iterations=T))
    return sd * sd


def noisy_mask(sc: Scenario) -> np.ndarray:
    mask = np.zeros(sc.dimension, dtype=bool)
    mask[list(sc.noisy_dims)] = True
    return mask
