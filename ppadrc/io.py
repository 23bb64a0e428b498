"""Reading arrays (.npy / .csv) and writing schema-versioned JSON reports (never pickle)."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ParameterError


def load_array(path: str | os.PathLike, name: str = "array") -> np.ndarray:
    """Load an (n, d) float array from ``.npy`` or ``.csv`` (comma-separated, '#' comments)."""
    p = Path(path)
    if not p.exists():
        raise ParameterError(name, f"file not found: {p}")
    try:
        if p.suffix.lower() == ".npy":
            arr = np.load(p, allow_pickle=False)
        elif p.suffix.lower() in (".csv", ".txt"):
            arr = np.loadtxt(p, delimiter=",", comments="#", ndmin=2)
        else:
            raise ParameterError(name, f"unsupported file type {p.suffix!r} (use .npy or .csv)")
    except ParameterError:
        raise
    except Exception as exc:  # noqa: BLE001 - report any reader failure as a parameter error
        raise ParameterError(name, f"cannot read {p}: {exc}") from exc
    return np.asarray(arr, dtype=np.float64)


class NonFiniteJSONError(ValueError):
    """A NaN or ±inf reached :func:`dumps`: strict JSON has no such values. Convert the value
    explicitly (e.g. :func:`finite_or_null` plus a note saying what null means)."""


def finite_or_null(x: Any) -> float | None:
    """``float(x)`` if finite, else None: the explicit conversion for JSON (strict JSON has no
    NaN/Infinity). Use it where a non-finite value is meaningful and document what null means."""
    v = float(x)
    return v if math.isfinite(v) else None


def to_jsonable(obj: Any, _path: str = "$") -> Any:
    """Convert numpy scalars/arrays (recursively) to plain JSON types.

    Raises :class:`NonFiniteJSONError` naming the path (e.g. ``$.rho``) of the first NaN/±inf:
    a non-finite float is never written silently."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v, f"{_path}.{k}") for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v, f"{_path}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist(), _path)
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        v = float(obj)
        if not math.isfinite(v):
            raise NonFiniteJSONError(
                f"{_path}: {v!r} is not valid JSON; convert it explicitly (finite_or_null)"
            )
        return v
    return obj


def dumps(obj: Any, indent: int | None = 2) -> str:
    """Strict JSON text of ``obj`` (``allow_nan=False``; NaN/±inf raise
    :class:`NonFiniteJSONError` naming where they are). ``indent=None``: one line."""
    return json.dumps(to_jsonable(obj), indent=indent, allow_nan=False)


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically (temp file + rename): never a half-written file."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_savez(path: str | os.PathLike, **arrays: np.ndarray) -> None:
    """``np.savez_compressed`` to ``path`` atomically."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp.npz")
    os.close(fd)
    try:
        np.savez_compressed(tmp, **arrays)
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
