"""Input validation shared by the geometry and dynamics modules."""

from __future__ import annotations

import numpy as np

from .errors import ParameterError


def as_points(x, name: str = "points", *, min_rows: int = 1, dim: int | None = None) -> np.ndarray:
    """Return ``x`` as a finite float64 array of shape (n, d) or raise ParameterError."""
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(name, f"cannot be read as a float array ({exc})") from exc
    if arr.ndim == 1 and dim is not None and arr.shape[0] == dim:
        arr = arr[None, :]
    if arr.ndim != 2:
        raise ParameterError(name, f"must have shape (n, d); got shape {arr.shape}")
    if arr.shape[0] < min_rows:
        raise ParameterError(name, f"needs at least {min_rows} row(s); got {arr.shape[0]}")
    if arr.shape[1] < 1:
        raise ParameterError(name, "dimension d must be >= 1")
    if dim is not None and arr.shape[1] != dim:
        raise ParameterError(name, f"must have d = {dim} columns; got {arr.shape[1]}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ParameterError(name, f"contains NaN or inf (first at index {tuple(bad)})")
    return np.ascontiguousarray(arr)


def as_point_batch(x, name: str = "point_sets") -> np.ndarray:
    """Return ``x`` as a finite float64 array of shape (B, n, d) or raise ParameterError."""
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(name, f"cannot be read as a float array ({exc})") from exc
    if arr.ndim != 3:
        raise ParameterError(name, f"must have shape (B, n, d); got shape {arr.shape}")
    if arr.shape[1] < 1 or arr.shape[2] < 1:
        raise ParameterError(name, f"needs n >= 1 and d >= 1; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ParameterError(name, f"contains NaN or inf (first at index {tuple(bad)})")
    return np.ascontiguousarray(arr)


def check_seed(seed) -> int:
    """The master seed of a simulation: an int >= 0 (numpy SeedSequence entropy)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ParameterError("seed", f"must be an int >= 0; got {seed!r}")
    return int(seed)
