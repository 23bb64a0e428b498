"""Communication networks of PP-ADRC: graph sequences, reachability and the fault condition.

Conventions (fixed; the dynamics kernel relies on them)
-------------------------------------------------------
* Agents are ``0 .. n-1``; the first ``n_normal`` (the paper's n̄) are normal (V̄), the rest are
  faulty (F).
* The graph G(t) of round t is a boolean adjacency matrix ``adj[t]`` of shape (n, n) with
  ``adj[t, i, j] = True`` iff j ∈ N_i^in(t), i.e. j sends to i at round t. In the paper's edge
  notation this is the edge (j, i) ∈ E(t), drawn j -> i (the direction information flows).
* There are no self loops (whether agent i also uses its own y_i(t) is an option of the
  dynamics, see ``include_self`` below).
* A graph sequence over a finite horizon T is a bool array of shape (T, n, n). Ḡ(t) is the
  subgraph induced on the normal agents, ``adj[t, :n̄, :n̄]`` (:func:`normal_subgraph`).
* Rows of faulty agents may be all False: faulty agents do not run the algorithm.

Rootedness and the direction of Definition 1
---------------------------------------------
Definition 1 of the paper asks for a vertex v such that every v' ≠ v has a path v' -> ... -> v
in the union graph. Read literally on the paper's edge set E(t) = {(j, i) : j ∈ N_i^in(t)}
(edges in the direction of information flow) this says "the values of every agent reach v",
which is *not* what consensus needs: for example the graph in which agents 1, 2 send to agent 0
and nobody sends to 1 or 2 satisfies it, yet x_1 and x_2 never move. The ergodicity argument of
Theorem 1 (backward products of M(t) with [M(t)]_ij > 0 iff j ∈ N̄_i^in(t) or i = j) needs the
converse: a root v whose values reach every agent, i.e. a directed spanning tree rooted at v
along sender -> receiver edges. That is Definition 1 read on the "listens-to" graph (edge i -> j
when i receives from j, the usual convention for a "globally reachable" vertex, where "v is
reachable from every vertex" means everybody listens to v, directly or indirectly).

All reachability functions therefore take ``orientation``:

* ``"root_to_all"`` (default): there is v with a sender -> receiver path from v to every other
  vertex (equivalently: in ``adj`` seen as edges i -> j for ``adj[i, j]``, v is reachable from
  every vertex). This is the condition the convergence proof uses.
* ``"all_to_root"``: Definition 1 applied literally to the sender -> receiver edges: there is v
  such that every other vertex has a path to v.

All generators in this module produce sequences whose relevant unions are strongly connected
(or, for :func:`star`, bidirectional by default), so they satisfy both readings.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ..errors import HypothesisViolation, ParameterError

__all__ = [
    "FaultConditionReport",
    "FaultViolation",
    "Orientation",
    "RepeatedReachability",
    "check_fault_condition",
    "complete_graph",
    "faulty_in_counts",
    "graph_sequence_from_json",
    "graph_sequence_to_json",
    "in_degrees",
    "is_rooted",
    "jointly_reachable",
    "normal_subgraph",
    "periodic_switching",
    "random_in_neighbourhoods",
    "repeatedly_reachable",
    "ring",
    "rooted_each_round",
    "star",
]

Orientation = Literal["root_to_all", "all_to_root"]
_ORIENTATIONS = ("root_to_all", "all_to_root")

#: g(m, d) -> int: proven depth of the centerpoint of m points in R^d (see
#: ``ppadrc.geometry.registry``). The fault condition is n_fi(t) < g(m_i(t), d).
Guarantee = Callable[[int, int], int]

JSON_FORMAT = "ppadrc.graph_sequence/v1"

# Above this size rootedness is decided through strongly connected components instead of the
# transitive closure by repeated squaring (O(n^3 log n)).
_CLOSURE_MAX_N = 64


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------


def _check_int(value: Any, name: str, *, minimum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ParameterError(name, f"must be an int; got {value!r}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ParameterError(name, f"must be >= {minimum}; got {value}")
    return value


def _check_orientation(orientation: str) -> str:
    if orientation not in _ORIENTATIONS:
        raise ParameterError("orientation", f"must be one of {_ORIENTATIONS}; got {orientation!r}")
    return orientation


def _as_bool_array(x: Any, name: str) -> np.ndarray:
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # pragma: no cover - numpy rarely raises here
        raise ParameterError(name, f"cannot be read as an array ({exc})") from exc
    if arr.dtype == np.bool_:
        return arr
    if arr.dtype.kind not in "iuf" or (arr.size and not np.all((arr == 0) | (arr == 1))):
        raise ParameterError(name, f"must be a boolean (or 0/1) array; got dtype {arr.dtype}")
    return arr.astype(bool)


def _as_adj(adj: Any, name: str = "adj") -> np.ndarray:
    """A single graph: bool (n, n), n >= 1, no self loops."""
    arr = _as_bool_array(adj, name)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ParameterError(name, f"must be a square (n, n) adjacency matrix; got {arr.shape}")
    if arr.shape[0] < 1:
        raise ParameterError(name, "needs at least one vertex")
    diag = np.flatnonzero(np.diagonal(arr))
    if diag.size:
        raise ParameterError(name, f"self loops are not allowed (agent {int(diag[0])})")
    return arr


def _as_adj_seq(adj_seq: Any, name: str = "adj_seq") -> np.ndarray:
    """A graph sequence: bool (T, n, n), T >= 1, n >= 1, no self loops."""
    arr = _as_bool_array(adj_seq, name)
    if arr.ndim != 3 or arr.shape[1] != arr.shape[2]:
        raise ParameterError(name, f"must have shape (T, n, n); got {arr.shape}")
    if arr.shape[0] < 1:
        raise ParameterError(name, "needs at least one round (T >= 1)")
    if arr.shape[1] < 1:
        raise ParameterError(name, "needs at least one agent (n >= 1)")
    loops = np.argwhere(np.diagonal(arr, axis1=1, axis2=2))
    if loops.size:
        t, i = (int(v) for v in loops[0])
        raise ParameterError(name, f"self loops are not allowed (round {t}, agent {i})")
    return arr


def _check_n_normal(n_normal: Any, n: int) -> int:
    n_normal = _check_int(n_normal, "n_normal", minimum=1)
    if n_normal > n:
        raise ParameterError("n_normal", f"n̄ = {n_normal} exceeds the number of agents n = {n}")
    return n_normal


def _resolve_guarantee(guarantee: Any) -> Guarantee:
    """Accept a callable g(m, d), an object with a ``guarantee`` attribute (a
    ``CenterpointAlgorithm``) or the name of a registered centerpoint algorithm."""
    if isinstance(guarantee, str):
        from .geometry.registry import get_algorithm  # lazy: geometry is optional here

        return get_algorithm(guarantee).guarantee
    if not callable(guarantee) and callable(getattr(guarantee, "guarantee", None)):
        return guarantee.guarantee
    if not callable(guarantee):
        raise ParameterError("guarantee", f"must be a callable g(m, d) -> int; got {guarantee!r}")
    return guarantee


def _guarantee_value(g: Guarantee, m: int, d: int) -> int:
    value = g(int(m), int(d))
    if isinstance(value, bool) or not isinstance(value, int | np.integer | float | np.floating):
        raise ParameterError("guarantee", f"g({m}, {d}) must return an int; got {value!r}")
    if isinstance(value, float | np.floating) and not float(value).is_integer():
        raise ParameterError(
            "guarantee",
            f"g({m}, {d}) = {value!r} is not an integer depth; return e.g. math.ceil(...) "
            "(n_f < x is equivalent to n_f < ceil(x) for integer n_f)",
        )
    return int(value)


def _guarantee_table(g: Guarantee, m_values: np.ndarray, d: int) -> dict[int, int]:
    return {int(m): _guarantee_value(g, int(m), d) for m in np.unique(m_values)}


# --------------------------------------------------------------------------------------------
# reachability (Definitions 1-2)
# --------------------------------------------------------------------------------------------


def _closure(adj: np.ndarray) -> np.ndarray:
    """Reflexive-transitive closure R of a (..., n, n) stack: R[..., i, j] iff there is a
    sender -> receiver path j -> ... -> i (a walk along adj[i, k], adj[k, l], ...)."""
    n = adj.shape[-1]
    r = (adj | np.eye(n, dtype=bool)).astype(np.float64)
    steps = 1
    while steps < n:
        r = np.minimum(r @ r, 1.0)
        steps *= 2
    return r > 0


def _rooted_from_closure(closure: np.ndarray, orientation: str) -> np.ndarray:
    if orientation == "root_to_all":
        # some column v with closure[:, v] all True: v reaches every i
        return np.any(np.all(closure, axis=-2), axis=-1)
    # some row v with closure[v, :] all True: every j reaches v
    return np.any(np.all(closure, axis=-1), axis=-1)


def _rooted_scc(adj: np.ndarray, orientation: str) -> bool:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    # csgraph edge (row, col) = (sender, receiver) = adj.T
    ncomp, labels = connected_components(csr_matrix(adj.T), directed=True, connection="strong")
    if ncomp == 1:
        return True
    recv, send = np.nonzero(adj)
    cross = labels[recv] != labels[send]
    if orientation == "root_to_all":
        # exactly one source component (no edge entering it from another component)
        has_in = np.zeros(ncomp, dtype=bool)
        has_in[labels[recv[cross]]] = True
        return int(np.count_nonzero(~has_in)) == 1
    has_out = np.zeros(ncomp, dtype=bool)
    has_out[labels[send[cross]]] = True
    return int(np.count_nonzero(~has_out)) == 1


def _rooted_unchecked(adj: np.ndarray, orientation: str) -> bool:
    if adj.shape[0] <= _CLOSURE_MAX_N:
        return bool(_rooted_from_closure(_closure(adj), orientation))
    return _rooted_scc(adj, orientation)


def is_rooted(adj_union: Any, *, orientation: Orientation = "root_to_all") -> bool:
    """Whether the graph ``adj_union`` (bool (n, n), ``adj[i, j]`` = edge j -> i) has a root.

    ``orientation="root_to_all"`` (default): some vertex v has a sender -> receiver path to every
    other vertex (a directed spanning tree rooted at v; what consensus needs).
    ``orientation="all_to_root"``: Definition 1 read literally on the sender -> receiver edges:
    some v is reached by a path v' -> ... -> v from every other v'. See the module docstring.
    A graph with a single vertex is rooted.
    """
    _check_orientation(orientation)
    return _rooted_unchecked(_as_adj(adj_union, "adj_union"), orientation)


def normal_subgraph(adj_seq: Any, n_normal: int) -> np.ndarray:
    """Ḡ(t): the subgraph induced on the normal agents 0..n̄-1.

    Accepts a single graph (n, n) or a sequence (T, n, n); returns a new bool array of shape
    (n̄, n̄) or (T, n̄, n̄).
    """
    arr = _as_bool_array(adj_seq, "adj_seq")
    if arr.ndim == 2:
        arr = _as_adj(arr, "adj_seq")
    else:
        arr = _as_adj_seq(arr, "adj_seq")
    nb = _check_n_normal(n_normal, arr.shape[-1])
    return arr[..., :nb, :nb].copy()


def _seq_for_reachability(adj_seq: Any, n_normal: int | None) -> np.ndarray:
    arr = _as_adj_seq(adj_seq)
    if n_normal is not None:
        nb = _check_n_normal(n_normal, arr.shape[-1])
        arr = arr[:, :nb, :nb]
    return arr


def rooted_each_round(
    adj_seq: Any, *, n_normal: int | None = None, orientation: Orientation = "root_to_all"
) -> np.ndarray:
    """Bool array (T,): whether each single graph (Ḡ(t) if ``n_normal`` is given) is rooted."""
    _check_orientation(orientation)
    arr = _seq_for_reachability(adj_seq, n_normal)
    return _rooted_rounds_unchecked(arr, orientation)


def _rooted_rounds_unchecked(arr: np.ndarray, orientation: str) -> np.ndarray:
    if arr.shape[-1] <= _CLOSURE_MAX_N:
        return _rooted_from_closure(_closure(arr), orientation)
    return np.array([_rooted_scc(a, orientation) for a in arr], dtype=bool)


def jointly_reachable(
    adj_seq: Any,
    start: int,
    stop: int,
    *,
    n_normal: int | None = None,
    orientation: Orientation = "root_to_all",
) -> bool:
    """Definition 1 for the window [start, stop): is ∪_{t=start}^{stop-1} G(t) rooted?

    With ``n_normal`` the check is done on the normal subgraphs Ḡ(t) (as in Theorem 1);
    without it, on the graphs as given. Requires 0 <= start < stop <= T.
    """
    _check_orientation(orientation)
    arr = _seq_for_reachability(adj_seq, n_normal)
    horizon = arr.shape[0]
    start = _check_int(start, "start", minimum=0)
    stop = _check_int(stop, "stop", minimum=0)
    if not start < stop <= horizon:
        raise ParameterError(
            "start" if start >= horizon else "stop",
            f"window [start, stop) = [{start}, {stop}) must satisfy 0 <= start < stop <= "
            f"T = {horizon}",
        )
    return _rooted_unchecked(np.any(arr[start:stop], axis=0), orientation)


@dataclass(frozen=True)
class RepeatedReachability:
    """Finite-horizon version of Definition 2 (repeatedly reachable graph sequence).

    windows: consecutive jointly reachable windows [T_j, T_{j+1}) with T_1 = 0, each within
        ``max_window``; the last one is tight (see :func:`repeatedly_reachable`).
    trailing: the incomplete window [T_{k+1}, T) left at the end, or None if the windows
        cover the whole horizon [0, T).
    horizon: T.  max_window: the required bound on window lengths (None = no bound).
    greedy: whether ``windows`` is (a prefix of) the greedy partition of shortest windows.
    """

    horizon: int
    windows: tuple[tuple[int, int], ...]
    trailing: tuple[int, int] | None
    max_window: int | None
    orientation: str = "root_to_all"
    greedy: bool = True

    @property
    def boundaries(self) -> tuple[int, ...]:
        """T_1 = 0 < T_2 < ... < T_{k+1}: window starts followed by the end of the last
        complete window (``(0,)`` if there is no complete window)."""
        if not self.windows:
            return (0,)
        return tuple(w[0] for w in self.windows) + (self.windows[-1][1],)

    @property
    def longest(self) -> int:
        """Length of the longest complete window (0 if there is none)."""
        return max((b - a for a, b in self.windows), default=0)

    @property
    def covered(self) -> bool:
        """True iff the complete windows partition the whole horizon [0, T)."""
        return self.trailing is None

    @property
    def ok(self) -> bool:
        """Covered, with every window <= max_window (the latter holds by construction)."""
        return self.covered and (self.max_window is None or self.longest <= self.max_window)

    def to_json(self) -> dict[str, Any]:
        return {
            "horizon": self.horizon,
            "orientation": self.orientation,
            "max_window": self.max_window,
            "ok": self.ok,
            "covered": self.covered,
            "boundaries": list(self.boundaries),
            "windows": [list(w) for w in self.windows],
            "n_windows": len(self.windows),
            "longest": self.longest,
            "trailing": None if self.trailing is None else list(self.trailing),
            "greedy": self.greedy,
        }


def _latest_rooted_starts(arr: np.ndarray, orientation: str) -> np.ndarray:
    """L[e] for e = 0..T: the largest s < e with ∪_{t=s}^{e-1} G(t) rooted, or -1.

    L is non-decreasing (a superset of a rooted graph is rooted), so a two-pointer sweep over a
    window edge-count matrix needs O(T) rootedness tests.
    """
    horizon = arr.shape[0]
    counts = np.zeros(arr.shape[1:], dtype=np.int64)
    latest = np.full(horizon + 1, -1, dtype=np.int64)
    s = 0
    for e in range(1, horizon + 1):
        counts += arr[e - 1]
        if latest[e - 1] < 0 and not _rooted_unchecked(counts > 0, orientation):
            continue
        while s + 1 < e:
            counts -= arr[s]
            if _rooted_unchecked(counts > 0, orientation):
                s += 1
            else:
                counts += arr[s]
                break
        latest[e] = s
    return latest


def _first_rooted_stops(latest: np.ndarray) -> np.ndarray:
    """F[s] for s = 0..T-1: the smallest e > s with ∪_{t=s}^{e-1} G(t) rooted (the stop of
    the *tight* window starting at s), or T + 1 if there is none. F is non-decreasing."""
    horizon = latest.size - 1
    first = np.full(horizon, horizon + 1, dtype=np.int64)
    s = 0
    for e in range(1, horizon + 1):
        while s <= latest[e]:
            first[s] = e
            s += 1
    return first


def repeatedly_reachable(
    adj_seq: Any,
    *,
    max_window: int | None = None,
    n_normal: int | None = None,
    orientation: Orientation = "root_to_all",
) -> RepeatedReachability:
    """Partition the horizon [0, T) into consecutive jointly reachable windows (Definition 2).

    A window [a, b) is *tight* if it is jointly reachable and no shorter [a, e), e < b, is.

    Without ``max_window``: the greedy partition 0 = T_1 < T_2 < ... where every window is
    tight (the shortest jointly reachable window from where the previous one ended). Greedy
    boundaries are the earliest possible (T_j^greedy <= T_j for every partition into jointly
    reachable windows, since a window containing a jointly reachable window is jointly
    reachable), so greedy decides the infinite-horizon question and gives the most complete
    windows. The rounds after the last greedy boundary form ``trailing``: an incomplete window,
    not jointly reachable on its own; it is reported (``covered`` / ``ok`` False), never merged
    into the previous window. (A partition with longer windows can occasionally end exactly at
    T where greedy leaves a tail; pass ``max_window`` to allow that within a bound.)

    With ``max_window = W``: covered iff there are 0 = T_1 < ... < T_{k+1} = T with every
    window jointly reachable and of length <= W and the last window tight (so an incomplete
    tail is not absorbed). Greedy is not optimal for this (e.g. rooted, empty, empty, rooted
    with W = 2: greedy gives [0,1), [1,4), yet [0,2), [2,4) is fine), so when the greedy
    partition does not cover the horizon within W a dynamic programme over boundaries returns a
    covering partition, or, if none exists, one ending at the furthest possible tight stop P,
    with [P, T) as ``trailing``. The greedy partition is returned whenever it is at least as
    good; ``greedy`` tells which was returned.

    With ``n_normal`` the normal subgraphs Ḡ(t) are used. Cost: O(T) rootedness tests.
    """
    _check_orientation(orientation)
    arr = _seq_for_reachability(adj_seq, n_normal)
    horizon = arr.shape[0]
    if max_window is not None:
        max_window = _check_int(max_window, "max_window", minimum=1)
    latest = _latest_rooted_starts(arr, orientation)
    first = _first_rooted_stops(latest)

    windows: list[tuple[int, int]] = []
    b = 0
    while b < horizon and first[b] <= horizon:
        windows.append((b, int(first[b])))
        b = int(first[b])
    greedy_trailing = None if b == horizon else (b, horizon)
    longest = max((w[1] - w[0] for w in windows), default=0)
    if max_window is None or (greedy_trailing is None and longest <= max_window):
        return RepeatedReachability(
            horizon, tuple(windows), greedy_trailing, max_window, orientation, greedy=True
        )
    bound = max_window

    # DP: reach[e] iff [0, e) splits into jointly reachable windows of length <= bound
    # (interior windows need not be tight). A window [s, e) is jointly reachable iff
    # s <= latest[e]; prefer the latest feasible s (shortest last window) for determinism.
    reach = np.zeros(horizon + 1, dtype=bool)
    reach[0] = True
    last_reach = np.zeros(horizon + 1, dtype=np.int64)  # largest s <= x with reach[s]
    pred = np.full(horizon + 1, -1, dtype=np.int64)
    for e in range(1, horizon + 1):
        hi = latest[e]
        if hi >= 0:
            s = int(last_reach[hi])
            if s >= e - bound:
                reach[e] = True
                pred[e] = s
        last_reach[e] = e if reach[e] else last_reach[e - 1]
    # furthest tight stop P = first[s] over reachable s with first[s] - s <= bound
    best_s, best_end = -1, 0
    for s in range(horizon):
        f = int(first[s])
        if reach[s] and f <= horizon and f - s <= bound and f > best_end:
            best_s, best_end = s, f
    bounded_greedy_end = 0
    for a, b_ in windows:
        if b_ - a > bound:
            break
        bounded_greedy_end = b_
    if best_end <= bounded_greedy_end:
        kept = tuple(w for w in windows if w[1] <= bounded_greedy_end)
        trailing = None if bounded_greedy_end == horizon else (bounded_greedy_end, horizon)
        return RepeatedReachability(horizon, kept, trailing, max_window, orientation, greedy=True)
    dp_windows: list[tuple[int, int]] = [(best_s, best_end)]
    e = best_s
    while e > 0:
        s = int(pred[e])
        dp_windows.append((s, e))
        e = s
    dp_windows.reverse()
    trailing = None if best_end == horizon else (best_end, horizon)
    return RepeatedReachability(
        horizon, tuple(dp_windows), trailing, max_window, orientation, greedy=False
    )


# --------------------------------------------------------------------------------------------
# fault condition (Lemma 1, eq. 'neighbor')
# --------------------------------------------------------------------------------------------


def faulty_in_counts(adj_seq: Any, n_normal: int) -> np.ndarray:
    """n_fi(t): number of faulty in-neighbours of each normal agent. Int array (T, n̄)."""
    arr = _as_adj_seq(adj_seq)
    nb = _check_n_normal(n_normal, arr.shape[-1])
    return np.count_nonzero(arr[:, :nb, nb:], axis=-1).astype(np.int64)


def in_degrees(adj_seq: Any, n_normal: int) -> np.ndarray:
    """|N_i^in(t)| (normal and faulty in-neighbours) of each normal agent. Int array (T, n̄)."""
    arr = _as_adj_seq(adj_seq)
    nb = _check_n_normal(n_normal, arr.shape[-1])
    return np.count_nonzero(arr[:, :nb, :], axis=-1).astype(np.int64)


@dataclass(frozen=True)
class FaultViolation:
    """One (t, i) with n_fi(t) >= g(m_i(t), d)."""

    t: int
    i: int
    n_f: int
    m: int
    g: int

    def to_json(self) -> dict[str, int]:
        return {"t": self.t, "i": self.i, "n_f": self.n_f, "m": self.m, "g": self.g}


@dataclass(frozen=True)
class FaultConditionReport:
    """Evaluation of n_fi(t) < g(m_i(t), d) for every round t and normal agent i.

    m_i(t) = |N_i^in(t)| + [include_self] is the size of the set the centerpoint is computed on.
    ``n_f``, ``m``, ``g`` are the full (T, n̄) int arrays; ``violations`` lists every violating
    (t, i) in row-major order; ``min_margin`` = min over (t, i) of g - n_f (> 0 iff ok).
    """

    ok: bool
    d: int
    include_self: bool
    n_normal: int
    horizon: int
    violations: tuple[FaultViolation, ...]
    min_margin: int
    n_f: np.ndarray = field(repr=False, compare=False)
    m: np.ndarray = field(repr=False, compare=False)
    g: np.ndarray = field(repr=False, compare=False)

    def to_json(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "d": self.d,
            "include_self": self.include_self,
            "n_normal": self.n_normal,
            "horizon": self.horizon,
            "n_violations": len(self.violations),
            "min_margin": self.min_margin,
            "violations": [v.to_json() for v in self.violations],
        }

    def raise_if_violated(self) -> None:
        """Raise :class:`ppadrc.errors.HypothesisViolation` naming the first violation."""
        if not self.ok:
            v = self.violations[0]
            raise HypothesisViolation(
                f"fault condition n_fi(t) < g(m_i(t), d) fails at {len(self.violations)} "
                f"(t, i) pair(s); first: t={v.t}, i={v.i}, n_f={v.n_f}, m={v.m}, g={v.g} "
                f"(d={self.d}, include_self={self.include_self})"
            )


def check_fault_condition(
    adj_seq: Any,
    n_normal: int,
    guarantee: Guarantee | Any,
    d: int,
    include_self: bool,
) -> FaultConditionReport:
    """Evaluate Lemma 1's condition n_fi(t) < g(m_i(t), d) for all t and i ∈ V̄.

    guarantee: g(m, d) -> int, the proven depth of the centerpoint algorithm actually in use
        (also accepted: a ``CenterpointAlgorithm`` or the name of a registered algorithm).
        The paper's N_fi(t) = |N_i^in(t)|/(d+1) corresponds to the exact centerpoint.
    include_self: whether agent i adds its own y_i(t) to the set; then m_i(t) = |N_i^in(t)| + 1.
    """
    arr = _as_adj_seq(adj_seq)
    nb = _check_n_normal(n_normal, arr.shape[-1])
    d = _check_int(d, "d", minimum=1)
    if not isinstance(include_self, bool | np.bool_):
        raise ParameterError("include_self", f"must be a bool; got {include_self!r}")
    include_self = bool(include_self)
    g_fn = _resolve_guarantee(guarantee)
    n_f = np.count_nonzero(arr[:, :nb, nb:], axis=-1).astype(np.int64)
    m = np.count_nonzero(arr[:, :nb, :], axis=-1).astype(np.int64) + int(include_self)
    table = _guarantee_table(g_fn, m, d)
    lut = np.zeros(int(m.max()) + 1, dtype=np.int64)
    for key, val in table.items():
        lut[key] = val
    g = lut[m]
    bad = np.argwhere(n_f >= g)
    violations = tuple(
        FaultViolation(t=int(t), i=int(i), n_f=int(n_f[t, i]), m=int(m[t, i]), g=int(g[t, i]))
        for t, i in bad
    )
    return FaultConditionReport(
        ok=not violations,
        d=d,
        include_self=include_self,
        n_normal=nb,
        horizon=arr.shape[0],
        violations=violations,
        min_margin=int(np.min(g - n_f)),
        n_f=n_f,
        m=m,
        g=g,
    )


# --------------------------------------------------------------------------------------------
# generators
# --------------------------------------------------------------------------------------------


def _repeat(adj: np.ndarray, horizon: int) -> np.ndarray:
    return np.broadcast_to(adj, (horizon, *adj.shape)).copy()


def complete_graph(n: int, T: int) -> np.ndarray:
    """Every agent sends to every other agent at every round. Bool (T, n, n)."""
    n = _check_int(n, "n", minimum=1)
    horizon = _check_int(T, "T", minimum=1)
    return _repeat(~np.eye(n, dtype=bool), horizon)


def ring(n: int, T: int, bidirectional: bool = False) -> np.ndarray:
    """Directed ring 0 -> 1 -> ... -> n-1 -> 0 (agent i sends to (i+1) mod n, i.e.
    ``adj[(i+1) % n, i]``); with ``bidirectional`` also i -> i-1. Bool (T, n, n).
    For n = 1 there are no edges."""
    n = _check_int(n, "n", minimum=1)
    horizon = _check_int(T, "T", minimum=1)
    adj = np.zeros((n, n), dtype=bool)
    if n > 1:
        idx = np.arange(n)
        adj[(idx + 1) % n, idx] = True
        if bidirectional:
            adj[(idx - 1) % n, idx] = True
    return _repeat(adj, horizon)


def star(
    n: int, T: int, center: int = 0, direction: Literal["both", "out", "in"] = "both"
) -> np.ndarray:
    """Star around ``center``. ``direction="out"``: the center sends to every leaf
    (``adj[leaf, center]``); ``"in"``: every leaf sends to the center (``adj[center, leaf]``);
    ``"both"`` (default): both. Bool (T, n, n).

    "out" is rooted (at the center) for ``orientation="root_to_all"``, "in" for
    ``orientation="all_to_root"``; "both" for either (n <= 2 is symmetric anyway)."""
    n = _check_int(n, "n", minimum=1)
    horizon = _check_int(T, "T", minimum=1)
    center = _check_int(center, "center", minimum=0)
    if center >= n:
        raise ParameterError("center", f"must be < n = {n}; got {center}")
    if direction not in ("both", "out", "in"):
        raise ParameterError("direction", f"must be 'both', 'out' or 'in'; got {direction!r}")
    adj = np.zeros((n, n), dtype=bool)
    leaves = np.array([k for k in range(n) if k != center], dtype=np.int64)
    if direction in ("both", "out"):
        adj[leaves, center] = True
    if direction in ("both", "in"):
        adj[center, leaves] = True
    return _repeat(adj, horizon)


def _faulty_block(
    faulty_edges: Any, n_normal: int, n_faulty: int, horizon: int, name: str = "faulty_edges"
) -> np.ndarray:
    """(T, n̄, n_faulty) bool: [t, i, f] iff faulty agent n̄+f sends to normal agent i."""
    if faulty_edges is None or (isinstance(faulty_edges, str) and faulty_edges == "none"):
        return np.zeros((horizon, n_normal, n_faulty), dtype=bool)
    if isinstance(faulty_edges, str):
        if faulty_edges == "all":
            return np.ones((horizon, n_normal, n_faulty), dtype=bool)
        raise ParameterError(
            name, f"must be None, 'none', 'all' or a bool array; got {faulty_edges!r}"
        )
    arr = _as_bool_array(faulty_edges, name)
    if arr.shape == (n_normal, n_faulty):
        return np.broadcast_to(arr, (horizon, n_normal, n_faulty)).copy()
    if arr.shape == (horizon, n_normal, n_faulty):
        return arr.copy()
    raise ParameterError(
        name,
        f"must have shape (n̄, n_faulty) = {(n_normal, n_faulty)} or (T, n̄, n_faulty) = "
        f"{(horizon, n_normal, n_faulty)}; got {arr.shape}",
    )


def periodic_switching(
    n_normal: int,
    n_faulty: int,
    T: int,
    *,
    period: int | None = None,
    base: Any = None,
    faulty_edges: Any = None,
    orientation: Orientation = "root_to_all",
) -> np.ndarray:
    """A periodic sequence whose normal subgraphs Ḡ(t) are never rooted on their own while
    every window of ``period`` consecutive rounds is jointly reachable (Definition 1), so the
    sequence is repeatedly reachable with T_{j+1} - T_j = period.

    base: (n̄, n̄) spanning structure among the normal agents, whose edges are dealt round-robin
        (row-major order of ``base``) into ``period`` pieces; round t uses piece t mod period.
        Default: the directed cycle 0 -> 1 -> ... -> n̄-1 -> 0 (strongly connected, so the union
        is rooted for both orientations; each piece has <= n̄-2 edges, so it is a union of paths
        with >= 2 components and no piece is rooted for either orientation).
    period: default 3 for n̄ = 3 and 2 for n̄ >= 4 (the smallest valid); needs n̄ >= 3.
    faulty_edges: which faulty agents send to which normal agents: None/"none" (no faulty
        links), "all", a bool array (n̄, n_faulty) used at every round, or (T, n̄, n_faulty).
        Faulty agents' own rows stay all False.

    Raises ParameterError if the union of ``base`` is not rooted or some piece is rooted.
    """
    nb = _check_int(n_normal, "n_normal", minimum=1)
    nf = _check_int(n_faulty, "n_faulty", minimum=0)
    horizon = _check_int(T, "T", minimum=1)
    _check_orientation(orientation)
    if base is None:
        if nb < 3:
            raise ParameterError(
                "n_normal",
                f"needs n̄ >= 3: with n̄ = {nb} every non-empty edge set among the normal agents "
                "is rooted (or the union cannot be)",
            )
        base_adj = np.zeros((nb, nb), dtype=bool)
        idx = np.arange(nb)
        base_adj[(idx + 1) % nb, idx] = True
        default_period = 3 if nb == 3 else 2
    else:
        base_adj = _as_adj(base, "base")
        if base_adj.shape != (nb, nb):
            raise ParameterError(
                "base", f"must have shape (n̄, n̄) = {(nb, nb)}; got {base_adj.shape}"
            )
        default_period = 2
    if period is None:
        period = default_period
    period = _check_int(period, "period", minimum=2)
    if not _rooted_unchecked(base_adj, orientation):
        raise ParameterError("base", "the union of the spanning structure is not rooted")
    recv, send = np.nonzero(base_adj)
    pieces = np.zeros((period, nb, nb), dtype=bool)
    k = np.arange(recv.size)
    pieces[k % period, recv, send] = True
    rooted = _rooted_rounds_unchecked(pieces, orientation)
    if np.any(rooted):
        raise ParameterError(
            "period",
            f"piece {int(np.flatnonzero(rooted)[0])} of {period} is rooted on its own; use a "
            "larger period (or another base)",
        )
    n = nb + nf
    out = np.zeros((horizon, n, n), dtype=bool)
    out[:, :nb, :nb] = pieces[np.arange(horizon) % period]
    out[:, :nb, nb:] = _faulty_block(faulty_edges, nb, nf, horizon)
    return out


def _random_subsets(
    rng: np.random.Generator,
    shape: tuple[int, ...],
    pool: int,
    sizes: np.ndarray,
    exclude_diag: bool,
) -> np.ndarray:
    """Bool (*shape, pool): uniformly random subsets of ``range(pool)`` of the given sizes
    (sizes has shape ``shape``). With ``exclude_diag`` (shape[-1] == pool) element i of row i is
    never chosen (sizes must then be <= pool - 1)."""
    keys = rng.random((*shape, pool))
    if exclude_diag:
        keys[..., np.arange(pool), np.arange(pool)] = 2.0  # last in every ordering
    order = np.argsort(keys, axis=-1, kind="stable")
    ranks = np.empty_like(order)
    np.put_along_axis(ranks, order, np.arange(pool), axis=-1)
    return ranks < sizes[..., None]


def random_in_neighbourhoods(
    n_normal: int,
    n_faulty: int,
    T: int,
    rng: np.random.Generator,
    *,
    d: int,
    guarantee: Guarantee | Any,
    include_self: bool,
    min_normal_in: int,
    max_normal_in: int | None = None,
    faulty_links: str | int = "all",
    require_rooted_each_round: bool = True,
    orientation: Orientation = "root_to_all",
    max_resample: int = 1000,
) -> np.ndarray:
    """The paper's Section VI set-up: random in-neighbourhoods re-drawn at every round.

    At every round t each normal agent i gets

    * normal in-neighbours N̄_i^in(t): a uniformly random subset of the other normal agents whose
      size is uniform on the admissible sizes in [min_normal_in, max_normal_in] (default
      max_normal_in = n̄ - 1);
    * faulty in-neighbours: ``faulty_links="all"`` (every faulty agent, the paper's 2-D case),
      ``"one_random"`` (one uniformly chosen faulty agent, the paper's 3-D case; none if
      n_faulty = 0) or an int k (k distinct random faulty agents).

    A size is admissible iff the fault condition n_fi(t) < g(m_i(t), d) holds with
    m_i(t) = |N̄_i^in(t)| + n_fi(t) + [include_self]. Since n_fi(t) is fixed by
    ``faulty_links``, drawing a size uniformly and redrawing until the condition holds is the
    same distribution as drawing uniformly from the admissible sizes, which is what is done.
    If ``require_rooted_each_round``, every round whose Ḡ(t) is not rooted (``orientation``) is
    redrawn from ``rng`` (at most ``max_resample`` passes).

    Deterministic given the state of ``rng``. Returns bool (T, n, n), n = n̄ + n_faulty; the
    rows of faulty agents are all False. Raises ParameterError when the condition cannot be met
    at all (no admissible size) or rootedness is impossible / not reached.
    """
    nb = _check_int(n_normal, "n_normal", minimum=1)
    nf = _check_int(n_faulty, "n_faulty", minimum=0)
    horizon = _check_int(T, "T", minimum=1)
    if not isinstance(rng, np.random.Generator):
        raise ParameterError("rng", f"must be a numpy.random.Generator; got {type(rng).__name__}")
    d = _check_int(d, "d", minimum=1)
    if not isinstance(include_self, bool | np.bool_):
        raise ParameterError("include_self", f"must be a bool; got {include_self!r}")
    include_self = bool(include_self)
    _check_orientation(orientation)
    max_resample = _check_int(max_resample, "max_resample", minimum=0)
    g_fn = _resolve_guarantee(guarantee)
    lo = _check_int(min_normal_in, "min_normal_in", minimum=0)
    hi = nb - 1 if max_normal_in is None else _check_int(max_normal_in, "max_normal_in", minimum=0)
    if hi > nb - 1:
        raise ParameterError("max_normal_in", f"must be <= n̄ - 1 = {nb - 1}; got {hi}")
    if lo > hi:
        raise ParameterError(
            "min_normal_in", f"must be <= max_normal_in = {hi} (n̄ - 1 = {nb - 1}); got {lo}"
        )

    if isinstance(faulty_links, str):
        if faulty_links == "all":
            k_f = nf
        elif faulty_links == "one_random":
            k_f = min(1, nf)
        else:
            raise ParameterError(
                "faulty_links", f"must be 'all', 'one_random' or an int; got {faulty_links!r}"
            )
    else:
        k_f = _check_int(faulty_links, "faulty_links", minimum=0)
        if k_f > nf:
            raise ParameterError("faulty_links", f"k = {k_f} exceeds n_faulty = {nf}")

    sizes = np.arange(lo, hi + 1)
    g_vals = np.array([_guarantee_value(g_fn, int(k) + k_f + include_self, d) for k in sizes])
    admissible = sizes[k_f < g_vals]
    if admissible.size == 0:
        detail = ", ".join(
            f"g({int(k) + k_f + include_self}, {d}) = {int(gv)}" for k, gv in zip(sizes, g_vals)
        )
        raise ParameterError(
            "min_normal_in",
            f"the fault condition n_f < g(m, d) cannot hold: each normal agent has n_f = {k_f} "
            f"faulty in-neighbours and {lo}..{hi} normal ones (include_self={include_self}), "
            f"but {detail}; raise min/max_normal_in or n̄, or use fewer faulty links",
        )
    if require_rooted_each_round and nb > 1 and admissible.max() == 0:
        raise ParameterError(
            "min_normal_in",
            "the only admissible number of normal in-neighbours is 0, so Ḡ(t) cannot be rooted",
        )

    def draw_normal(rounds: int) -> np.ndarray:
        size = admissible[rng.integers(0, admissible.size, size=(rounds, nb))]
        return _random_subsets(rng, (rounds, nb), nb, size, exclude_diag=True)

    normal = draw_normal(horizon)
    if require_rooted_each_round and nb > 1:
        bad = np.flatnonzero(~_rooted_rounds_unchecked(normal, orientation))
        passes = 0
        while bad.size:
            if passes >= max_resample:
                raise ParameterError(
                    "require_rooted_each_round",
                    f"{bad.size} round(s) still not rooted after {max_resample} redraws; "
                    "raise min_normal_in or max_resample",
                )
            normal[bad] = draw_normal(bad.size)
            bad = bad[~_rooted_rounds_unchecked(normal[bad], orientation)]
            passes += 1

    if k_f == 0:
        faulty = np.zeros((horizon, nb, nf), dtype=bool)
    elif k_f == nf:
        faulty = np.ones((horizon, nb, nf), dtype=bool)
    else:
        faulty = _random_subsets(
            rng, (horizon, nb), nf, np.full((horizon, nb), k_f), exclude_diag=False
        )

    n = nb + nf
    out = np.zeros((horizon, n, n), dtype=bool)
    out[:, :nb, :nb] = normal
    out[:, :nb, nb:] = faulty
    return out


# --------------------------------------------------------------------------------------------
# JSON
# --------------------------------------------------------------------------------------------


def graph_sequence_to_json(adj_seq: Any) -> dict[str, Any]:
    """Compact JSON-able form: per round the list of edges [j, i] = (sender, receiver), i.e. the
    paper's (j, i) ∈ E(t) for j ∈ N_i^in(t) (``adj[t, i, j]``), sorted by receiver then sender.

    ``{"format": "ppadrc.graph_sequence/v1", "n": n, "T": T, "edge": "sender,receiver",
    "rounds": [[[j, i], ...], ...]}``
    """
    arr = _as_adj_seq(adj_seq)
    rounds: list[list[list[int]]] = []
    for a in arr:
        recv, send = np.nonzero(a)
        rounds.append([[int(j), int(i)] for i, j in zip(recv, send)])
    return {
        "format": JSON_FORMAT,
        "n": int(arr.shape[1]),
        "T": int(arr.shape[0]),
        "edge": "sender,receiver",
        "rounds": rounds,
    }


def graph_sequence_from_json(data: dict[str, Any] | str) -> np.ndarray:
    """Inverse of :func:`graph_sequence_to_json` (also accepts the JSON text). Returns bool
    (T, n, n). ``"format"``, ``"edge"`` and ``"T"`` are optional but checked when present."""
    if isinstance(data, str):
        try:
            data = json.loads(data)
        except json.JSONDecodeError as exc:
            raise ParameterError("graph_sequence", f"is not valid JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise ParameterError("graph_sequence", f"must be a JSON object; got {type(data).__name__}")
    if data.get("format", JSON_FORMAT) != JSON_FORMAT:
        raise ParameterError("graph_sequence.format", f"unsupported format {data['format']!r}")
    if data.get("edge", "sender,receiver") != "sender,receiver":
        raise ParameterError(
            "graph_sequence.edge", f"must be 'sender,receiver'; got {data['edge']!r}"
        )
    n = _check_int(data.get("n"), "graph_sequence.n", minimum=1)
    rounds = data.get("rounds")
    if not isinstance(rounds, Sequence) or isinstance(rounds, str) or not rounds:
        raise ParameterError("graph_sequence.rounds", "must be a non-empty list of edge lists")
    if "T" in data and _check_int(data["T"], "graph_sequence.T", minimum=1) != len(rounds):
        raise ParameterError(
            "graph_sequence.T", f"T = {data['T']} but {len(rounds)} round(s) are listed"
        )
    out = np.zeros((len(rounds), n, n), dtype=bool)
    for t, edges in enumerate(rounds):
        if not isinstance(edges, Sequence) or isinstance(edges, str):
            raise ParameterError(f"graph_sequence.rounds[{t}]", "must be a list of [j, i] edges")
        if len(edges) == 0:
            continue
        try:
            e = np.asarray(edges)
        except (TypeError, ValueError) as exc:
            raise ParameterError(f"graph_sequence.rounds[{t}]", f"malformed ({exc})") from exc
        if e.ndim != 2 or e.shape[1] != 2 or e.dtype.kind not in "iu":
            raise ParameterError(f"graph_sequence.rounds[{t}]", "edges must be [j, i] int pairs")
        if np.any((e < 0) | (e >= n)):
            raise ParameterError(f"graph_sequence.rounds[{t}]", f"agent index outside 0..{n - 1}")
        if np.any(e[:, 0] == e[:, 1]):
            raise ParameterError(f"graph_sequence.rounds[{t}]", "self loops are not allowed")
        out[t, e[:, 1], e[:, 0]] = True
    return out
