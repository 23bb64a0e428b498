"""The fault condition of Lemma 1 (eq. ``eq:neighbor``), as the paper prints it and as the
centerpoint algorithm in use can guarantee it.

The paper (Lemma 1):  n_{f_i}(t) < N_{f_i}(t) = |N_i^in(t)|/(d+1) for d = 2, 3 and
Ω(|N_i^in(t)|/d²) for d > 3, for every t >= 0 and every normal agent i. G(t) has no self loops
([M(t)]_ii = 1 - γ_i(t) and H(t) is zero on its diagonal), so i ∉ N_i^in(t) and s_i(t) is a
centerpoint of the in-neighbours' transmissions only.

Two readings of the set the centerpoint is computed on (its size m_i(t)):

* ``"paper"`` (``include_self=False``, the default everywhere): m = |N_i^in(t)|;
* ``"include_self"`` (a labelled variant): agent i adds its own y_i(t), m = |N_i^in(t)| + 1.

For every (t, i) two conditions are evaluated on m:

* the paper's bound in set-size form, for d = 2, 3 only: n_f < m/(d+1), strict and
  real-valued, i.e. (d+1)·n_f < m in integers (equivalently n_f < ceil(m/(d+1)));
* the algorithm's real guarantee, in every dimension: n_f < g(m, d), with g the proven depth of
  the centerpoint algorithm in use (``ppadrc.geometry.registry``). A point of depth > n_f lies
  in the hull of any m - n_f of the points, which is what the safety argument needs. For the
  exact algorithms in d = 2, 3, g(m, d) = ceil(m/(d+1)) and the two conditions coincide; for
  d > 3 (and d = 1) the paper gives no checkable bound, so only g is used.

The condition holds at (t, i) iff both hold. Separately, ``printed_ok`` reports the paper's
condition exactly as printed, n_f·(d+1) < |N_i^in(t)| without i (d = 2, 3; None otherwise);
under the paper reading it is implied by ``ok``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from ..errors import HypothesisViolation, ParameterError
from ._checks import as_adj_seq, check_bool, check_int, check_n_normal

__all__ = [
    "PAPER_FORM_DIMS",
    "READINGS",
    "FaultConditionReport",
    "FaultViolation",
    "Guarantee",
    "check_fault_condition",
    "condition_holds",
    "faulty_in_counts",
    "in_degrees",
    "reading_of",
]

#: g(m, d) -> int: proven depth of the centerpoint of m points in R^d (see
#: ``ppadrc.geometry.registry``).
Guarantee = Callable[[int, int], int]

#: dimensions for which the paper prints the bound |N_i^in(t)|/(d+1)
PAPER_FORM_DIMS = (2, 3)
READINGS = ("paper", "include_self")

#: how many violations a report lists (all are counted, and the arrays hold everything)
MAX_LISTED = 20


def reading_of(include_self: bool) -> str:
    """``"include_self"`` if agent i adds its own y_i(t) to its set, else ``"paper"``."""
    return "include_self" if include_self else "paper"


def resolve_guarantee(guarantee: Any) -> Guarantee:
    """Accept a callable g(m, d), an object with a ``guarantee`` attribute (a
    ``CenterpointAlgorithm``) or the name of a registered centerpoint algorithm."""
    if isinstance(guarantee, str):
        from ..geometry.registry import get_algorithm  # lazy: geometry is heavy

        return get_algorithm(guarantee).guarantee
    if not callable(guarantee) and callable(getattr(guarantee, "guarantee", None)):
        return guarantee.guarantee
    if not callable(guarantee):
        raise ParameterError("guarantee", f"must be a callable g(m, d) -> int; got {guarantee!r}")
    return guarantee


def guarantee_value(g: Guarantee, m: int, d: int) -> int:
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


def condition_holds(n_f: int, m: int, d: int, g: int) -> bool:
    """The fault condition at one (t, i): n_f < g and, for d = 2, 3, (d+1)·n_f < m."""
    return n_f < g and (d not in PAPER_FORM_DIMS or (d + 1) * n_f < m)


def faulty_in_counts(adj_seq: Any, n_normal: int) -> np.ndarray:
    """n_fi(t): number of faulty in-neighbours of each normal agent. Int array (T, n̄)."""
    arr = as_adj_seq(adj_seq)
    nb = check_n_normal(n_normal, arr.shape[-1])
    return np.count_nonzero(arr[:, :nb, nb:], axis=-1).astype(np.int64)


def in_degrees(adj_seq: Any, n_normal: int) -> np.ndarray:
    """|N_i^in(t)| (normal and faulty in-neighbours, never i itself) of each normal agent.
    Int array (T, n̄)."""
    arr = as_adj_seq(adj_seq)
    nb = check_n_normal(n_normal, arr.shape[-1])
    return np.count_nonzero(arr[:, :nb, :], axis=-1).astype(np.int64)


@dataclass(frozen=True)
class FaultViolation:
    """One (t, i) where the fault condition fails.

    n_f = n_fi(t); n_in = |N_i^in(t)|; m = size of the centerpoint's set (n_in + [include_self]);
    g = g(m, d); paper_form: whether (d+1)·n_f < m (None for d ∉ {2, 3}); algorithm: whether
    n_f < g."""

    t: int
    i: int
    n_f: int
    n_in: int
    m: int
    g: int
    paper_form: bool | None
    algorithm: bool

    def to_json(self) -> dict[str, Any]:
        return {
            "t": self.t,
            "i": self.i,
            "n_f": self.n_f,
            "n_in": self.n_in,
            "m": self.m,
            "g": self.g,
            "paper_form": self.paper_form,
            "algorithm": self.algorithm,
        }


@dataclass(frozen=True)
class FaultConditionReport:
    """Evaluation of the fault condition for every round t and normal agent i (module doc).

    ok: the condition holds at every (t, i). printed_ok: the paper's condition as printed,
    (d+1)·n_f < |N_i^in| without i, at every (t, i) (None for d ∉ {2, 3}).
    min_margin: min over (t, i) of min(g - n_f, ceil(m/(d+1)) - n_f [d = 2, 3]), > 0 iff ok;
    min_margin_algorithm / min_margin_paper_form: the two parts separately (the latter None for
    d ∉ {2, 3}). violations: the first ``MAX_LISTED`` violating (t, i) in row-major order;
    n_violations counts them all. ``n_f``, ``n_in``, ``m``, ``g`` are the full (T, n̄) arrays.
    """

    ok: bool
    reading: str
    d: int
    include_self: bool
    n_normal: int
    horizon: int
    n_violations: int
    violations: tuple[FaultViolation, ...]
    min_margin: int
    min_margin_algorithm: int
    min_margin_paper_form: int | None
    printed_ok: bool | None
    n_printed_violations: int | None
    n_f: np.ndarray = field(repr=False, compare=False)
    n_in: np.ndarray = field(repr=False, compare=False)
    m: np.ndarray = field(repr=False, compare=False)
    g: np.ndarray = field(repr=False, compare=False)

    @property
    def paper_form_applies(self) -> bool:
        return self.d in PAPER_FORM_DIMS

    def describe(self) -> str:
        """The condition in words, with the reading."""
        size = "m = |N_i^in(t)|" + (" + 1 (i's own y_i(t))" if self.include_self else "")
        parts = []
        if self.paper_form_applies:
            parts.append(f"n_f*(d+1) < m (the paper's n_f < |N_i^in|/(d+1), d = {self.d})")
        parts.append("n_f < g(m, d) (the algorithm's guarantee)")
        return f"{self.reading} reading, {size}: " + " and ".join(parts)

    def to_json(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "reading": self.reading,
            "include_self": self.include_self,
            "condition": self.describe(),
            "d": self.d,
            "n_normal": self.n_normal,
            "horizon": self.horizon,
            "min_margin": self.min_margin,
            "min_margin_algorithm": self.min_margin_algorithm,
            "min_margin_paper_form": self.min_margin_paper_form,
            "printed_ok": self.printed_ok,
            "n_printed_violations": self.n_printed_violations,
            "n_violations": self.n_violations,
            "violations": [v.to_json() for v in self.violations],
        }

    def message(self) -> str:
        """One line naming the first violation (empty if ok)."""
        if self.ok:
            return ""
        v = self.violations[0]
        checks = []
        if v.paper_form is not None:
            checks.append(
                f"n_f*(d+1) = {v.n_f * (self.d + 1)} {'<' if v.paper_form else '>='} m = {v.m}"
            )
        checks.append(f"n_f = {v.n_f} {'<' if v.algorithm else '>='} g({v.m}, {self.d}) = {v.g}")
        return (
            f"too many faulty in-neighbours at {self.n_violations} (t, i) pair(s) "
            f"[{self.describe()}]; first: t={v.t}, i={v.i}: n_f = {v.n_f} of |N_i^in| = "
            f"{v.n_in} in-neighbours, m = {v.m}: " + ", ".join(checks)
        )

    def raise_if_violated(self) -> None:
        """Raise :class:`ppadrc.errors.HypothesisViolation` naming the first violation."""
        if not self.ok:
            raise HypothesisViolation("graph / faulty: " + self.message(), parameter="graph")


@njit(cache=True)
def _in_counts(arr, nb):
    """(n_f, |N_in|) of the normal agents, int64 (T, n̄) each."""
    horizon, n, _ = arr.shape
    n_f = np.zeros((horizon, nb), dtype=np.int64)
    n_in = np.zeros((horizon, nb), dtype=np.int64)
    for t in range(horizon):
        for i in range(nb):
            a = 0
            for j in range(nb):
                if arr[t, i, j]:
                    a += 1
            f = 0
            for j in range(nb, n):
                if arr[t, i, j]:
                    f += 1
            n_f[t, i] = f
            n_in[t, i] = a + f
    return n_f, n_in


def check_fault_condition(
    adj_seq: Any,
    n_normal: int,
    guarantee: Guarantee | Any,
    d: int,
    include_self: bool,
) -> FaultConditionReport:
    """Evaluate the fault condition of Lemma 1 for all t and i ∈ V̄ (module docstring).

    guarantee: g(m, d) -> int, the proven depth of the centerpoint algorithm actually in use
        (also accepted: a ``CenterpointAlgorithm`` or the name of a registered algorithm).
    include_self: the reading; with True agent i adds its own y_i(t): m = |N_i^in(t)| + 1.
    """
    arr = as_adj_seq(adj_seq)
    nb = check_n_normal(n_normal, arr.shape[-1])
    d = check_int(d, "d", minimum=1)
    include_self = check_bool(include_self, "include_self")
    return _fault_condition_unchecked(arr, nb, resolve_guarantee(guarantee), d, include_self)


def _fault_condition_unchecked(
    arr: np.ndarray, nb: int, g_fn: Guarantee, d: int, include_self: bool
) -> FaultConditionReport:
    n_f, n_in = _in_counts(arr, nb)
    m = n_in + int(include_self)
    values = np.flatnonzero(np.bincount(m.ravel()))  # the distinct set sizes
    lut = np.zeros(int(values.max()) + 1, dtype=np.int64)
    for key in values:
        lut[key] = guarantee_value(g_fn, int(key), d)
    g = lut[m]
    margin_alg = g - n_f
    alg_ok = margin_alg > 0
    if d in PAPER_FORM_DIMS:
        margin_paper = -(-m // (d + 1)) - n_f  # > 0 iff (d+1) n_f < m
        paper_ok = margin_paper > 0
        printed = (d + 1) * n_f < n_in
        printed_ok: bool | None = bool(printed.all())
        n_printed: int | None = int(np.count_nonzero(~printed))
        min_paper: int | None = int(margin_paper.min())
        ok_arr = alg_ok & paper_ok
    else:
        paper_ok = None
        printed_ok = n_printed = min_paper = None
        ok_arr = alg_ok
    bad = np.argwhere(~ok_arr)
    violations = tuple(
        FaultViolation(
            t=int(t),
            i=int(i),
            n_f=int(n_f[t, i]),
            n_in=int(n_in[t, i]),
            m=int(m[t, i]),
            g=int(g[t, i]),
            paper_form=None if paper_ok is None else bool(paper_ok[t, i]),
            algorithm=bool(alg_ok[t, i]),
        )
        for t, i in bad[:MAX_LISTED]
    )
    min_alg = int(margin_alg.min())
    return FaultConditionReport(
        ok=bad.shape[0] == 0,
        reading=reading_of(include_self),
        d=d,
        include_self=include_self,
        n_normal=nb,
        horizon=arr.shape[0],
        n_violations=int(bad.shape[0]),
        violations=violations,
        min_margin=min_alg if min_paper is None else min(min_alg, min_paper),
        min_margin_algorithm=min_alg,
        min_margin_paper_form=min_paper,
        printed_ok=printed_ok,
        n_printed_violations=n_printed,
        n_f=n_f,
        n_in=n_in,
        m=m,
        g=g,
    )
