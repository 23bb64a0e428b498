"""The sweep result store: a directory holding a manifest and one Parquet file per cell.

Layout of ``DIR``::

    sweep.json                 manifest (schema ppadrc.sweep_store/v1): the spec, every cell's
                               params, scenario and digest, seed, runs, and what produced the
                               results (ppadrc, numpy, kernel versions, code digest)
    cells/cell-000000.parquet  the runs of cell 0: one row per run
    cells/cell-000001.parquet  ...

A cell file is written whole, to a temporary name starting with ``.`` in ``cells/`` and then
renamed (atomic on POSIX), so a file under its final name is always complete: a sweep killed at
any moment leaves finished cells intact and never a half-written one under a cell's name (stale
temporary files are removed when the sweep resumes; Parquet readers ignore ``.``-files). Each file
carries its cell's index and digest in its schema metadata and is checked against the manifest
when read. Resuming with a different spec, seed, run count or code is a ParameterError naming
``out`` (nothing is overwritten).

Why Parquet (pyarrow): the results are a table (runs × columns) and load as a pandas table
directly; a cell is one self-describing file with a checksum-bearing footer (a truncated file
does not read as a shorter one); no fixed array shape is needed across cells. Columns of a cell
file: ``run`` (int64), ``xi_0`` .. ``xi_{d-1}`` (the final value ξ = mean over the normal agents
of x_i(T), float64), ``disagreement`` (max_ij ‖x_i(T) − x_j(T)‖), ``n_approx`` (rounding-level
centerpoints, README F2) and ``max_violation``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..errors import ParameterError
from ..io import atomic_write_text, dumps

MANIFEST_SCHEMA = "ppadrc.sweep_store/v1"
META_KEY = b"ppadrc.cell"


def require_scale(command: str = "ppadrc sweep"):
    """(pyarrow, pyarrow.parquet, pandas) or ParameterError naming the ``scale`` extra."""
    try:
        import pandas
        import pyarrow
        import pyarrow.parquet as pq
    except ImportError:
        raise ParameterError(
            "scale",
            f"{command} needs pyarrow and pandas (and dask for --dask), which are not "
            "installed: pip install 'ppadrc[scale]'",
        ) from None
    return pyarrow, pq, pandas


def identity(spec) -> dict[str, Any]:
    """What a store must match to be resumed (compared on resume)."""
    from .. import dynamics
    from ..montecarlo import code_digest

    return {
        "schema": MANIFEST_SCHEMA,
        "seed": spec.seed,
        "runs": spec.runs,
        "cells": [
            {"index": c.index, "params": c.params, "digest": c.digest, "scenario": c.scenario}
            for c in spec.cells
        ],
        "ppadrc_version": __version__,
        "kernel_version": dynamics.KERNEL_VERSION,
        "numpy_version": np.__version__,
        "code_digest": code_digest(),
    }


class Store:
    """A sweep store at ``root`` (see the module docstring)."""

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root)
        self.cells_dir = self.root / "cells"
        self.manifest_path = self.root / "sweep.json"

    # ------------------------------------------------------------------ manifest
    def read_manifest(self) -> dict[str, Any]:
        if not self.manifest_path.is_file():
            raise ParameterError("out", f"{self.root} is not a sweep store (no sweep.json)")
        try:
            doc = json.loads(self.manifest_path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ParameterError("out", f"{self.manifest_path} is not readable ({exc})") from None
        if not isinstance(doc, dict) or doc.get("identity", {}).get("schema") != MANIFEST_SCHEMA:
            raise ParameterError("out", f"{self.manifest_path} is not a {MANIFEST_SCHEMA} manifest")
        return doc

    def open(self, spec) -> set[int]:
        """Create the store (or check that it holds this sweep) and return the indices of the
        cells already stored. Removes stale temporary files of an interrupted writer."""
        ident = identity(spec)
        if self.manifest_path.exists():
            old = self.read_manifest()["identity"]
            if old != ident:
                diff = sorted(k for k in ident if old.get(k) != ident[k])
                raise ParameterError(
                    "out",
                    f"{self.root} holds a different sweep or results of different code (differs "
                    f"in {diff}); resuming would mix results. Use another --out or delete it; "
                    "nothing was overwritten",
                )
        else:
            self.root.mkdir(parents=True, exist_ok=True)
            import pyarrow

            doc = {
                "identity": ident,
                "spec": spec.raw,
                "name": spec.name,
                "fields": spec.fields,
                "store": {"format": "parquet", "writer": f"pyarrow {pyarrow.__version__}"},
            }
            atomic_write_text(self.manifest_path, dumps(doc) + "\n")
        self.cells_dir.mkdir(parents=True, exist_ok=True)
        for p in self.cells_dir.glob(".cell-*"):
            p.unlink()
        return self.done({c.index: c.digest for c in spec.cells})

    # ------------------------------------------------------------------ cells
    def cell_path(self, index: int) -> Path:
        return self.cells_dir / f"cell-{index:06d}.parquet"

    def done(self, digests: dict[int, str]) -> set[int]:
        """Indices whose cell file exists, is readable Parquet and carries the expected digest
        (a file failing that is treated as not done and will be rewritten)."""
        _, pq, _ = require_scale()
        out = set()
        for i, dg in digests.items():
            p = self.cell_path(i)
            if not p.is_file():
                continue
            try:
                meta = pq.read_schema(p).metadata or {}
                info = json.loads(meta.get(META_KEY, b"{}"))
            except Exception:  # noqa: BLE001 - any unreadable file is simply not done
                continue
            if info.get("index") == i and info.get("digest") == dg:
                out.add(i)
        return out

    def write_cell(self, cell, arrays: dict[str, np.ndarray]) -> Path:
        """Write a cell's runs atomically (temp file in ``cells/`` + fsync + rename)."""
        pa, pq, _ = require_scale()
        xi = arrays["xi"]
        cols: dict[str, Any] = {"run": pa.array(arrays["run"].astype(np.int64))}
        for k in range(xi.shape[1]):
            cols[f"xi_{k}"] = pa.array(np.ascontiguousarray(xi[:, k]), type=pa.float64())
        cols["disagreement"] = pa.array(arrays["disagreement"], type=pa.float64())
        cols["n_approx"] = pa.array(arrays["n_approx"].astype(np.int64))
        cols["max_violation"] = pa.array(arrays["max_violation"], type=pa.float64())
        table = pa.table(cols)
        info = {"index": cell.index, "digest": cell.digest, "params": cell.params}
        table = table.replace_schema_metadata({META_KEY: json.dumps(info).encode()})
        final = self.cell_path(cell.index)
        tmp = self.cells_dir / f".cell-{cell.index:06d}.{os.getpid()}.tmp"
        try:
            pq.write_table(table, tmp)
            with open(tmp, "rb") as fh:
                os.fsync(fh.fileno())
            os.replace(tmp, final)
        except BaseException:
            if tmp.exists():
                tmp.unlink()
            raise
        return final

    def read_cell(self, index: int, digest: str | None = None):
        """The pyarrow Table of a stored cell (ParameterError naming ``out`` if it is not
        stored or does not belong to this manifest)."""
        _, pq, _ = require_scale()
        p = self.cell_path(index)
        if not p.is_file():
            raise ParameterError("out", f"cell {index} is not stored in {self.root}")
        table = pq.read_table(p)
        info = json.loads((table.schema.metadata or {}).get(META_KEY, b"{}"))
        if info.get("index") != index or (digest is not None and info.get("digest") != digest):
            raise ParameterError("out", f"{p} does not belong to the sweep in {self.root}")
        return table
