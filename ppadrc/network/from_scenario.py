"""From a scenario to its graph sequence, and the check of the theorems' graph hypotheses.

``build_graphs`` turns ``Scenario.graph`` (plain data) into G(0..T-1) (bool (T, n, n), see the
package docstring for the conventions); ``check_hypotheses`` checks the fault condition of
Lemma 1 (eq. ``eq:neighbor``) and repeated reachability (Definitions 1-2) on it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import HypothesisViolation, ParameterError
from ..geometry.registry import get_algorithm
from . import (
    check_fault_condition,
    complete_graph,
    graph_sequence_from_json,
    periodic_switching,
    random_in_neighbourhoods,
    repeatedly_reachable,
    ring,
    star,
)

if TYPE_CHECKING:
    from ..scenario import Scenario


def graph_is_random(sc: Scenario) -> bool:
    return sc.graph["kind"] == "random_in_neighbourhoods"


def build_graphs(sc: Scenario, rng: np.random.Generator | None = None) -> np.ndarray:
    """G(0..T-1) as bool (T, n, n) with adj[t, i, j] iff j ∈ N_i^in(t) (see ``network``)."""
    g = sc.graph
    kind = g["kind"]
    nb, nf, T, n = sc.n_normal, sc.n_faulty, sc.iterations, sc.n_agents
    alg = get_algorithm(sc.centerpoint)
    if kind == "random_in_neighbourhoods":
        if rng is None:
            raise ParameterError("rng", "random graphs need the run's graph stream")
        return random_in_neighbourhoods(
            nb,
            nf,
            T,
            rng,
            d=sc.dimension,
            guarantee=alg.guarantee,
            include_self=sc.include_self,
            min_normal_in=int(g.get("min_normal_in", 1)),
            max_normal_in=g.get("max_normal_in"),
            faulty_links=g.get("faulty_links", "all"),
            require_rooted_each_round=bool(g.get("require_rooted_each_round", True)),
        )
    if kind == "complete":
        adj = complete_graph(n, T)
    elif kind == "ring":
        adj = ring(n, T, bidirectional=bool(g.get("bidirectional", True)))
    elif kind == "star":
        adj = star(n, T, center=int(g.get("center", 0)))
    elif kind == "periodic_switching":
        adj = periodic_switching(
            nb, nf, T, period=g.get("period"), faulty_edges=g.get("faulty_edges", "all")
        )
    elif kind == "explicit":
        base = graph_sequence_from_json(g["sequence"])
        reps = -(-T // base.shape[0])
        adj = np.concatenate([base] * reps, axis=0)[:T]
        if adj.shape[1] != n:
            raise ParameterError("graph.sequence", f"has n = {adj.shape[1]}; scenario has n = {n}")
    else:  # pragma: no cover - validated by Scenario
        raise ParameterError("graph.kind", f"unknown {kind!r}")
    adj = np.array(adj, dtype=bool, copy=True)
    adj[:, nb:, :] = False  # faulty agents do not run the algorithm
    return adj


def check_hypotheses(sc: Scenario, adj: np.ndarray) -> None:
    """Fault condition with the algorithm's real guarantee, and repeated reachability of Ḡ(t).

    Raises HypothesisViolation (unless ``allow_violations``). Graphs from
    ``random_in_neighbourhoods`` satisfy both by construction (every round meets the fault
    condition and has a rooted Ḡ(t); see ``network``), so they are not re-checked per run."""
    if sc.allow_violations:
        return
    if graph_is_random(sc) and sc.graph.get("require_rooted_each_round", True):
        return
    alg = get_algorithm(sc.centerpoint)
    rep = check_fault_condition(adj, sc.n_normal, alg.guarantee, sc.dimension, sc.include_self)
    if not rep.ok:
        v = rep.violations[0]
        raise HypothesisViolation(
            f"graph: faulty in-neighbours beyond the guarantee of {sc.centerpoint!r}: at t={v.t} "
            f"agent {v.i} has n_f = {v.n_f} >= g({v.m}, {sc.dimension}) = {v.g} "
            f"({len(rep.violations)} violation(s)). Set allow_violations to run anyway."
        )
    if sc.n_normal > 1:
        rr = repeatedly_reachable(adj, n_normal=sc.n_normal)
        if not rr.windows:
            raise HypothesisViolation(
                "graph: the normal subgraph sequence has no jointly reachable window over the "
                "horizon (Definitions 1-2). Set allow_violations to run anyway."
            )
