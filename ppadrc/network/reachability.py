"""Rootedness and reachability windows: Definitions 1-2 of the paper on graph sequences.

Definition 1 (jointly reachable): the union of G(T_j), ..., G(T_{j+1} - 1) has a root.
Definition 2 (repeatedly reachable): an infinite sequence 0 = T_1 < T_2 < ... cuts G(0), G(1),
... into consecutive jointly reachable windows. See the package docstring for the direction of
the paths (``orientation``) and the conventions on ``adj``.

Rootedness is decided by a numba "mother vertex" search in O(n²) per graph (any n); the window
sweep of :func:`repeatedly_reachable` costs O(T) such tests, so it is cheap enough to run on
every Monte Carlo run (well under a millisecond for T = 1000, n̄ = 8).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from ..errors import ParameterError
from ._checks import (
    Orientation,
    as_adj,
    as_adj_seq,
    as_bool_array,
    check_int,
    check_n_normal,
    check_orientation,
)

__all__ = [
    "RepeatedReachability",
    "is_rooted",
    "jointly_reachable",
    "normal_subgraph",
    "repeatedly_reachable",
    "rooted_each_round",
]


# --------------------------------------------------------------------------------------------
# numba kernels
# --------------------------------------------------------------------------------------------


@njit(cache=True)
def _visit(a, n, src, root_to_all, visited, stack):
    """Mark every vertex reachable from ``src`` through unvisited vertices. Edges: sender j ->
    receiver i iff a[i, j] > 0 (``root_to_all``), the reverse otherwise."""
    visited[src] = True
    stack[0] = src
    top = 1
    while top > 0:
        top -= 1
        u = stack[top]
        for w in range(n):
            if visited[w]:
                continue
            if root_to_all:
                edge = a[w, u] > 0
            else:
                edge = a[u, w] > 0
            if edge:
                visited[w] = True
                stack[top] = w
                top += 1


@njit(cache=True)
def _rooted_kernel(a, root_to_all, visited, stack):
    """Whether the graph ``a`` (n, n) has a root, by the mother-vertex argument: after a
    complete traversal the visited set is closed under successors, so the start vertex of the
    last traversal reaches every vertex iff some vertex does. O(n²)."""
    n = a.shape[0]
    for v in range(n):
        visited[v] = False
    last = 0
    for v in range(n):
        if not visited[v]:
            last = v
            _visit(a, n, v, root_to_all, visited, stack)
    for v in range(n):
        visited[v] = False
    _visit(a, n, last, root_to_all, visited, stack)
    for v in range(n):
        if not visited[v]:
            return False
    return True


@njit(cache=True)
def _rooted_rounds_kernel(arr, root_to_all):
    horizon, n, _ = arr.shape
    out = np.zeros(horizon, dtype=np.bool_)
    visited = np.zeros(n, dtype=np.bool_)
    stack = np.zeros(n, dtype=np.int64)
    for t in range(horizon):
        out[t] = _rooted_kernel(arr[t], root_to_all, visited, stack)
    return out


@njit(cache=True)
def _latest_rooted_starts_kernel(arr, root_to_all):
    """L[e] for e = 0..T: the largest s < e with ∪_{t=s}^{e-1} G(t) rooted, or -1.

    L is non-decreasing (a superset of a rooted graph is rooted), so a two-pointer sweep over a
    window edge-count matrix needs O(T) rootedness tests."""
    horizon, n, _ = arr.shape
    counts = np.zeros((n, n), dtype=np.int64)
    latest = np.full(horizon + 1, -1, dtype=np.int64)
    visited = np.zeros(n, dtype=np.bool_)
    stack = np.zeros(n, dtype=np.int64)
    s = 0
    for e in range(1, horizon + 1):
        for i in range(n):
            for j in range(n):
                if arr[e - 1, i, j]:
                    counts[i, j] += 1
        if latest[e - 1] < 0 and not _rooted_kernel(counts, root_to_all, visited, stack):
            continue
        while s + 1 < e:
            for i in range(n):
                for j in range(n):
                    if arr[s, i, j]:
                        counts[i, j] -= 1
            if _rooted_kernel(counts, root_to_all, visited, stack):
                s += 1
            else:
                for i in range(n):
                    for j in range(n):
                        if arr[s, i, j]:
                            counts[i, j] += 1
                break
        latest[e] = s
    return latest


@njit(cache=True)
def _bounded_cover_kernel(latest, bound):
    """reach[e] iff [0, e) splits into jointly reachable windows of length <= bound; pred[e] is
    the start of the last window of such a split (the latest possible start: shortest window).
    A window [s, e) is jointly reachable iff s <= latest[e]."""
    horizon = latest.size - 1
    reach = np.zeros(horizon + 1, dtype=np.bool_)
    reach[0] = True
    last_reach = np.zeros(horizon + 1, dtype=np.int64)  # largest s <= x with reach[s]
    pred = np.full(horizon + 1, -1, dtype=np.int64)
    for e in range(1, horizon + 1):
        hi = latest[e]
        if hi >= 0:
            s = last_reach[hi]
            if s >= e - bound:
                reach[e] = True
                pred[e] = s
        last_reach[e] = e if reach[e] else last_reach[e - 1]
    return reach, pred


@njit(cache=True)
def _greedy_kernel(first, bound):
    """Boundaries 0 = T_1 < T_2 < ... of the greedy tight windows (first[b] = tight stop from
    b), stopping at the first window longer than ``bound`` (bound <= 0: no bound)."""
    horizon = first.size
    out = np.empty(horizon + 1, dtype=np.int64)
    out[0] = 0
    k = 1
    b = 0
    while b < horizon and first[b] <= horizon:
        if bound > 0 and first[b] - b > bound:
            break
        b = first[b]
        out[k] = b
        k += 1
    return out[:k]


def _rooted_unchecked(adj: np.ndarray, orientation: str) -> bool:
    return bool(_rooted_rounds_kernel(adj[None], orientation == "root_to_all")[0])


def _rooted_rounds_unchecked(arr: np.ndarray, orientation: str) -> np.ndarray:
    return _rooted_rounds_kernel(np.ascontiguousarray(arr), orientation == "root_to_all")


# --------------------------------------------------------------------------------------------
# rootedness (Definition 1)
# --------------------------------------------------------------------------------------------


def is_rooted(adj_union: Any, *, orientation: Orientation = "root_to_all") -> bool:
    """Whether the graph ``adj_union`` (bool (n, n), ``adj[i, j]`` = edge j -> i) has a root.

    ``orientation="root_to_all"`` (default): some vertex v has a sender -> receiver path to every
    other vertex (a directed spanning tree rooted at v; what consensus needs).
    ``orientation="all_to_root"``: Definition 1 read literally on the sender -> receiver edges:
    some v is reached by a path v' -> ... -> v from every other v'. See the package docstring.
    A graph with a single vertex is rooted.
    """
    check_orientation(orientation)
    return _rooted_unchecked(as_adj(adj_union, "adj_union"), orientation)


def normal_subgraph(adj_seq: Any, n_normal: int) -> np.ndarray:
    """Ḡ(t): the subgraph induced on the normal agents 0..n̄-1.

    Accepts a single graph (n, n) or a sequence (T, n, n); returns a new bool array of shape
    (n̄, n̄) or (T, n̄, n̄).
    """
    arr = as_bool_array(adj_seq, "adj_seq")
    arr = as_adj(arr, "adj_seq") if arr.ndim == 2 else as_adj_seq(arr, "adj_seq")
    nb = check_n_normal(n_normal, arr.shape[-1])
    return arr[..., :nb, :nb].copy()


def _seq_for_reachability(adj_seq: Any, n_normal: int | None) -> np.ndarray:
    arr = as_adj_seq(adj_seq)
    if n_normal is not None:
        nb = check_n_normal(n_normal, arr.shape[-1])
        arr = arr[:, :nb, :nb]
    return np.ascontiguousarray(arr)


def rooted_each_round(
    adj_seq: Any, *, n_normal: int | None = None, orientation: Orientation = "root_to_all"
) -> np.ndarray:
    """Bool array (T,): whether each single graph (Ḡ(t) if ``n_normal`` is given) is rooted."""
    check_orientation(orientation)
    return _rooted_rounds_unchecked(_seq_for_reachability(adj_seq, n_normal), orientation)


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
    check_orientation(orientation)
    arr = _seq_for_reachability(adj_seq, n_normal)
    horizon = arr.shape[0]
    start = check_int(start, "start", minimum=0)
    stop = check_int(stop, "stop", minimum=0)
    if not start < stop <= horizon:
        raise ParameterError(
            "start" if start >= horizon else "stop",
            f"window [start, stop) = [{start}, {stop}) must satisfy 0 <= start < stop <= "
            f"T = {horizon}",
        )
    return _rooted_unchecked(np.any(arr[start:stop], axis=0), orientation)


# --------------------------------------------------------------------------------------------
# repeated reachability (Definition 2) on a finite horizon
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RepeatedReachability:
    """Finite-horizon evaluation of Definition 2 (repeatedly reachable graph sequence).

    boundaries: T_1 = 0 < T_2 < ... < T_{k+1}: the consecutive jointly reachable windows
        [T_j, T_{j+1}) (each of length <= ``max_window`` when a bound is given); ``(0,)`` if
        there is none.
    trailing: the rounds [T_{k+1}, T) after the last window, or None if the windows cover
        [0, T).
    horizon: T.  max_window: the bound W on window lengths (None = no bound).
    greedy: whether the windows are (a prefix of) the greedy partition into shortest windows.

    ``ok`` (see :func:`repeatedly_reachable` for the rule): with a bound W, the trailing rounds
    number fewer than W, i.e. G(0..T-1) is a prefix of an infinite sequence that is repeatedly
    reachable with windows of length <= W; without a bound, the greedy windows cover [0, T).
    """

    horizon: int
    boundaries: tuple[int, ...]
    trailing: tuple[int, int] | None
    max_window: int | None
    orientation: str = "root_to_all"
    greedy: bool = True

    @property
    def windows(self) -> tuple[tuple[int, int], ...]:
        """The windows [T_j, T_{j+1}) as (start, stop) pairs."""
        b = self.boundaries
        return tuple(zip(b[:-1], b[1:]))

    @property
    def n_windows(self) -> int:
        return len(self.boundaries) - 1

    @property
    def longest(self) -> int:
        """Length of the longest complete window (0 if there is none)."""
        b = np.asarray(self.boundaries)
        return int(np.diff(b).max()) if b.size > 1 else 0

    @property
    def trailing_length(self) -> int:
        """T - T_{k+1}: number of rounds after the last complete window."""
        return self.horizon - self.boundaries[-1]

    @property
    def covered(self) -> bool:
        """True iff the complete windows partition the whole horizon [0, T)."""
        return self.trailing is None

    @property
    def ok(self) -> bool:
        if self.max_window is None:
            return self.covered
        return self.longest <= self.max_window and self.trailing_length < self.max_window

    def to_json(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "horizon": self.horizon,
            "orientation": self.orientation,
            "max_window": self.max_window,
            "rule": (
                "trailing rounds after the last complete window < max_window"
                if self.max_window is not None
                else "greedy windows cover [0, T)"
            ),
            "covered": self.covered,
            "n_windows": self.n_windows,
            "longest": self.longest,
            "trailing": None if self.trailing is None else list(self.trailing),
            "trailing_length": self.trailing_length,
            "greedy": self.greedy,
        }


def _result(horizon, boundaries, max_window, orientation, greedy) -> RepeatedReachability:
    bounds = tuple(np.asarray(boundaries, dtype=np.int64).tolist())
    trailing = None if bounds[-1] == horizon else (bounds[-1], horizon)
    return RepeatedReachability(horizon, bounds, trailing, max_window, orientation, greedy)


def _first_rooted_stops(latest: np.ndarray) -> np.ndarray:
    """F[s] for s = 0..T-1: the smallest e > s with ∪_{t=s}^{e-1} G(t) rooted (the stop of
    the *tight* window starting at s), or T + 1 if there is none. (latest is non-decreasing.)"""
    horizon = latest.size - 1
    first = np.searchsorted(latest, np.arange(horizon), side="left")
    return np.minimum(first, horizon + 1).astype(np.int64)


def repeatedly_reachable(
    adj_seq: Any,
    *,
    max_window: int | None = None,
    n_normal: int | None = None,
    orientation: Orientation = "root_to_all",
) -> RepeatedReachability:
    """Cut the horizon [0, T) into consecutive jointly reachable windows (Definition 2).

    Without ``max_window``: the greedy partition 0 = T_1 < T_2 < ... into *tight* windows (each
    the shortest jointly reachable window from where the previous one ended). Greedy boundaries
    are the earliest possible, so greedy gives the most windows. The rounds after the last
    greedy boundary form ``trailing`` (never merged into the previous window); ``ok`` is
    ``covered`` (no trailing rounds). The paper's sequence is infinite and Definition 2 puts no
    bound on the windows, so without a bound no finite prefix can refute it: this strict
    reading is only a report. Hypothesis checks always pass a bound.

    With ``max_window = W`` (the finite-horizon rule): P is the furthest point such that
    [0, P) splits into jointly reachable windows of length <= W (windows need not be tight, as
    in Definition 2), found by a dynamic programme over the boundaries; [P, T) is ``trailing``.
    ``ok`` iff T - P < W: the incomplete trailing window is accepted only when it is shorter
    than the bound, because then one more round (e.g. a complete graph) could still close it
    within W. This is exact: ``ok`` iff G(0..T-1) is a prefix of some infinite sequence that
    is repeatedly reachable with all windows of length <= W (if T - P >= W, every split of
    every extension has a window longer than W or one that is not jointly reachable). The
    greedy windows are returned when they reach P; otherwise the programme's split (latest
    starts, i.e. shortest last windows) is, with ``greedy`` False.

    With ``n_normal`` the normal subgraphs Ḡ(t) are used (as in Theorem 1). Cost: O(T)
    rootedness tests of O(n²) each.
    """
    check_orientation(orientation)
    arr = _seq_for_reachability(adj_seq, n_normal)
    if max_window is not None:
        max_window = check_int(max_window, "max_window", minimum=1)
    return _repeatedly_reachable_unchecked(arr, max_window, orientation)


def _repeatedly_reachable_unchecked(
    arr: np.ndarray, max_window: int | None, orientation: str
) -> RepeatedReachability:
    horizon = arr.shape[0]
    latest = _latest_rooted_starts_kernel(arr, orientation == "root_to_all")
    first = _first_rooted_stops(latest)

    greedy = _greedy_kernel(first, 0 if max_window is None else max_window)
    if max_window is None:
        return _result(horizon, greedy, None, orientation, True)
    reach, pred = _bounded_cover_kernel(latest, max_window)
    furthest = int(np.flatnonzero(reach)[-1])
    if furthest == greedy[-1]:
        return _result(horizon, greedy, max_window, orientation, True)
    bounds = [furthest]
    while bounds[-1] > 0:
        bounds.append(int(pred[bounds[-1]]))
    return _result(horizon, bounds[::-1], max_window, orientation, False)
