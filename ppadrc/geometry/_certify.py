"""Exact rational points of depth regions: the last-resort certificate of the per-set kernels.

When a depth region D_k of a received set holds no floating-point point and the double-double
certificate of the LP centre fails too (the region is a sliver of a sliver, or a single point
such as the crossing of two lines), the kernels still need a rigorous bound on the distance from
the point they return to D_k (``kernels``; the rounding-level case of the dynamics). This module
finds an exact rational point v of D_k and returns the correctly rounded double z = fl(v) with
an upper bound on |z - v|.

Method, for a full-dimensional set X of m points in R^d (d = 2, 3) given as doubles: coordinates
become integers by a common power of two (exact: every double is an integer times a power of
two). For every d-subset of affinely independent points the hyperplane through it is built with
integer coefficients and the points strictly on either side are counted exactly; D_k is the
intersection of the closed sides whose opposite open side holds <= k - 1 points (``exact``
module docstring). D_k is non-empty (centerpoint theorem) and bounded, so it has a vertex: the
intersection of d constraint hyperplanes with independent normals. Candidate vertices are the
intersections of d of the constraints nearest to a hint point (the float LP centre), then of all
constraints (up to ``MAX_SYSTEMS`` systems); each is solved exactly (Cramer's rule over the
integers) and tested exactly against every constraint. All arithmetic is exact (Python ints).
In d = 3 a rigorous float classifier (``_FloatCons``) first settles the systems it can prove
outside, dependent or inside, and the exact distances are compared as integers; the result is
the same vertex as the plain search (least exact distance to the hint, first on ties).
Returns None when X is not full-dimensional or no vertex was found within the budget.

The numba side (``_rational_or_box``, called by the kernels through ``objmode``) falls back to
the centre of the bounding box of the m - k + 1 points nearest the median when no vertex is
found: D_k lies in the hull of any m - k + 1 of the points, so the distance from that centre to
the box's farthest corner bounds the distance to D_k. ``two_sum_err`` and ``norm_up`` give the
rounding errors and the rounded-up norms of the double-double certificates.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
from numba import njit, objmode

from ._order import argsort_prefix, median_prefix

MAX_SYSTEMS = 20_000  # linear systems tried before giving up (O(#constraints^d) otherwise)
_NEAREST = {2: 16, 3: 12}  # constraints nearest to the hint tried first


def _to_ints(P: np.ndarray, hint: np.ndarray) -> tuple[list[list[int]], list[Fraction], int]:
    vals = [float(v) for v in P.ravel()] + [float(v) for v in hint]
    shift = 0
    for v in vals:
        if v != 0.0:
            den = v.as_integer_ratio()[1]
            shift = max(shift, den.bit_length() - 1)
    d = P.shape[1]

    def scaled(c: float) -> int:  # c * 2**shift, exact: the denominator of c divides 2**shift
        a, b = c.as_integer_ratio()
        return a * ((1 << shift) // b)

    X = [[scaled(float(c)) for c in p] for p in P]
    H = [Fraction(scaled(float(c))) for c in hint[:d]]
    return X, H, shift


def _det(M: list[list[int]]) -> int:
    n = len(M)
    if n == 1:
        return M[0][0]
    if n == 2:
        return M[0][0] * M[1][1] - M[0][1] * M[1][0]
    return (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )


def _normal(X: list[list[int]], S: tuple[int, ...]) -> list[int]:
    p0 = X[S[0]]
    V = [[a - b for a, b in zip(X[i], p0)] for i in S[1:]]
    if len(p0) == 2:
        return [-V[0][1], V[0][0]]
    (ax, ay, az), (bx, by, bz) = V
    return [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx]


def constraints(X: list[list[int]], k: int) -> list[tuple[list[int], int]] | None:
    """Half-spaces n . x >= beta (integer n, beta) cutting out D_k; None if X is not
    full-dimensional."""
    m = len(X)
    d = len(X[0])
    out: dict[tuple, tuple[list[int], int]] = {}
    full = False
    for S in itertools.combinations(range(m), d):
        n = _normal(X, S)
        if not any(n):
            continue
        pos = neg = 0
        if d == 3:
            n0, n1, n2 = n
            x = X[S[0]]
            beta = n0 * x[0] + n1 * x[1] + n2 * x[2]
            for x in X:
                t = n0 * x[0] + n1 * x[1] + n2 * x[2] - beta
                if t > 0:
                    pos += 1
                elif t < 0:
                    neg += 1
        elif d == 2:
            n0, n1 = n
            x = X[S[0]]
            beta = n0 * x[0] + n1 * x[1]
            for x in X:
                t = n0 * x[0] + n1 * x[1] - beta
                if t > 0:
                    pos += 1
                elif t < 0:
                    neg += 1
        else:
            beta = sum(a * b for a, b in zip(n, X[S[0]]))
            for q in range(m):
                t = sum(a * b for a, b in zip(n, X[q])) - beta
                if t > 0:
                    pos += 1
                elif t < 0:
                    neg += 1
        if pos + neg == 0:
            continue
        full = True
        g = math.gcd(*n, beta)
        n = [a // g for a in n]
        beta //= g
        if neg <= k - 1:
            out[(*n, beta)] = (n, beta)
        if pos <= k - 1:
            nn = [-a for a in n]
            out[(*nn, -beta)] = (nn, -beta)
    if not full:
        return None
    return list(out.values())


def _solve(cons, T, d: int) -> tuple[int, list[int]] | None:
    """(D0 > 0, num) with num / D0 the exact solution of n_i . x = beta_i (i in T), or None
    when the normals are dependent. d = 3 through the adjugate: det = n_0 . (n_1 x n_2) and
    det * x = b_0 (n_1 x n_2) + b_1 (n_2 x n_0) + b_2 (n_0 x n_1) (the column-replaced
    determinants of Cramer's rule)."""
    b = [cons[i][1] for i in T]
    if d == 3:
        n0, n1, n2 = (cons[i][0] for i in T)
        c12 = _cross_int(n1, n2)
        D0 = n0[0] * c12[0] + n0[1] * c12[1] + n0[2] * c12[2]
        if D0 == 0:
            return None
        c20 = _cross_int(n2, n0)
        c01 = _cross_int(n0, n1)
        num = [b[0] * c12[j] + b[1] * c20[j] + b[2] * c01[j] for j in range(3)]
    elif d == 2:  # Cramer's rule written out: the same integers as the general branch
        (a0, a1), (c0, c1) = (cons[i][0] for i in T)
        D0 = a0 * c1 - a1 * c0
        if D0 == 0:
            return None
        num = [b[0] * c1 - a1 * b[1], a0 * b[1] - b[0] * c0]
    else:
        N = [cons[i][0] for i in T]
        D0 = _det(N)
        if D0 == 0:
            return None
        num = []
        for j in range(d):
            Mj = [row[:j] + [bb] + row[j + 1 :] for row, bb in zip(N, b)]
            num.append(_det(Mj))
    if D0 < 0:
        return -D0, [-v for v in num]
    return D0, num


def _cross_int(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


class _FloatCons:
    """Float copies of integer constraints (d = 3) for a rigorous classifier of candidate
    vertices (``classify``): a system is dropped only when its float evaluation proves that the
    vertex violates some constraint (n . num - beta D0 < 0 with D0 > 0 beyond the error bound)
    or, computed without rounding, that its normals are dependent (D0 = 0); it skips the exact
    membership test only when the evaluation proves n . num - beta D0 >= 0 for every
    constraint. The exact search thus reaches the same verdict on every system. ``first`` (the
    constraints nearest the hint) are tested first, so most systems are rejected before the full
    system x constraint matrix is formed for the rest.

    Error bound: every quantity is a polynomial of degree <= 4 in the constraint entries, each
    evaluated with at most 12 roundings along any path (entry conversion, products, sums), so
    its float value errs by at most gamma_12 < 13 eps times the same expression over absolute
    values (computed alongside); the filter uses 32 eps. Entries are integers (no underflow);
    anything non-finite (overflow) keeps the system for the exact test. The float copies are
    translated to an integer origin o near the hint (beta - n . o, exact in integers): the
    tested quantity D0 (n . x - beta) is translation-invariant, and without the shift it would
    cancel catastrophically for clustered sets."""

    _C = 32.0 * 2.0**-53
    _CHUNK = 2048

    def __init__(self, cons, origin, first=None):
        try:
            self.N = np.array([[float(a) for a in n] for n, _ in cons], dtype=np.float64)
            self.b = np.array(
                [float(beta - sum(a * o for a, o in zip(n, origin))) for n, beta in cons],
                dtype=np.float64,
            )
        except OverflowError:
            self.N = None
            return
        self.Na = np.abs(self.N)
        self.ba = np.abs(self.b)
        self.first = np.asarray(first if first is not None else range(len(cons)))[:8]
        big = 2**53
        self.small = np.array(
            [
                max(abs(a) for a in n) < big
                and abs(beta - sum(a * o for a, o in zip(n, origin))) < big
                for n, beta in cons
            ],
            dtype=bool,
        )

    def classify(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per system (rows of T, constraint indices): 0 = its vertex provably violates a
        constraint or its normals are provably dependent (the exact search skips it), 1 = its
        normals are provably independent and its vertex provably satisfies every constraint
        (inside D_k), 2 = undecided (exact test). A sign is proved when the float value exceeds
        the error bound C * |.|-expression, or when the value is computed exactly: all entries
        are integers below 2**53 (``small``) and the |.|-expression, which bounds every partial
        sum and product, is <= 2**52, so no operation rounds.

        Also returns lb: per system a lower bound on the squared distance |num/D0 - o|^2 from its
        vertex to the origin o of the translated copies (0 when unknown): |num_j| and |D0|
        are known within C * numa_j and C * D0a, the division, squares and sum round a few
        times (covered by the factor 1 - 2**-48)."""
        status = np.full(T.shape[0], 2, dtype=np.int8)
        lb = np.zeros(T.shape[0])
        if self.N is None:
            return status, lb
        C = self._C
        lim = 2.0**52
        bb, ba, small = self.b, self.ba, self.small
        W = np.vstack([self.N.T, bb[None, :]])
        Wa = np.vstack([self.Na.T, ba[None, :]])
        W1, Wa1 = W[:, self.first], Wa[:, self.first]
        with np.errstate(all="ignore"):
            for lo in range(0, T.shape[0], self._CHUNK):
                t = T[lo : lo + self._CHUNK]
                i0, i1, i2 = t[:, 0], t[:, 1], t[:, 2]
                n0, n1, n2 = self.N[i0], self.N[i1], self.N[i2]
                a0, a1, a2 = self.Na[i0], self.Na[i1], self.Na[i2]
                sm = small[i0] & small[i1] & small[i2]
                c12, c20, c01 = _cross(n1, n2), _cross(n2, n0), _cross(n0, n1)
                q12, q20, q01 = _abs_cross(a1, a2), _abs_cross(a2, a0), _abs_cross(a0, a1)
                D0 = np.einsum("ij,ij->i", n0, c12)
                D0a = np.einsum("ij,ij->i", a0, q12)
                num = bb[i0, None] * c12 + bb[i1, None] * c20 + bb[i2, None] * c01
                numa = ba[i0, None] * q12 + ba[i1, None] * q20 + ba[i2, None] * q01
                sg = np.sign(D0)
                D0s = np.abs(D0)
                sure = D0s > C * D0a
                dep = sm & (D0a <= lim) & (D0 == 0.0)
                # G = sign(D0) (n . num - beta D0) per constraint (columns), as one product
                # [sign(D0) num, -|D0|] @ [n; beta] (sign flips are exact); Ga likewise
                A = np.empty((t.shape[0], 4))
                A[:, :3] = num * sg[:, None]
                A[:, 3] = -D0s
                Aa = np.empty((t.shape[0], 4))
                Aa[:, :3] = numa
                Aa[:, 3] = D0a
                # stage 1: the constraints nearest the hint reject most systems cheaply (a
                # violation proved by one finite column is a proof whatever the others hold)
                G1 = A @ W1
                Ga1 = Aa @ Wa1
                viol = sure & np.isfinite(Ga1.sum(axis=1)) & (G1 < -C * Ga1).any(axis=1)
                st = np.full(t.shape[0], 2, dtype=np.int8)
                r2 = np.flatnonzero(sure & ~viol)
                if r2.size:
                    G = A[r2] @ W
                    Ga = Aa[r2] @ Wa
                    thr = Ga * C
                    # a row sum of non-negative terms is finite only if every term is
                    live = np.isfinite(Ga.sum(axis=1))
                    v2 = live & (G < -thr).any(axis=1)
                    viol[r2[v2]] = True
                    r = np.flatnonzero(live & ~v2)
                    if r.size:
                        Gr = G[r]
                        ex = (sm[r2[r], None] & small[None, :]) & (Ga[r] <= lim)
                        ok = ((Gr > thr[r]) | (ex & (Gr >= 0.0))).all(axis=1)
                        st[r2[r[ok]]] = 1
                st[viol | dep] = 0
                status[lo : lo + self._CHUNK] = st
                y = np.maximum(np.abs(num) - C * numa, 0.0) / (D0s + C * D0a)[:, None]
                lbt = np.einsum("ij,ij->i", y, y) * (1.0 - 2.0**-48)
                lbt[~(sure & np.isfinite(lbt))] = 0.0
                lb[lo : lo + self._CHUNK] = lbt
        return status, lb
        C = self._C
        lim = 2.0**52
        with np.errstate(all="ignore"):
            for lo in range(0, T.shape[0], self._CHUNK):
                t = T[lo : lo + self._CHUNK]
                n0, n1, n2 = self.N[t[:, 0]], self.N[t[:, 1]], self.N[t[:, 2]]
                a0, a1, a2 = self.Na[t[:, 0]], self.Na[t[:, 1]], self.Na[t[:, 2]]
                b0, b1, b2 = self.b[t[:, 0]], self.b[t[:, 1]], self.b[t[:, 2]]
                e0, e1, e2 = self.ba[t[:, 0]], self.ba[t[:, 1]], self.ba[t[:, 2]]
                sm = self.small[t[:, 0]] & self.small[t[:, 1]] & self.small[t[:, 2]]
                c12, c20, c01 = np.cross(n1, n2), np.cross(n2, n0), np.cross(n0, n1)
                q12, q20, q01 = _abs_cross(a1, a2), _abs_cross(a2, a0), _abs_cross(a0, a1)
                D0 = np.einsum("ij,ij->i", n0, c12)
                D0a = np.einsum("ij,ij->i", a0, q12)
                num = b0[:, None] * c12 + b1[:, None] * c20 + b2[:, None] * c01
                numa = e0[:, None] * q12 + e1[:, None] * q20 + e2[:, None] * q01
                sg = np.sign(D0)
                sure = np.abs(D0) > C * D0a
                dep = sm & (D0a <= lim) & (D0 == 0.0)
                G = (num @ self.N.T - D0[:, None] * self.b[None, :]) * sg[:, None]
                Ga = numa @ self.Na.T + D0a[:, None] * self.ba[None, :]
                fin = np.isfinite(Ga).all(axis=1)
                exact = (sm[:, None] & self.small[None, :]) & (Ga <= lim)
                viol = np.any(G < -C * Ga, axis=1) & sure & fin
                ok = np.all((G > C * Ga) | (exact & (G >= 0.0)), axis=1) & sure & fin
                st = np.where(ok, 1, 2).astype(np.int8)
                st[viol | dep] = 0
                status[lo : lo + self._CHUNK] = st
                y = np.maximum(np.abs(num) - C * numa, 0.0) / (np.abs(D0) + C * D0a)[:, None]
                lbt = np.einsum("ij,ij->i", y, y) * (1.0 - 2.0**-48)
                lbt[~(sure & np.isfinite(lbt))] = 0.0
                lb[lo : lo + self._CHUNK] = lbt
        return status, lb

    def maybe_inside(self, systems) -> np.ndarray | None:
        """Systems (tuples of 3 constraint indices) not proved outside / dependent."""
        if self.N is None or not systems:
            return None
        return self.classify(np.array(systems, dtype=np.int64).reshape(-1, 3))[0] != 0


def _cross(a, b):
    """Row-wise a x b (float, n x 3)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _abs_cross(a, b):
    """|a_1 b_2| + |a_2 b_1| etc. (a, b >= 0 entrywise): the absolute-value cross product."""
    return np.stack(
        [
            a[:, 1] * b[:, 2] + a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] + a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] + a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def region_vertex(P: np.ndarray, k: int, hint: np.ndarray) -> list[Fraction] | None:
    """An exact vertex of D_k (coordinates as Fractions, in the units of P) nearest to ``hint``
    among the candidates tried, or None (module docstring)."""
    m, d = P.shape
    if d not in (2, 3) or m < d + 1:
        return None
    X, H, shift = _to_ints(np.asarray(P, dtype=np.float64), np.asarray(hint, dtype=np.float64))
    cons = constraints(X, k)
    if not cons:
        return None

    Hn = [h.numerator for h in H]  # integers (``_to_ints`` scales the hint too)

    def dist(c):  # squared distance (units of P) from the hint to the hyperplane, rounded
        n, beta = c
        r = sum([a * h for a, h in zip(n, Hn)]) - beta
        # int / int is correctly rounded, as float(Fraction(r**2, ...)) is
        return (r * r) / (sum(a * a for a in n) << (2 * shift))

    order = sorted(range(len(cons)), key=lambda i: dist(cons[i]))
    if d == 3:
        return _search3(cons, order, H, shift)
    return _search2(cons, order, Hn, shift)


def _search2(cons, order, Hi, shift):
    """``region_vertex`` for d = 2: the systems of the two pools in order, each solved by
    Cramer's rule (the integers of ``_solve``), kept iff n . num >= beta D0 for every
    constraint; the inside vertex of least distance to the hint wins (the first on ties).
    Distances are compared as integers: with the hint H integral (``_to_ints``),
    |num/(D0 2^s) - H/2^s|^2 = e / (D0^2 4^s), e = |num - D0 H|^2, so e/D0^2 is compared by
    cross-multiplication (the same order as the exact Fractions)."""
    hx, hy = Hi
    tried: set[tuple[int, int]] = set()
    best: tuple[int, int, int, int] | None = None  # (e, D0, u0, u1)
    budget = MAX_SYSTEMS
    # membership checks run over ``check``, a permutation of the constraints kept in
    # move-to-front order (the constraint that rejected the last candidate is tried first):
    # the verdict of all(...) does not depend on the order, only its cost does
    check = [(n[0], n[1], beta) for n, beta in cons]
    flat = [(n[0], n[1], beta) for n, beta in cons]
    for pool in (order[: _NEAREST[2]], order):
        for i, j in itertools.combinations(pool, 2):
            key = (i, j) if i < j else (j, i)
            if key in tried:
                continue
            tried.add(key)
            budget -= 1
            if budget < 0:
                break
            a0, a1, b0 = flat[i]
            c0, c1, b1 = flat[j]
            D0 = a0 * c1 - a1 * c0
            if D0 == 0:
                continue
            u0 = b0 * c1 - a1 * b1
            u1 = a0 * b1 - b0 * c0
            if D0 < 0:
                D0, u0, u1 = -D0, -u0, -u1
            # exact membership: n . (num / D0) >= beta  <=>  n . num >= beta * D0
            inside = True
            for pos, (n0, n1, beta) in enumerate(check):
                if n0 * u0 + n1 * u1 < beta * D0:
                    inside = False
                    if pos:
                        check.insert(0, check.pop(pos))
                    break
            if inside:
                ex = u0 - D0 * hx
                ey = u1 - D0 * hy
                e = ex * ex + ey * ey
                if best is None or e * best[1] * best[1] < best[0] * D0 * D0:
                    best = (e, D0, u0, u1)
        if best is not None or budget < 0:
            break
    if best is None:
        return None
    _, D0, u0, u1 = best
    return [Fraction(u0, D0 << shift), Fraction(u1, D0 << shift)]


def _pool_systems(order: list[int]) -> list[np.ndarray]:
    """The systems of the two pools of ``region_vertex`` (d = 3) as arrays of constraint
    indices, in the order the plain search tries them: pool 1 = the 3-subsets of the
    ``_NEAREST[3]`` constraints nearest the hint (combinations of ``order[:p]``), pool 2 = the
    3-subsets of all constraints not in pool 1 (combinations of ``order`` whose last position is
    >= p), cut at the budget ``MAX_SYSTEMS`` (pool 1 never reaches it)."""
    c = len(order)
    p = min(_NEAREST[3], c)
    perm = np.asarray(order, dtype=np.int64)
    pool1 = np.array(list(itertools.combinations(range(p), 3)), dtype=np.int64).reshape(-1, 3)
    need = MAX_SYSTEMS - pool1.shape[0]
    parts = []
    if c > p:
        J, L = np.triu_indices(c, 1)
        keep = L >= p
        J, L = J[keep], L[keep]
        for i in range(c - 2):
            sel = J > i
            if not sel.any():
                continue
            part = np.empty((int(sel.sum()), 3), dtype=np.int64)
            part[:, 0] = i
            part[:, 1] = J[sel]
            part[:, 2] = L[sel]
            parts.append(part[:need])
            need -= parts[-1].shape[0]
            if need <= 0:
                break
    pool2 = np.concatenate(parts) if parts else np.empty((0, 3), dtype=np.int64)
    return [perm[pool1], perm[pool2]]


def _search3(cons, order, H, shift):
    """``region_vertex`` for d = 3: the same systems in the same order with the same result
    (the inside vertex of least distance to the hint, the first such on ties), computed with
    the float classifier of ``_FloatCons`` (systems proved outside or dependent are dropped,
    systems proved inside skip the exact membership test) and integer distance comparisons:
    |num/D0 - H|^2 = |num - D0 H|^2 / D0^2 with H an integer vector (``_to_ints``), compared by
    cross-multiplication."""
    flt = _FloatCons(cons, [math.floor(h) for h in H], order)
    check = list(cons)
    if any(h.denominator != 1 for h in H):  # _to_ints scales the hint to integers too
        raise AssertionError("hint not integral after scaling")
    Hi = [h.numerator for h in H]
    Ns = [n for n, _ in cons]
    Bs = [beta for _, beta in cons]
    crosses: dict[tuple[int, int], list[int]] = {}
    best = None  # (S, D0^2, num, D0, index)
    for T in _pool_systems(order):
        if T.shape[0] == 0:
            continue
        status, lb = flt.classify(T)
        cand = np.flatnonzero(status)
        # candidates by increasing lower bound on the distance; stop once it exceeds the best
        # exact distance (the result is the least (distance, index) over inside vertices)
        cand = cand[np.argsort(lb[cand], kind="stable")]
        Tl = T.tolist()
        st_l = status.tolist()
        lb_l = lb.tolist()
        for t in cand.tolist():
            if best is not None:
                a, q = lb_l[t].as_integer_ratio()
                if a * best[1] > best[0] * q:
                    break
            j0, j1, j2 = Tl[t]
            # _solve(cons, (j0, j1, j2), 3) with the cross products of constraint pairs cached
            c12 = crosses.get((j1, j2))
            if c12 is None:
                c12 = crosses[(j1, j2)] = _cross_int(Ns[j1], Ns[j2])
            n0 = Ns[j0]
            D0 = n0[0] * c12[0] + n0[1] * c12[1] + n0[2] * c12[2]
            if D0 == 0:
                continue
            c20 = crosses.get((j2, j0))
            if c20 is None:
                c20 = crosses[(j2, j0)] = _cross_int(Ns[j2], n0)
            c01 = crosses.get((j0, j1))
            if c01 is None:
                c01 = crosses[(j0, j1)] = _cross_int(n0, Ns[j1])
            b0, b1, b2 = Bs[j0], Bs[j1], Bs[j2]
            x0 = b0 * c12[0] + b1 * c20[0] + b2 * c01[0]
            x1 = b0 * c12[1] + b1 * c20[1] + b2 * c01[1]
            x2 = b0 * c12[2] + b1 * c20[2] + b2 * c01[2]
            if D0 < 0:
                D0, x0, x1, x2 = -D0, -x0, -x1, -x2
            num = [x0, x1, x2]
            if st_l[t] == 2:
                inside = True
                for pos, (n, beta) in enumerate(check):
                    if n[0] * x0 + n[1] * x1 + n[2] * x2 < beta * D0:
                        inside = False
                        if pos:
                            check.insert(0, check.pop(pos))
                        break
                if not inside:
                    continue
            r0 = x0 - D0 * Hi[0]
            r1 = x1 - D0 * Hi[1]
            r2 = x2 - D0 * Hi[2]
            S = r0 * r0 + r1 * r1 + r2 * r2
            D2 = D0 * D0
            if best is None:
                best = (S, D2, num, D0, t)
                continue
            lhs, rhs = S * best[1], best[0] * D2
            if lhs < rhs or (lhs == rhs and t < best[4]):
                best = (S, D2, num, D0, t)
        if best is not None:
            break
    if best is None:
        return None
    return [Fraction(x, best[3] << shift) for x in best[2]]


def rounded_vertex(P: np.ndarray, k: int, hint: np.ndarray, z: np.ndarray) -> float:
    """z = fl(v) for the vertex v of ``region_vertex`` (written into z); returns an upper bound
    on |z - v| (Euclidean), or -1.0 when no vertex was found (z untouched)."""
    v = region_vertex(P, k, hint)
    if v is None:
        return -1.0
    d2 = Fraction(0)
    for c, vc in enumerate(v):
        z[c] = float(vc)  # correctly rounded
        d2 += (Fraction(float(z[c])) - vc) ** 2
    if d2 == 0:
        return 0.0
    # float(d2) is within a relative 2**-53 (or an absolute 2**-1074); sqrt rounds once more
    return math.sqrt(float(d2) * (1.0 + 2.0**-50) + 5e-324) * (1.0 + 2.0**-50)


# ----------------------------------------------------------------------------------------------
# numba side
# ----------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def two_sum_err(a, b):
    """(fl(a + b), exact error): a + b = s + err exactly (Knuth; error-free, underflow too)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@njit(cache=True)
def norm_up(v0, v1, v2):
    """An upper bound on sqrt(v0^2 + v1^2 + v2^2), safe from under/overflow."""
    mx = max(abs(v0), abs(v1), abs(v2))
    if mx == 0.0:
        return 0.0
    a = v0 / mx
    b = v1 / mx
    c = v2 / mx
    # the sum is >= 1 and each step errs by <= eps relatively (underflowed squares are < 2**-2000)
    return mx * math.sqrt(a * a + b * b + c * c) * (1.0 + 2.0**-48)


@njit(cache=True)
def _column_medians(P, m):
    """Coordinate-wise median of the rows P[:m] (np.median of each column)."""
    d = P.shape[1]
    med = np.empty(d)
    col = np.empty(m)
    for c in range(d):
        for q in range(m):
            col[q] = P[q, c]
        med[c] = median_prefix(col, m)
    return med


@njit(cache=True)
def _box_centre_bound(P, m, k, z):
    """z = centre of the bounding box of the m - k + 1 points of P (m x d, d = 2, 3) nearest the
    coordinate-wise median; returns an upper bound on the distance from z to any point of that
    box, hence to D_k (which lies in the hull of any m - k + 1 of the points)."""
    d = P.shape[1]
    med = _column_medians(P, m)
    dist = np.empty(m)
    for q in range(m):
        dq = 0.0
        for c in range(d):
            dq = max(dq, abs(P[q, c] - med[c]))
        dist[q] = dq
    order = argsort_prefix(dist, m)  # any m - k + 1 nearest points will do; ties by index
    w = np.zeros(3)
    for c in range(d):
        lo = P[order[0], c]
        hi = lo
        for q in range(m - k + 1):
            lo = min(lo, P[order[q], c])
            hi = max(hi, P[order[q], c])
        z[c] = 0.5 * (lo + hi)
        # each subtraction errs by <= eps relatively (exact if subnormal)
        w[c] = max(z[c] - lo, hi - z[c]) * (1.0 + 2.0**-52)
    return norm_up(w[0], w[1], w[2])


@njit(cache=True)
def _rational_or_box(P, m, k, hint, z):
    """Last resorts of the rounding-level case (d = 2, 3; P scaled): the correctly rounded exact
    rational vertex of D_k nearest the hint (``_certify``, Python ints through objmode) with the
    exact distance rounded up, else ``_box_centre_bound`` (3-D) / the box of the nearest m - k + 1
    points (2-D). Writes the point into z; returns the distance bound."""
    d = P.shape[1]
    h = np.empty(d)
    med = _column_medians(P, m)
    for c in range(d):
        h[c] = hint[c] if np.isfinite(hint[c]) else med[c]
    Pm = P[:m].copy()
    zq = np.empty(d)
    with objmode(b="float64"):
        b = rounded_vertex(Pm, k, h, zq)
    if b >= 0.0:
        for c in range(d):  # element copies: see dynamics._end_round
            z[c] = zq[c]
        return b
    return _box_centre_bound(P, m, k, z)
