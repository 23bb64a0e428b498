"""Input validation shared by the modules of :mod:`ppadrc.network` (private)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from ..errors import ParameterError

Orientation = Literal["root_to_all", "all_to_root"]
ORIENTATIONS = ("root_to_all", "all_to_root")


def check_int(value: Any, name: str, *, minimum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ParameterError(name, f"must be an int; got {value!r}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ParameterError(name, f"must be >= {minimum}; got {value}")
    return value


def check_bool(value: Any, name: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise ParameterError(name, f"must be a bool; got {value!r}")
    return bool(value)


def check_orientation(orientation: Any) -> str:
    if orientation not in ORIENTATIONS:
        raise ParameterError("orientation", f"must be one of {ORIENTATIONS}; got {orientation!r}")
    return str(orientation)


def as_bool_array(x: Any, name: str) -> np.ndarray:
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:  # pragma: no cover - numpy rarely raises here
        raise ParameterError(name, f"cannot be read as an array ({exc})") from exc
    if arr.dtype == np.bool_:
        return arr
    if arr.dtype.kind not in "iuf" or (arr.size and not np.all((arr == 0) | (arr == 1))):
        raise ParameterError(name, f"must be a boolean (or 0/1) array; got dtype {arr.dtype}")
    return arr.astype(bool)


def as_adj(adj: Any, name: str = "adj") -> np.ndarray:
    """A single graph: bool (n, n), n >= 1, no self loops."""
    arr = as_bool_array(adj, name)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ParameterError(name, f"must be a square (n, n) adjacency matrix; got {arr.shape}")
    if arr.shape[0] < 1:
        raise ParameterError(name, "needs at least one vertex")
    diag = np.flatnonzero(np.diagonal(arr))
    if diag.size:
        raise ParameterError(name, f"self loops are not allowed (agent {int(diag[0])})")
    return arr


def as_adj_seq(adj_seq: Any, name: str = "adj_seq") -> np.ndarray:
    """A graph sequence: bool (T, n, n), T >= 1, n >= 1, no self loops."""
    arr = as_bool_array(adj_seq, name)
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


def check_n_normal(n_normal: Any, n: int) -> int:
    n_normal = check_int(n_normal, "n_normal", minimum=1)
    if n_normal > n:
        raise ParameterError("n_normal", f"n̄ = {n_normal} exceeds the number of agents n = {n}")
    return n_normal
