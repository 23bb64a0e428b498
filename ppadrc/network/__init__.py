"""Communication networks of PP-ADRC: graph sequences, reachability and the fault condition.

Modules (every public name is re-exported here, so ``network.repeatedly_reachable`` works):

* :mod:`.generators`      complete / ring / star / periodic switching / random in-neighbourhoods
* :mod:`.reachability`    rootedness, jointly and repeatedly reachable windows (Definitions 1-2)
* :mod:`.fault_condition` the fault condition of Lemma 1 (eq. ``eq:neighbor``), paper's reading
* :mod:`.serialize`       JSON form of graph sequences (``ppadrc.graph_sequence/v1``)
* :mod:`.from_scenario`   scenario -> graphs, and :func:`~.from_scenario.hypothesis_report`,
  the one evaluation of all graph hypotheses of a scenario

Conventions (fixed; the dynamics kernel relies on them)
-------------------------------------------------------
* Agents are ``0 .. n-1``; the first ``n_normal`` (the paper's n̄) are normal (V̄), the rest are
  faulty (F).
* The graph G(t) of round t is a boolean adjacency matrix ``adj[t]`` of shape (n, n) with
  ``adj[t, i, j] = True`` iff j ∈ N_i^in(t), i.e. j sends to i at round t. In the paper's edge
  notation this is the edge (j, i) ∈ E(t), drawn j -> i (the direction information flows).
* There are no self loops, as in the paper (i ∉ N_i^in(t)). Whether agent i also puts its own
  y_i(t) into its centerpoint set is the scenario's ``include_self`` (default False, the
  paper's reading; see :mod:`.fault_condition`).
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

from ._checks import ORIENTATIONS, Orientation
from .fault_condition import (
    PAPER_FORM_DIMS,
    READINGS,
    FaultConditionReport,
    FaultViolation,
    Guarantee,
    check_fault_condition,
    condition_holds,
    faulty_in_counts,
    in_degrees,
    reading_of,
)
from .generators import (
    complete_graph,
    default_period,
    periodic_switching,
    random_in_neighbourhoods,
    ring,
    star,
)
from .reachability import (
    RepeatedReachability,
    is_rooted,
    jointly_reachable,
    normal_subgraph,
    repeatedly_reachable,
    rooted_each_round,
)
from .serialize import JSON_FORMAT, graph_sequence_from_json, graph_sequence_to_json

__all__ = [
    "JSON_FORMAT",
    "ORIENTATIONS",
    "PAPER_FORM_DIMS",
    "READINGS",
    "FaultConditionReport",
    "FaultViolation",
    "Guarantee",
    "Orientation",
    "RepeatedReachability",
    "check_fault_condition",
    "complete_graph",
    "condition_holds",
    "default_period",
    "faulty_in_counts",
    "graph_sequence_from_json",
    "graph_sequence_to_json",
    "in_degrees",
    "is_rooted",
    "jointly_reachable",
    "normal_subgraph",
    "periodic_switching",
    "random_in_neighbourhoods",
    "reading_of",
    "repeatedly_reachable",
    "ring",
    "rooted_each_round",
    "star",
]
