"""JSON form of graph sequences (``ppadrc.graph_sequence/v1``): per round the list of edges
[j, i] = (sender, receiver), i.e. the paper's (j, i) ∈ E(t) for j ∈ N_i^in(t)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import ParameterError
from ._checks import as_adj_seq, check_int

__all__ = ["JSON_FORMAT", "graph_sequence_from_json", "graph_sequence_to_json"]

JSON_FORMAT = "ppadrc.graph_sequence/v1"


def graph_sequence_to_json(adj_seq: Any) -> dict[str, Any]:
    """Compact JSON-able form: per round the list of edges [j, i] = (sender, receiver), i.e. the
    paper's (j, i) ∈ E(t) for j ∈ N_i^in(t) (``adj[t, i, j]``), sorted by receiver then sender.

    ``{"format": "ppadrc.graph_sequence/v1", "n": n, "T": T, "edge": "sender,receiver",
    "rounds": [[[j, i], ...], ...]}``
    """
    arr = as_adj_seq(adj_seq)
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
    n = check_int(data.get("n"), "graph_sequence.n", minimum=1)
    rounds = data.get("rounds")
    if not isinstance(rounds, Sequence) or isinstance(rounds, str) or not rounds:
        raise ParameterError("graph_sequence.rounds", "must be a non-empty list of edge lists")
    if "T" in data and check_int(data["T"], "graph_sequence.T", minimum=1) != len(rounds):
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
