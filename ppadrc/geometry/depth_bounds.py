"""Certified brackets lower <= depth(q; X) <= upper of the Tukey depth, in any dimension d >= 1.

depth(q; X) = min over closed halfspaces H containing q of |H ∩ X| (points equal to q count,
multiplicities count), the quantity of :func:`ppadrc.geometry.depth.halfspace_depth`, which is
exact but implemented for d <= 4 and costs O(n^{d-1} log n) per query. Here both ends of the
bracket are proved in exact rational arithmetic (``fractions.Fraction`` of the float64 input);
floating point only proposes candidates:

* **lower** (disjoint simplices): if S_1, ..., S_k are disjoint subsets of X with q in conv(S_j),
  every closed halfspace containing q contains a point of each S_j, so depth >= k. Points equal
  to q are one-point subsets. The rest is packed greedily: non-negative least squares on growing
  random samples of the remaining points, then an LP (HiGHS dual simplex) on all of them,
  propose a (basic) solution of {lambda >= 0, sum lambda = 1, sum lambda_i (x_i - q) = 0} with
  at most d + 1 non-zeros; its support is verified exactly (an exact basic solution of the
  support's system with lambda >= 0 in integer arithmetic, :func:`convex_combination`) and
  removed; a step that does not verify ends the packing (the bound stays valid, only less
  tight). At most about n / (d + 1) subsets fit, so this bound is weak for deep points.
* **upper** (one halfspace): for any u != 0 the closed halfspace {x : u.(x - q) >= 0} contains q,
  so depth <= #{i : u.(x_i - q) >= 0}. Candidates: q - x_i (at most 256), q - mean,
  +-coordinate axes, +-principal axes, random directions, then a random local search, all
  screened by float counts (heuristic). The chosen direction's count is then exact: a float
  filter decides a sign when |fl(u.fl(x - q))| exceeds (d + 2) 2^-52 sum_k |u_k| |fl(x_k - q_k)|
  + d 2^-1070 (the standard dot-product error bound with a factor-2 margin, underflow
  included), Fractions decide the rest, so ``upper`` is the exact count of one explicit
  halfspace.
* **lower** (group depths; d = 2, 3, 4 only, n > GROUP_SIZE[d]): for a partition of X into
  groups G_j, every closed halfspace containing q holds at least depth(q; G_j) points of each
  G_j, so depth >= sum_j depth(q; G_j); each term is the exact ``halfspace_depth`` of a group
  small enough to afford it. Used when it beats the simplex packing.
* **exact by subset enumeration** (small cells): depth(q) = min{|R| : q not in conv(X \\ R)}
  (a closed halfspace with q and only the points R separates q from X \\ R strictly, and
  conversely). Every R with |R| < lower is settled (depth >= lower); for
  k = lower, lower + 1, ..., upper - 1 every R of size k is checked: R missing a known verified
  simplex is settled; otherwise an LP proposes either a simplex of X \\ R around q (verified
  exactly, added to the known ones) or a strictly separating u (verified exactly: every
  u.(x - q) < 0 on X \\ R, so the closed halfspace holds at most k points: upper = its exact
  count). All R of size k settled raises lower to k + 1. Level k runs only if its C(n, k)
  subsets fit in what is left of ``exact_budget``; a step that verifies neither way (q within
  rounding of the hull of X \\ R) stops it, keeping the bracket proved so far.

lower == upper means the depth is exact. Nothing here is an estimate: every reported bound has
its certificate (:class:`Bracket`), which :func:`verify_bracket` re-checks independently.
Input is scaled by a common power of two first when that is exact (depth is invariant).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from .._validate import as_points
from ..errors import DegenerateInputError, ParameterError
from ._scaling import scale_exact

_UFLOW = 2.0**-1070

#: default cap on the number of subsets R the exact enumeration may visit per query
DEFAULT_EXACT_BUDGET = 3000
#: default number of random directions among the upper-bound candidates
DEFAULT_RANDOM_DIRECTIONS = 64
#: default number of steps of the random local search for the upper bound
DEFAULT_LOCAL_STEPS = 120
#: group size of the group-depth lower bound, per d with an exact depth (cost per group:
#: about 20 ms at 250 points in 3-D, 7 ms at 30 points in 4-D)
GROUP_SIZE = {2: 10_000, 3: 250, 4: 30}
#: larger group sizes tried in turn when the group bound at GROUP_SIZE[d] stays below a
#: requested ``target`` (tighter, dearer: about 16 / 130 / 1,100 ms per 4-D group of 60 / 120
#: / 250 points, 0.3 s per 3-D group of 1,000)
GROUP_ESCALATE = {2: (), 3: (1000,), 4: (60, 120, 250)}


@dataclass
class Bracket:
    """Certified bracket of one query: ``lower <= depth(q; X) <= upper``.

    subsets: disjoint index tuples S_j with q in conv(X[S_j]) (the lower bound's certificate,
    len(subsets) <= lower; ``lower`` exceeds it only after the exact enumeration or with the
    group depths).
    weights: exact convex weights (Fractions) of each subset (sum 1, >= 0, sum w x = q).
    direction: u with #{i : u.(x_i - q) >= 0} == ``upper_count`` (None if upper came from n).
    method: "exact" when lower == upper, else "certified_bounds".
    lower_method: "disjoint_simplices", "subset_enumeration" or "group_depths".
    groups: for "group_depths", disjoint index tuples G_j covering the points and their exact
    depths t_j (``halfspace_depth``, d <= 4) with sum t_j == lower.
    """

    lower: int
    upper: int
    subsets: list[tuple[int, ...]] = field(default_factory=list)
    weights: list[tuple[Fraction, ...]] = field(default_factory=list)
    direction: np.ndarray | None = None
    upper_count: int | None = None
    lower_method: str = "disjoint_simplices"
    enumerated_subsets: int = 0
    groups: list[tuple[int, ...]] = field(default_factory=list)
    group_depths: list[int] = field(default_factory=list)

    @property
    def exact(self) -> bool:
        return self.lower == self.upper

    @property
    def method(self) -> str:
        return "exact" if self.exact else "certified_bounds"


# -- exact arithmetic ------------------------------------------------------------------------
def _fr(v: float) -> Fraction:
    return Fraction(float(v))


def _to_ints(values) -> tuple[list[int], int]:
    """Exact integers m_i and a shift e with values[i] == m_i * 2**-e (finite floats)."""
    fr = [float(v).as_integer_ratio() for v in values]
    e = max((den.bit_length() - 1 for _, den in fr), default=0)
    return [num << (e - (den.bit_length() - 1)) for num, den in fr], e


def _solve_columns(cols: list[list[int]], rhs: list[int]) -> list[Fraction] | None:
    """The unique solution lambda of sum_j lambda_j cols[j] = rhs (integer entries), or None
    when the columns are dependent or the system is inconsistent. Fraction-free (Bareiss)
    elimination in integers, then an exact back substitution."""
    m, s = len(rhs), len(cols)
    a = [[cols[j][i] for j in range(s)] + [rhs[i]] for i in range(m)]
    prev = 1
    for k in range(s):
        p = next((r for r in range(k, m) if a[r][k] != 0), None)
        if p is None:
            return None  # dependent columns
        a[k], a[p] = a[p], a[k]
        akk = a[k][k]
        for i in range(k + 1, m):
            aik = a[i][k]
            row_i, row_k = a[i], a[k]
            for j in range(k + 1, s + 1):
                row_i[j] = (row_i[j] * akk - aik * row_k[j]) // prev
            row_i[k] = 0
        prev = akk
    if any(a[r][s] != 0 for r in range(s, m)):
        return None  # inconsistent
    lam: list[Fraction] = [Fraction(0)] * s
    for k in range(s - 1, -1, -1):
        acc = Fraction(a[k][s]) - sum((a[k][j] * lam[j] for j in range(k + 1, s)), Fraction(0))
        lam[k] = acc / a[k][k]
    return lam


def _rank(cols: list[list[int]]) -> int:
    if not cols:
        return 0
    m = len(cols[0])
    a = [[Fraction(cols[j][i]) for j in range(len(cols))] for i in range(m)]
    rank = 0
    for c in range(len(cols)):
        r = next((r for r in range(rank, m) if a[r][c] != 0), None)
        if r is None:
            continue
        a[rank], a[r] = a[r], a[rank]
        for r2 in range(rank + 1, m):
            if a[r2][c] != 0:
                f = a[r2][c] / a[rank][c]
                a[r2] = [v - f * w for v, w in zip(a[r2], a[rank])]
        rank += 1
    return rank


def convex_combination(
    points: np.ndarray, q: np.ndarray, support, max_bases: int = 400
) -> tuple[tuple[int, ...], tuple[Fraction, ...]] | None:
    """An exact certificate that q lies in conv(points[support]): (indices, weights) with
    weights > 0 exact Fractions, sum 1, sum w_j points[j] = q; None if none was found among the
    basic solutions of the support's system (at most ``max_bases`` column bases tried).

    Complete for the given support: if q is in conv(points[support]) the polytope
    {lambda >= 0 : M lambda = (q, 1)} has a vertex, i.e. a basic solution on independent
    columns, and every basis of the column space is tried (up to the cap)."""
    idx = [int(i) for i in support]
    if not idx:
        return None
    d = points.shape[1]
    ints, e = _to_ints(np.concatenate([points[idx].ravel(), q]))
    one = 1 << e  # the row sum lambda = 1, scaled like the coordinates
    cols = [ints[k * d : (k + 1) * d] + [one] for k in range(len(idx))]
    rhs = ints[len(idx) * d :] + [one]
    if len(idx) <= d + 1:
        lam = _solve_columns(cols, rhs)
        if lam is not None:  # independent columns: the unique solution decides
            if any(v < 0 for v in lam):
                return None
            keep = [(i, v) for i, v in zip(idx, lam) if v > 0]
            return tuple(i for i, _ in keep), tuple(v for _, v in keep)
    r = _rank(cols)
    for tried, comb in enumerate(itertools.combinations(range(len(idx)), r)):
        if tried >= max_bases:
            return None
        lam = _solve_columns([cols[j] for j in comb], rhs)
        if lam is not None and all(v >= 0 for v in lam):
            keep = [(idx[j], v) for j, v in zip(comb, lam) if v > 0]
            return tuple(i for i, _ in keep), tuple(v for _, v in keep)
    return None


def _exact_dot(u, x, q) -> Fraction:
    return sum((_fr(uk) * (_fr(xk) - _fr(qk)) for uk, xk, qk in zip(u, x, q)), Fraction(0))


# -- certified float filter ------------------------------------------------------------------
def _filtered(A: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """S = A @ U.T and a bound B with |S - exact| <= B entrywise, where A = fl(X - q) and the
    exact value is U.(X - q) (non-finite entries get B = inf)."""
    d = A.shape[1]
    with np.errstate(over="ignore", invalid="ignore"):
        S = A @ U.T
        B = (d + 2) * 2.0**-52 * (np.abs(A) @ np.abs(U).T) + d * _UFLOW
    bad = ~(np.isfinite(S) & np.isfinite(B))
    if bad.any():
        S = np.where(bad, 0.0, S)
        B = np.where(bad, np.inf, B)
    return S, B


def halfspace_count(points: np.ndarray, q: np.ndarray, u: np.ndarray) -> int:
    """Exact #{i : u.(x_i - q) >= 0} (float filter, Fraction for the undecided signs)."""
    A = points - q
    S, B = _filtered(A, u[None, :])
    S, B = S[:, 0], B[:, 0]
    count = int(np.sum(S - B >= 0))
    for i in np.nonzero((S - B < 0) & (S + B >= 0))[0]:
        if _exact_dot(u, points[i], q) >= 0:
            count += 1
    return count


def _strictly_negative(points: np.ndarray, q: np.ndarray, u: np.ndarray, rows) -> bool:
    """Exactly: u.(x_i - q) < 0 for every i in rows."""
    rows = np.asarray(rows, dtype=np.int64)
    if rows.size == 0:
        return True
    A = points[rows] - q
    S, B = _filtered(A, u[None, :])
    S, B = S[:, 0], B[:, 0]
    if np.any(S - B >= 0):
        return False
    for i in rows[S + B >= 0]:
        if _exact_dot(u, points[i], q) >= 0:
            return False
    return True


# -- LPs -------------------------------------------------------------------------------------
def _lp_simplex(A: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """Support (indices into rows) of a basic solution of sum lambda = 1, sum lambda A = 0,
    lambda >= 0, or None if HiGHS finds none."""
    from scipy.optimize import linprog

    m = rows.size
    if m == 0:
        return None
    d = A.shape[1]
    Aeq = np.vstack([A[rows].T, np.ones((1, m))])
    beq = np.zeros(d + 1)
    beq[d] = 1.0
    try:
        res = linprog(np.zeros(m), A_eq=Aeq, b_eq=beq, bounds=(0, None), method="highs-ds")
    except ValueError:
        return None
    if res.status != 0 or res.x is None:
        return None
    lam = res.x
    sup = np.nonzero(lam > 0)[0]
    if sup.size > d + 3:  # not a basic solution: keep the largest weights
        sup = np.argsort(-lam)[: d + 1]
    return rows[sup]


def _nnls_simplex(A: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """Support (indices into rows) of a non-negative least-squares solution of sum lambda = 1,
    sum lambda A = 0 with residual ~ 0 (a candidate only: it is verified exactly), or None."""
    from scipy.optimize import nnls

    d = A.shape[1]
    w = max(1.0, float(np.max(np.abs(A[rows])))) if rows.size else 1.0
    M = np.vstack([A[rows].T, np.full((1, rows.size), w)])
    b = np.zeros(d + 1)
    b[d] = w
    try:
        lam, res = nnls(M, b)
    except (ValueError, RuntimeError):
        return None
    sup = np.nonzero(lam > 0)[0]
    if not res <= 1e-9 * w or sup.size == 0 or sup.size > d + 3:
        return None
    return rows[sup]


def _lp_separator(A: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """u maximising t subject to u.a_i + t <= 0 (i in rows), -1 <= u <= 1, t <= 1; u if t > 0."""
    from scipy.optimize import linprog

    d = A.shape[1]
    m = rows.size
    c = np.zeros(d + 1)
    c[d] = -1.0
    Aub = np.hstack([A[rows], np.ones((m, 1))]) if m else np.zeros((0, d + 1))
    bounds = [(-1.0, 1.0)] * d + [(None, 1.0)]
    try:
        res = linprog(c, A_ub=Aub, b_ub=np.zeros(m), bounds=bounds, method="highs")
    except ValueError:
        return None
    if res.status != 0 or res.x is None or not res.x[d] > 0:
        return None
    return np.asarray(res.x[:d], dtype=np.float64)


# -- the bracket of one query ----------------------------------------------------------------
def _upper(P: np.ndarray, q: np.ndarray, rng: np.random.Generator, n_random: int, steps: int):
    """(exact count, u) of the best candidate halfspace {u.(x - q) >= 0}: candidates are
    screened by their float counts (a heuristic only), the chosen one is counted exactly."""
    n, d = P.shape
    A = P - q
    nz = np.any(A != 0.0, axis=1)
    cands = [np.eye(d), -np.eye(d)]
    An = A[nz]
    if An.shape[0]:
        take = An if An.shape[0] <= 256 else An[rng.choice(An.shape[0], 256, replace=False)]
        cands += [-take, -An.mean(axis=0, keepdims=True)]
        if An.shape[0] > 1:
            _, _, vt = np.linalg.svd(An - An.mean(axis=0), full_matrices=False)
            cands += [vt, -vt]
    cands.append(rng.normal(size=(n_random, d)))
    U = np.vstack(cands)
    U = U[np.any(U != 0.0, axis=1) & np.all(np.isfinite(U), axis=1)]
    with np.errstate(over="ignore", invalid="ignore"):
        approx = np.sum(~((A @ U.T) < 0), axis=0)  # float screening (NaN counts as inside)
    k = int(np.argmin(approx))
    u, best = U[k].copy(), int(approx[k])
    sigma = 0.5
    for _ in range(steps):
        if best == 0:
            break
        scale = np.linalg.norm(u)
        trial = u + sigma * scale * rng.normal(size=(8, d)) / math.sqrt(d)
        with np.errstate(over="ignore", invalid="ignore"):
            h = np.sum(~((A @ trial.T) < 0), axis=0)
        j = int(np.argmin(h))
        if h[j] <= best:
            if h[j] < best:
                sigma = min(1.0, sigma * 1.5)
            u, best = trial[j].copy(), int(h[j])
        else:
            sigma = max(1e-6, sigma * 0.7)
    return halfspace_count(P, q, u), u


def _bracket_one(
    P: np.ndarray,
    q: np.ndarray,
    rng: np.random.Generator,
    exact_budget: int,
    n_random: int,
    steps: int,
    group_depths: bool = True,
    target: int | None = None,
) -> Bracket:
    n, d = P.shape
    eq = np.nonzero(np.all(P == q, axis=1))[0]
    subsets: list[tuple[int, ...]] = [(int(i),) for i in eq]
    weights: list[tuple[Fraction, ...]] = [(Fraction(1),) for _ in eq]
    if eq.size == n:
        return Bracket(n, n, subsets, weights)
    upper, u = _upper(P, q, rng, n_random, steps)
    A = P - q
    grouped = None
    if group_depths and d in GROUP_SIZE and n > GROUP_SIZE[d]:
        grouped = _group_lower(P, q, rng)
        for size in GROUP_ESCALATE[d] if target is not None else ():
            if grouped is None or sum(grouped[1]) >= min(target, upper) or size >= n:
                break
            more = _group_lower(P, q, rng, size)
            if more is not None and sum(more[1]) > sum(grouped[1]):
                grouped = more
    alive = np.ones(n, dtype=bool)
    alive[eq] = False
    remaining = np.nonzero(alive)[0]
    # a simplex packing rarely exceeds n / (d + 1): skip it when the groups already beat that
    # (only the tightness depends on this choice; every bound kept is certified)
    pack = grouped is None or sum(grouped[1]) < n / (d + 1)
    while pack and len(subsets) < upper and remaining.size:
        cert = None
        sample = 12 * (d + 1)
        while cert is None and remaining.size > 2 * sample:  # NNLS on growing random samples
            sup = _nnls_simplex(A, rng.choice(remaining, sample, replace=False))
            cert = convex_combination(P, q, sup) if sup is not None else None
            sample *= 4
        if cert is None:
            sup = _lp_simplex(A, remaining)
            cert = convex_combination(P, q, sup) if sup is not None else None
        if cert is None:
            break
        subsets.append(cert[0])
        weights.append(cert[1])
        alive[list(cert[0])] = False
        remaining = np.nonzero(alive)[0]
    br = Bracket(len(subsets), upper, subsets, weights, u, upper)
    if grouped is not None and sum(grouped[1]) > br.lower:
        br.lower, br.lower_method = sum(grouped[1]), "group_depths"
        br.groups, br.group_depths = grouped
    if not br.exact and exact_budget > 0:
        _enumerate(P, q, A, br, exact_budget)
    return br


def _group_lower(P: np.ndarray, q: np.ndarray, rng: np.random.Generator, size: int | None = None):
    """(groups, depths) of a random partition of X into groups G_j of about ``size`` points
    (default GROUP_SIZE[d]) with depth(q; G_j) exact (``halfspace_depth``), or None for
    unscalable input. Every closed halfspace containing q holds at least depth(q; G_j) points
    of each G_j, so depth(q; X) >= sum_j depth(q; G_j)."""
    from .depth import halfspace_depth

    n, d = P.shape
    k = -(-n // (GROUP_SIZE[d] if size is None else size))
    groups = [tuple(int(i) for i in g) for g in np.array_split(rng.permutation(n), k)]
    try:
        t = [int(halfspace_depth(P[list(g)], q[None, :])[0]) for g in groups]
    except DegenerateInputError:
        return None
    return groups, t


def _enumerate(P: np.ndarray, q: np.ndarray, A: np.ndarray, br: Bracket, budget: int) -> None:
    """Raise br.lower / lower br.upper by the subset enumeration (module docstring), level by
    level k = lower, lower + 1, ...: level k runs only if its C(n, k) subsets fit in what is
    left of ``budget``."""
    n = P.shape[0]
    known = [frozenset(s) for s in br.subsets]
    for k in range(br.lower, br.upper):
        if math.comb(n, k) > budget - br.enumerated_subsets:
            return
        for R in itertools.combinations(range(n), k):
            br.enumerated_subsets += 1
            rs = frozenset(R)
            if any(not (s & rs) for s in known):
                continue
            keep = np.ones(n, dtype=bool)
            keep[list(R)] = False
            rest = np.nonzero(keep)[0]
            sup = _lp_simplex(A, rest)
            cert = convex_combination(P, q, sup) if sup is not None else None
            if cert is not None:
                known.append(frozenset(cert[0]))
                continue
            u = _lp_separator(A, rest)
            if u is not None and _strictly_negative(P, q, u, rest):
                cnt = halfspace_count(P, q, u)  # <= k: only points of R can be in it
                if cnt != k:  # depth >= k is proved, so cnt < k would be a contradiction
                    raise RuntimeError(f"depth_bounds: inconsistent certificates ({cnt} < {k})")
                br.upper, br.direction, br.upper_count = cnt, u, cnt
                if k > 0:
                    br.lower_method = "subset_enumeration"
                return  # every smaller R is settled: depth >= k, and this halfspace has <= k
            return  # neither certificate verified: keep the bracket proved so far
        br.lower = k + 1
        br.lower_method = "subset_enumeration"


def _prepare(points, queries) -> tuple[np.ndarray, np.ndarray]:
    P = as_points(points, "points")
    d = P.shape[1]
    Q = as_points(queries, "queries", dim=d)
    try:
        (P2, Q2), _ = scale_exact(P, Q)
    except DegenerateInputError:
        return P, Q  # unscaled: the filter marks overflowing entries undecided (exact path)
    return P2, Q2


def depth_brackets(
    points,
    queries,
    *,
    seed: int = 0,
    exact_budget: int = DEFAULT_EXACT_BUDGET,
    random_directions: int = DEFAULT_RANDOM_DIRECTIONS,
    local_steps: int = DEFAULT_LOCAL_STEPS,
    group_depths: bool = True,
    target: int | None = None,
) -> list[Bracket]:
    """The certified :class:`Bracket` of every query (module docstring).

    points: (n, d) array X; queries: (m, d) or (d,) array. seed: the candidate directions'
    generator (the bounds are certified for any seed; only their tightness depends on it).
    exact_budget: most subsets R the exact enumeration visits per query (0: bounds only).
    group_depths: for d = 2, 3, 4 and n > GROUP_SIZE[d], also try the group-depth lower bound
    (module docstring). target: when the group bound at GROUP_SIZE[d] is below
    min(target, upper), larger groups (GROUP_ESCALATE[d]) are tried in turn until it is not
    (e.g. target = a declared guarantee g: a bracket that can prove depth >= g tries harder;
    None: GROUP_SIZE only). Every bound stays certified; only tightness and cost change.
    Indices in the certificates refer to rows of ``points``.
    """
    for name, v, lo in (
        ("seed", seed, 0),
        ("exact_budget", exact_budget, 0),
        ("random_directions", random_directions, 1),
        ("local_steps", local_steps, 0),
    ):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < lo:
            raise ParameterError(name, f"must be an integer >= {lo}; got {v!r}")
    if target is not None and (
        isinstance(target, bool) or not isinstance(target, int | np.integer) or target < 0
    ):
        raise ParameterError("target", f"must be None or an integer >= 0; got {target!r}")
    P, Q = _prepare(points, queries)
    out = []
    for k, q in enumerate(Q):
        rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(k,)))
        out.append(
            _bracket_one(
                P,
                q,
                rng,
                int(exact_budget),
                int(random_directions),
                int(local_steps),
                bool(group_depths),
                None if target is None else int(target),
            )
        )
    return out


def depth_bounds(points, queries, **kwargs) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) int64 arrays with lower <= depth(q; X) <= upper for every query, both
    certified in exact arithmetic (:func:`depth_brackets`; same keyword arguments)."""
    br = depth_brackets(points, queries, **kwargs)
    return (
        np.array([b.lower for b in br], dtype=np.int64),
        np.array([b.upper for b in br], dtype=np.int64),
    )


def verify_bracket(points, query, bracket: Bracket) -> bool:
    """Re-check a bracket's certificates independently, without the float filter: the subsets
    are disjoint, each weight vector is an exact convex combination giving q (Fractions),
    len(subsets) <= lower (the excess only with ``subset_enumeration``, whose level-by-level
    certificates are not stored), for ``group_depths`` the groups partition the points and their
    exact depths (recomputed with ``halfspace_depth``) sum to lower, and the direction's exact
    count (Fractions) is ``upper``. Works in the caller's coordinates (scaling-invariant)."""
    P = as_points(points, "points")
    q = as_points(query, "query", dim=P.shape[1])[0]
    seen: set[int] = set()
    qf = [_fr(v) for v in q]
    for s, w in zip(bracket.subsets, bracket.weights, strict=True):
        if seen & set(s) or len(s) != len(w) or not s:
            return False
        seen |= set(s)
        if any(v < 0 for v in w) or sum(w, Fraction(0)) != 1:
            return False
        for k in range(P.shape[1]):
            if sum((wi * _fr(P[i, k]) for i, wi in zip(s, w)), Fraction(0)) != qf[k]:
                return False
    if bracket.lower_method == "group_depths":
        from .depth import halfspace_depth

        members = sorted(i for g in bracket.groups for i in g)
        if members != list(range(P.shape[0])):
            return False  # the groups must partition the points
        t = [int(halfspace_depth(P[list(g)], q[None, :])[0]) for g in bracket.groups]
        if t != list(bracket.group_depths) or sum(t) != bracket.lower:
            return False
    elif len(bracket.subsets) != bracket.lower and bracket.lower_method != "subset_enumeration":
        return False
    if len(bracket.subsets) > bracket.upper:
        return False
    if bracket.direction is None:
        return bracket.upper == P.shape[0] and len(seen) == P.shape[0]
    u = bracket.direction
    count = sum(1 for x in P if _exact_dot(u, x, q) >= 0)
    return count == bracket.upper_count == bracket.upper
