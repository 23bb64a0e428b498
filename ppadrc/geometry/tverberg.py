"""Iterated Tverberg points with a checkable proof (Miller & Sheehy).

G. L. Miller and D. R. Sheehy, "Approximate centerpoints with proofs", Proc. 25th ACM SoCG (2009)
153-158; Comput. Geom. Theory Appl. 43(8) (2010) 647-654. A deterministic derandomization of the
iterated Radon algorithm of Clarkson et al.: it returns a point together with a Tverberg partition
proving its depth, depth >= n/(2(d+1)^2).

Algorithm (bucketed iterated Radon with Carathéodory pruning). Every item is a point q with a proof:
2^i pairwise disjoint groups of input indices (each of at most d+1 points) whose convex hulls all
contain q. Bucket 0 holds the input points (one singleton group each). While some bucket i has
d+2 items, take d+2 of them (the highest such i first), compute their Radon point r with partition
(A, B); for each j the union of the j-th groups of the items of A has r in its hull, and likewise
for B, giving 2^(i+1) disjoint groups for r. Each group is pruned to at most d+1 points by
Carathéodory's theorem (padded back to d+1 affinely independent points when possible); pruned
points return to bucket 0 as fresh items. The new item goes to bucket i+1.

Guarantee. At termination every bucket holds at most d+1 items and every input index belongs to the
proof of exactly one item; an item of bucket i >= 1 uses at most (d+1) 2^i input points. With z the
highest non-empty bucket, n <= (d+1) + (d+1)^2 (2^(z+1) - 2), so the top item has depth
>= 2^z >= 1 + (n - d - 1)/(2 (d+1)^2) > n/(2(d+1)^2). The declared guarantee g(n, d) is the least
power of two 2^z with (d+1) + (d+1)^2 (2^(z+1) - 2) >= n (g = 1 for n <= d+1); it is at least the
published n/(2(d+1)^2). Deterministic.

The proof is verified in exact rational arithmetic on the float values before a point is returned:
the final point is polished by a linear program (maximize the least barycentric weight over all
groups) and each group is checked with exact convex weights; only exactly verified groups are
reported, and a point whose verified depth would fall below g(n, d) is never returned
(DegenerateInputError instead). Points on an exact lower-dimensional flat are processed in flat
coordinates and placed exactly on the flat; collinear input gets the median data point with its
1-D Tverberg partition (pairs straddling it).

Tiny inputs (d+2 <= n <= about 2d+1). With too few spare points the groups cannot all be made
full-dimensional, the hulls then meet only in a lower-dimensional set, and no float point lies in
it. There the proof falls back to an exact Tukey-depth computation (rational arithmetic) of a
candidate point (the Chebyshev center of the depth-g region, the Radon points, data points);
the certificate then says ``proof = "exact-depth"``. For n = d+2 points in general position the
depth-2 region is the single Radon point; unless that point is a data point or exactly
representable, no float point has depth 2 and DegenerateInputError is raised.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.optimize
import scipy.sparse

from .._validate import as_points
from ..errors import DegenerateInputError, ParameterError
from .radon import (
    Structure,
    analyze_structure,
    collinear_median,
    exact_hull_weights,
    radon_points_batch,
    snap_to_flat,
)
from .registry import CenterpointAlgorithm, register

__all__ = ["iterated_tverberg", "tverberg_guarantee", "tverberg_point", "verify_certificate"]

DEFAULT_MAX_N = 2000


def tverberg_guarantee(n: int, d: int) -> int:
    """Least power of two 2^z with (d+1) + (d+1)^2 (2^(z+1) - 2) >= n (1 if n <= d+1)."""
    if n < 1 or d < 1:
        raise ParameterError("points", f"need n >= 1 and d >= 1; got n={n}, d={d}")
    z = 0
    while (d + 1) + (d + 1) ** 2 * (2 ** (z + 1) - 2) < n:
        z += 1
    return 2**z


@dataclass
class _Level:
    """All items of one bucket i: points (N, k), group indices (N, 2^i, k+1) (-1 = empty slot)
    and convex weights (N, 2^i, k+1)."""

    pts: np.ndarray
    idx: np.ndarray
    w: np.ndarray

    def __len__(self) -> int:
        return self.pts.shape[0]


@dataclass
class _Item:
    point: np.ndarray
    groups: list[np.ndarray]
    weights: list[np.ndarray]


def _carath_batch(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Batched Carathéodory pruning.

    x: (B, M, k) slot coordinates, w: (B, M) convex weights (0 = empty slot). Returns new weights
    whose support (w > 0) is affinely independent (so at most k+1 slots) and expresses the same
    point w @ x up to rounding.
    """
    b, m_all, k = x.shape
    act0 = w > 0
    order = np.argsort(~act0, axis=1, kind="stable")
    m = int(act0.sum(axis=1).max())
    order = order[:, :m]
    xs = np.take_along_axis(x, order[:, :, None], axis=1)
    ws = np.take_along_axis(w, order, axis=1).copy()
    ws /= ws.sum(axis=1, keepdims=True)
    eye = np.eye(m)
    todo = np.arange(b)
    for _ in range(m + 1):
        if todo.size == 0:
            break
        wt = ws[todo]
        xt = xs[todo]
        act = wt > 0
        cnt = act.sum(axis=1)
        cen = np.einsum("bm,bmk->bk", wt, xt)
        xc = (xt - cen[:, None, :]) * act[:, :, None]
        sc = np.abs(xc).max(axis=(1, 2))
        sc = np.where(sc > 0, sc, 1.0)
        a = np.concatenate(
            [
                np.swapaxes(xc / sc[:, None, None], 1, 2),
                act[:, None, :].astype(np.float64),
                eye[None, :, :] * (~act)[:, None, :],
            ],
            axis=1,
        )
        _, sv, vh = np.linalg.svd(a, full_matrices=False)  # U is not used
        need = (sv[:, -1] <= 1e-11 * sv[:, 0]) & (cnt > 1)
        todo = todo[need]
        if todo.size == 0:
            break
        mu = vh[need, -1, :] * act[need]
        wt = wt[need]
        flip = mu.max(axis=1) <= 0
        mu[flip] *= -1.0
        posm = mu > 1e-14 * np.abs(mu).max(axis=1, keepdims=True)
        ratio = np.where(posm, wt / np.where(posm, mu, 1.0), np.inf)
        j = np.argmin(ratio, axis=1)
        rr = np.arange(todo.size)
        alpha = ratio[rr, j]
        wn = wt - alpha[:, None] * mu
        wn[rr, j] = 0.0
        wn[wn <= 1e-300] = 0.0
        wn /= wn.sum(axis=1, keepdims=True)
        ws[todo] = wn
    out = np.zeros_like(w)
    np.put_along_axis(out, order, ws, axis=1)
    return out


def _process(y: np.ndarray, lvl: _Level, take: int, k: int) -> tuple[_Level, np.ndarray]:
    """Radon-combine the first take*(k+2) items of a bucket. Returns (new items, released)."""
    t = take
    sel = slice(0, t * (k + 2))
    ngr = lvl.idx.shape[1]
    slots = lvl.idx.shape[2]
    pts = lvl.pts[sel].reshape(t, k + 2, k)
    r, lam = radon_points_batch(pts)
    la = lam.clip(min=0.0)
    lb = (-lam).clip(min=0.0)
    if np.any(lb.sum(axis=1) <= 0):
        raise DegenerateInputError("tverberg: Radon step produced a one-sided dependence")
    la /= la.sum(axis=1, keepdims=True)
    lb /= lb.sum(axis=1, keepdims=True)
    idx = lvl.idx[sel].reshape(t, k + 2, ngr, slots)
    wt = lvl.w[sel].reshape(t, k + 2, ngr, slots)
    m = (k + 2) * slots
    gidx = np.swapaxes(idx, 1, 2).reshape(t, ngr, m)
    out_idx, out_w = [], []
    for side in (la, lb):
        ws = side[:, :, None, None] * wt
        out_w.append(np.swapaxes(ws, 1, 2).reshape(t, ngr, m))
        out_idx.append(gidx)
    gi = np.concatenate(out_idx, axis=1).reshape(t * 2 * ngr, m)
    gw = np.concatenate(out_w, axis=1).reshape(t * 2 * ngr, m)
    gw = np.where(gi >= 0, gw, 0.0)
    xs = y[np.where(gi >= 0, gi, 0)]
    nw = _carath_batch(xs, gw)
    act = nw > 0
    if np.any(act.sum(axis=1) > k + 1):
        raise DegenerateInputError("tverberg: Carathéodory pruning failed to reach k+1 points")
    order = np.argsort(~act, axis=1, kind="stable")[:, : k + 1]
    ki = np.take_along_axis(np.where(act, gi, -1), order, axis=1)
    kw = np.take_along_axis(np.where(act, nw, 0.0), order, axis=1)
    new = _Level(pts=r, idx=ki.reshape(t, 2 * ngr, k + 1), w=kw.reshape(t, 2 * ngr, k + 1))
    used = idx[idx >= 0]
    kept = ki[ki >= 0]
    released = np.setdiff1d(used, kept)
    return new, released


def _singletons(y: np.ndarray, ids: np.ndarray, k: int) -> _Level:
    ids = np.asarray(ids, dtype=np.int64)
    idx = np.full((ids.size, 1, k + 1), -1, dtype=np.int64)
    idx[:, 0, 0] = ids
    w = np.zeros((ids.size, 1, k + 1))
    w[:, 0, 0] = 1.0
    return _Level(pts=y[ids], idx=idx, w=w)


def _concat(a: _Level, b: _Level) -> _Level:
    return _Level(
        pts=np.concatenate([a.pts, b.pts]),
        idx=np.concatenate([a.idx, b.idx]),
        w=np.concatenate([a.w, b.w]),
    )


def _rest(lvl: _Level, start: int) -> _Level:
    return _Level(pts=lvl.pts[start:], idx=lvl.idx[start:], w=lvl.w[start:])


def iterated_tverberg(y: np.ndarray) -> tuple[list[_Level], int]:
    """Run the bucketed iterated-Tverberg process on the rows of y (n, k).

    Buckets are processed in batches (all disjoint (k+2)-tuples of a bucket at once, highest
    bucket first); the termination bound does not depend on the order. Returns (buckets, steps).
    """
    n, k = y.shape
    buckets: list[_Level] = [_singletons(y, np.arange(n), k)]
    steps = 0
    while True:
        lvl = next((i for i in range(len(buckets) - 1, -1, -1) if len(buckets[i]) >= k + 2), None)
        if lvl is None:
            break
        b = buckets[lvl]
        t = len(b) // (k + 2)
        new, released = _process(y, b, t, k)
        steps += t
        buckets[lvl] = _rest(b, t * (k + 2))
        if len(buckets) == lvl + 1:
            buckets.append(new)
        else:
            buckets[lvl + 1] = _concat(buckets[lvl + 1], new)
        if released.size:
            buckets[0] = _concat(buckets[0], _singletons(y, released, k))
    return buckets, steps


def _item(lvl: _Level, i: int) -> _Item:
    groups, weights = [], []
    for gi, gw in zip(lvl.idx[i], lvl.w[i]):
        ok = gi >= 0
        groups.append(gi[ok])
        weights.append(gw[ok])
    return _Item(lvl.pts[i], groups, weights)


def _affine_rank(pts: np.ndarray) -> int:
    if pts.shape[0] == 0:
        return -1
    c = pts.mean(axis=0)
    s = np.abs(pts - c).max()
    if s == 0:
        return 0
    sv = np.linalg.svd((pts - c) / s, compute_uv=False)
    return int(np.sum(sv > 1e-10 * sv[0]))


def _pad_groups(y: np.ndarray, item: _Item, k: int) -> list[np.ndarray]:
    """Pad lower-dimensional groups with unused points (keeps groups disjoint) so that the common
    intersection can have interior; hulls only grow, so the point stays in all of them."""
    n = y.shape[0]
    used = np.zeros(n, dtype=bool)
    for g in item.groups:
        used[g] = True
    free = list(np.nonzero(~used)[0][np.argsort(((y[~used] - item.point) ** 2).sum(axis=1))])
    out = []
    for g in item.groups:
        g = list(int(i) for i in g)
        rank = _affine_rank(y[g])
        if rank < k and free:
            for f in list(free):
                if rank >= k:
                    break
                r2 = _affine_rank(y[g + [f]])
                if r2 > rank:
                    g.append(int(f))
                    free.remove(f)
                    rank = r2
        out.append(np.asarray(g, dtype=np.int64))
    return out


def _polish(y: np.ndarray, groups: list[np.ndarray]) -> tuple[np.ndarray | None, float | None]:
    """Point of the common intersection maximizing the least barycentric weight (LP)."""
    k = y.shape[1]
    c = y.mean(axis=0)
    s = float(np.abs(y - c).max()) or 1.0
    z = (y - c) / s
    sizes = [len(g) for g in groups]
    nmu = int(sum(sizes))
    nvar = k + 1 + nmu
    rows, cols, vals = [], [], []
    beq = []
    r = 0
    off = k + 1
    for g, m in zip(groups, sizes):
        zg = z[g]
        for a in range(k):
            for t in range(m):
                rows.append(r)
                cols.append(off + t)
                vals.append(zg[t, a])
            rows.append(r)
            cols.append(k)
            vals.append(zg[:, a].sum())
            rows.append(r)
            cols.append(a)
            vals.append(-1.0)
            beq.append(0.0)
            r += 1
        for t in range(m):
            rows.append(r)
            cols.append(off + t)
            vals.append(1.0)
        rows.append(r)
        cols.append(k)
        vals.append(float(m))
        beq.append(1.0)
        r += 1
        off += m
    a_eq = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(r, nvar))
    cost = np.zeros(nvar)
    cost[k] = -1.0
    bounds = [(None, None)] * k + [(-1.0, 1.0)] + [(0.0, None)] * nmu
    try:
        res = scipy.optimize.linprog(
            cost, A_eq=a_eq, b_eq=np.asarray(beq), bounds=bounds, method="highs"
        )
    except ValueError:
        return None, None
    if res.status != 0 or res.x is None:
        return None, None
    return c + s * res.x[:k], float(res.x[k])


def _verify_groups(p: np.ndarray, x: np.ndarray, groups: list[np.ndarray]):
    """Exact verification: (verified groups, their exact weights as floats)."""
    ok_groups, ok_weights = [], []
    for g in groups:
        lam = exact_hull_weights(p[g], x)
        if lam is not None:
            keep = [i for i, v in enumerate(lam) if v > 0] or [0]
            ok_groups.append([int(g[i]) for i in keep])
            ok_weights.append([float(lam[i]) for i in keep])
    return ok_groups, ok_weights


def _certify_item(
    p: np.ndarray, y: np.ndarray, item: _Item, st: Structure, need: int
) -> tuple[np.ndarray, list, list, dict[str, Any]] | None:
    k = y.shape[1]
    groups = _pad_groups(y, item, k)
    polished, margin = _polish(y, groups)
    cands_y = [v for v in (polished, item.point) if v is not None]
    for cy in cands_y:
        if st.kind == "flat":
            assert st.flat is not None
            xs = [c for c in snap_to_flat(st.lift(cy), st.flat, p) if st.flat.contains(c)]
        else:
            xs = [np.asarray(cy, dtype=np.float64)]
        for x in xs:
            og, ow = _verify_groups(p, x, groups)
            if len(og) >= need:
                info = {
                    "lp_margin": margin,
                    "polished": cy is polished,
                    "unverified_groups": len(groups) - len(og),
                }
                return x, og, ow, info
    return None


# --------------------------------------------------------------------------------------------
# Small-n fallback: exact Tukey depth of a candidate point
# --------------------------------------------------------------------------------------------

_FALLBACK_MAX_SUBSETS = 20000


def _to_ints(rows: list[np.ndarray]) -> list[list[int]]:
    """Scale float vectors by one common power of two so that all entries become integers."""
    fr = [[Fraction(float(v)) for v in r] for r in rows]
    den = max((f.denominator for r in fr for f in r), default=1)
    return [[f.numerator * (den // f.denominator) for f in r] for r in fr]


def _det(m: list[list[int]]) -> int:
    """Exact determinant (Bareiss fraction-free elimination)."""
    a = [list(r) for r in m]
    n = len(a)
    if n == 0:
        return 1
    sign, prev = 1, 1
    for k in range(n - 1):
        if a[k][k] == 0:
            sw = next((i for i in range(k + 1, n) if a[i][k] != 0), None)
            if sw is None:
                return 0
            a[k], a[sw] = a[sw], a[k]
            sign = -sign
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) // prev
        prev = a[k][k]
    return sign * a[n - 1][n - 1]


def _cross(vs: list[list[int]]) -> list[int]:
    """Generalized cross product of dim-1 integer vectors in dimension dim."""
    dim = len(vs[0])
    return [(-1) ** i * _det([v[:i] + v[i + 1 :] for v in vs]) for i in range(dim)]


def _span_coords(vs: list[list[int]]) -> list[int]:
    """Coordinates J such that projecting onto J is injective on span(vs)."""
    rows: list[list[Fraction]] = []
    piv: list[int] = []
    for v in vs:
        f = [Fraction(a) for a in v]
        for r, p in zip(rows, piv):
            if f[p]:
                c = f[p]
                f = [a - c * b for a, b in zip(f, r)]
        nz = next((j for j, a in enumerate(f) if a != 0), None)
        if nz is None:
            continue
        c = f[nz]
        f = [a / c for a in f]
        rows = [[a - r[nz] * b for a, b in zip(r, f)] if r[nz] else r for r in rows] + [f]
        piv.append(nz)
    return sorted(piv)


def _min_open(vs: list[list[int]]) -> int:
    """min over generic directions u of #{v : u.v > 0} (exact; vs nonzero integer vectors)."""
    if not vs:
        return 0
    dim = len(vs[0])
    jj = _span_coords(vs)
    if len(jj) < dim:
        vs = [[v[j] for j in jj] for v in vs]
        dim = len(jj)
    if dim == 1:
        pos = sum(1 for v in vs if v[0] > 0)
        return min(pos, len(vs) - pos)
    best = len(vs)
    for sub in itertools.combinations(range(len(vs)), dim - 1):
        u = _cross([vs[i] for i in sub])
        if not any(u):
            continue
        dots = [sum(a * b for a, b in zip(u, v)) for v in vs]
        pos = sum(1 for t in dots if t > 0)
        neg = sum(1 for t in dots if t < 0)
        if min(pos, neg) >= best:
            continue
        j = next(i for i, a in enumerate(u) if a != 0)
        z = [v[:j] + v[j + 1 :] for v, t in zip(vs, dots) if t == 0]
        mz = _min_open(z)
        best = min(best, pos + mz, neg + mz)
    return best


def exact_depth(points, x) -> int:
    """Exact Tukey depth (closed halfspaces) of the float point x, in rational arithmetic.

    Exponential in d (O(n^d) work): meant for small n. Used as the proof when no Tverberg
    partition with an exactly representable common point exists (tiny inputs).
    """
    p = as_points(points)
    xv = np.asarray(x, dtype=np.float64).reshape(p.shape[1])
    ints = _to_ints([xv] + list(p))
    q, rest = ints[0], ints[1:]
    vs = [[a - b for a, b in zip(r, q)] for r in rest]
    zero = sum(1 for v in vs if not any(v))
    return zero + _min_open([v for v in vs if any(v)])


def _depth_region_center(p: np.ndarray, g: int) -> np.ndarray | None:
    """Chebyshev center of {x : no hyperplane through d data points has an open side holding
    <= g-1 points and x} (the depth-g region in general position), or None."""
    n, d = p.shape
    c = p.mean(axis=0)
    s = float(np.abs(p - c).max()) or 1.0
    z = (p - c) / s
    rows, rhs = [], []
    for sub in itertools.combinations(range(n), d):
        q = z[list(sub)]
        a_mat = np.hstack([q, np.ones((d, 1))])
        _, sv, vh = np.linalg.svd(a_mat)
        if sv[-1] < 1e-12 * sv[0]:
            continue
        nv = vh[-1]
        a, b = nv[:d], -nv[d]
        na = np.linalg.norm(a)
        if na < 1e-12:
            continue
        a, b = a / na, b / na
        side = z @ a - b
        tol = 1e-12
        up = int(np.sum(side > tol))
        lo = int(np.sum(side < -tol))
        if up <= g - 1:
            rows.append(a)
            rhs.append(b)
        if lo <= g - 1:
            rows.append(-a)
            rhs.append(-b)
    if not rows:
        return c.copy()
    a_ub = np.hstack([np.asarray(rows), np.ones((len(rows), 1))])
    cost = np.zeros(d + 1)
    cost[-1] = -1.0
    res = scipy.optimize.linprog(
        cost,
        A_ub=a_ub,
        b_ub=np.asarray(rhs),
        bounds=[(None, None)] * d + [(None, 1.0)],
        method="highs",
    )
    if res.status != 0 or res.x is None or res.x[-1] <= 0:
        return None
    return c + s * res.x[:d]


def _small_fallback(p: np.ndarray, g: int, extra: list[np.ndarray]):
    n, d = p.shape
    if math.comb(n, d) > _FALLBACK_MAX_SUBSETS:
        return None
    cands = []
    ctr = _depth_region_center(p, g)
    if ctr is not None:
        cands.append(ctr)
    cands.extend(extra)
    cands.append(p.mean(axis=0))
    cands.extend(p)
    for x in cands:
        x = np.asarray(x, dtype=np.float64)
        dep = exact_depth(p, x)
        if dep >= g:
            return x, dep
    return None


def _compute(points: np.ndarray, rng: np.random.Generator | None = None):
    p = as_points(points)
    n, d = p.shape
    g = tverberg_guarantee(n, d)
    st = analyze_structure(p)
    cert: dict[str, Any] = {"guarantee": g, "structure": st.kind, "dim": d}
    if st.kind == "flat" and st.dim <= 1:
        mid, before, same, after = collinear_median(p)
        groups = [[int(i)] for i in same]
        weights = [[1.0] for _ in same]
        pairs = min(before.size, after.size)
        # Pair the nearest points on each side; any straddling pair works.
        bsorted = before[np.argsort(((p[before] - p[mid]) ** 2).sum(axis=1), kind="stable")]
        asorted = after[np.argsort(((p[after] - p[mid]) ** 2).sum(axis=1), kind="stable")]
        x = p[mid].copy()
        for a, b in zip(bsorted[:pairs], asorted[:pairs]):
            lam = exact_hull_weights(p[[a, b]], x)
            if lam is None:
                continue
            groups.append([int(a), int(b)])
            weights.append([float(v) for v in lam])
        cert.update(
            method="collinear-median" if st.dim == 1 else "all-equal", median_index=int(mid)
        )
        return _finish(x, groups, weights, g, cert, n, d)
    y = st.reduce(p) if st.kind == "flat" else p
    buckets, steps = iterated_tverberg(y)
    cert["radon_steps"] = steps
    cert["levels"] = len(buckets) - 1
    if st.kind == "flat":
        cert["flat_dim"] = st.dim
    for lvl in range(len(buckets) - 1, 0, -1):
        if 2**lvl < g:
            break
        for i in range(len(buckets[lvl])):
            got = _certify_item(p, y, _item(buckets[lvl], i), st, g)
            if got is not None:
                x, og, ow, info = got
                cert.update(method="iterated-tverberg", level=lvl, **info)
                return _finish(x, og, ow, g, cert, n, d)
    if g == 1:
        i = int(np.argmin(((p - p.mean(axis=0)) ** 2).sum(axis=1)))
        cert.update(method="data-point")
        return _finish(p[i].copy(), [[i]], [[1.0]], g, cert, n, d)
    # Tiny inputs: no Tverberg partition with a float common point; prove depth directly.
    extra = [
        buckets[lvl].pts[i]
        for lvl in range(len(buckets) - 1, 0, -1)
        for i in range(len(buckets[lvl]))
    ]
    if st.kind == "flat":
        got = _small_fallback(y, g, extra)
        if got is not None:
            assert st.flat is not None
            for x in snap_to_flat(st.lift(got[0]), st.flat, p):
                if st.flat.contains(x):
                    dep = exact_depth(p, x)
                    if dep >= g:
                        got = (x, dep)
                        break
            else:
                got = None
    else:
        got = _small_fallback(p, g, extra)
    if got is not None:
        x, dep = got
        cert.update(method="exact-depth-fallback", proof="exact-depth")
        return _finish(np.asarray(x, dtype=np.float64), [], [], g, cert, n, d, proven=dep)
    raise DegenerateInputError(
        f"tverberg: could not verify (in exact arithmetic) a Tverberg partition of {g} groups for "
        f"the computed point ({n} points in R^{d}, structure {st.kind!r}, numerical rank "
        f"{st.numeric_rank}); the input is too degenerate for a floating-point certificate."
    )


def _finish(x, groups, weights, g, cert, n, d, proven=None):
    proven = len(groups) if proven is None else int(proven)
    if proven < g:
        raise DegenerateInputError(
            f"tverberg: only {proven} exactly verified groups, below the guarantee {g}"
        )
    cert.setdefault("proof", "tverberg-partition")
    cert.update(
        point=[float(v) for v in x],
        groups=groups,
        weights=weights,
        proven_depth=proven,
        exact_verified=True,
        n=n,
    )
    return np.asarray(x, dtype=np.float64), cert


def tverberg_point(points) -> tuple[np.ndarray, dict[str, Any]]:
    """Approximate centerpoint with its Tverberg-partition proof (see the module docstring)."""
    return _compute(points)


def verify_certificate(
    points, point, certificate: dict[str, Any], *, exact: bool = True, rtol: float = 1e-9
) -> int:
    """Check a 'tverberg' certificate and return the depth it proves (raises ValueError if bad).

    Checks: groups are disjoint sets of valid input indices; each group's weights are >= 0, sum to
    1 and reproduce the point (relative tolerance rtol); with exact=True, additionally recomputes
    exact rational convex weights for each group. A point lying in the convex hulls of r disjoint
    groups has Tukey depth >= r.
    """
    p = as_points(points)
    x = np.asarray(point, dtype=np.float64).reshape(p.shape[1])
    if certificate.get("proof") == "exact-depth":
        dep = exact_depth(p, x)
        if dep < int(certificate["proven_depth"]):
            raise ValueError(
                f"certificate: exact depth {dep} < claimed {certificate['proven_depth']}"
            )
        return int(certificate["proven_depth"])
    groups = certificate["groups"]
    weights = certificate["weights"]
    if len(groups) != len(weights):
        raise ValueError("certificate: groups and weights differ in length")
    seen: set[int] = set()
    scale = max(float(np.abs(p).max()), float(np.abs(x).max()), 1e-300)
    for gi, (grp, w) in enumerate(zip(groups, weights)):
        grp = [int(i) for i in grp]
        if not grp or any(i < 0 or i >= p.shape[0] for i in grp):
            raise ValueError(f"certificate: group {gi} has invalid indices {grp}")
        if seen.intersection(grp) or len(set(grp)) != len(grp):
            raise ValueError(f"certificate: group {gi} is not disjoint from the others")
        seen.update(grp)
        w = np.asarray(w, dtype=np.float64)
        if w.shape != (len(grp),) or np.any(w < 0) or abs(w.sum() - 1.0) > rtol * len(grp):
            raise ValueError(f"certificate: group {gi} weights are not convex weights")
        res = float(np.abs(w @ p[grp] - x).max())
        if res > rtol * scale:
            raise ValueError(f"certificate: group {gi} weights miss the point by {res:g}")
        if exact and exact_hull_weights(p[grp], x) is None:
            raise ValueError(f"certificate: point is not exactly in the hull of group {gi}")
    if int(certificate.get("proven_depth", len(groups))) != len(groups):
        raise ValueError("certificate: proven_depth differs from the number of groups")
    return len(groups)


def _guarantee_text() -> str:
    return (
        "depth >= g(n,d) deterministically, g = least power of two 2^z with "
        "(d+1) + (d+1)^2 (2^(z+1) - 2) >= n (1 if n <= d+1); g >= 1 + (n-d-1)/(2(d+1)^2) > "
        "n/(2(d+1)^2) (Miller-Sheehy). The certificate is a Tverberg partition verified in exact "
        "rational arithmetic (an exact depth computation for tiny n); proven_depth >= g. Raises "
        "DegenerateInputError instead of returning a shallower point (e.g. n = d+2 points in "
        "general position, whose only depth-2 point is the Radon point)."
    )


register(
    CenterpointAlgorithm(
        name="tverberg",
        summary="Iterated Tverberg points with a Tverberg-partition proof (Miller-Sheehy)",
        guarantee=tverberg_guarantee,
        guarantee_text=_guarantee_text(),
        complexity="about (n/(d+1)^2)^log2(d+2) Radon steps (the n^O(log d) of Miller-Sheehy), "
        "batched; measured ~0.7 s (d=2) to ~2 s (d=4) at n=1000, ~2.4-9 s at n=2000; plus one LP "
        "and exact rational verification of the final proof",
        reference="G. L. Miller, D. R. Sheehy, Approximate centerpoints with proofs, SoCG 2009; "
        "Comput. Geom. 43(8) (2010) 647-654",
        compute=_compute,
        probability=None,
        dims=None,
        max_n=DEFAULT_MAX_N,
        randomized=False,
    )
)
