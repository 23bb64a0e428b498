"""Loading a sweep store as pandas tables, and plotting it with one call.

* :func:`load` -- one row per cell: ``cell``, the swept fields (columns named by their dotted
  paths), ``status`` (``done`` / ``missing``), ``runs``, per dimension k ``mean_xi_k``,
  ``var_xi_k`` (ddof = 1) and ``se_xi_k`` (standard error of the mean), ``disagreement_max``,
  ``n_approx`` (rounding-level centerpoints), ``rho`` (Theorem 4; NaN where infinite) and
  ``mean_in_hull`` (is the sample mean of ξ in the normal agents' initial hull). Missing cells
  (a sweep still running or interrupted) have NaN statistics. ``df.attrs`` holds the spec and
  the swept fields.
* :func:`load_runs` -- one row per run: ``cell``, the swept fields, ``run``, ``xi_k``,
  ``disagreement``, ``n_approx``, ``max_violation``.
* :func:`plot` -- a column against a swept field, one line per value of a second field.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from .store import Store, require_scale


def _param_value(v: Any) -> Any:
    return v if isinstance(v, int | float | str | bool) or v is None else json.dumps(v)


def load_runs(path: str | Path):
    """The stored runs of every finished cell, one row per run (pandas DataFrame)."""
    _, _, pd = require_scale("ppadrc.sweep.load_runs")
    store = Store(path)
    man = store.read_manifest()
    cells = man["identity"]["cells"]
    done = store.done({c["index"]: c["digest"] for c in cells})
    frames = []
    for c in cells:
        if c["index"] not in done:
            continue
        df = store.read_cell(c["index"], c["digest"]).to_pandas()
        df.insert(0, "cell", c["index"])
        for j, (k, v) in enumerate(c["params"].items()):
            df.insert(1 + j, k, _param_value(v))
        frames.append(df)
    out = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame({"cell": []})
    out.attrs.update(spec=man["spec"], fields=man["fields"], dir=str(path))
    return out


def load(path: str | Path):
    """One row per cell with its statistics (see the module docstring)."""
    _, _, pd = require_scale("ppadrc.sweep.load")
    from ..geometry.hull import hull_contains
    from ..scenario import Scenario

    store = Store(path)
    man = store.read_manifest()
    cells = man["identity"]["cells"]
    done = store.done({c["index"]: c["digest"] for c in cells})
    rows = []
    for c in cells:
        sc = Scenario.from_json(c["scenario"])
        d = sc.dimension
        row: dict[str, Any] = {"cell": c["index"]}
        row.update({k: _param_value(v) for k, v in c["params"].items()})
        rho = sc.rho()
        row["rho"] = rho if math.isfinite(rho) else float("nan")
        if c["index"] in done:
            t = store.read_cell(c["index"], c["digest"]).to_pandas()
            xi = t[[f"xi_{k}" for k in range(d)]].to_numpy()
            mean = xi.mean(axis=0)
            var = xi.var(axis=0, ddof=1) if len(xi) > 1 else np.full(d, np.nan)
            row.update(status="done", runs=len(t))
            for k in range(d):
                row[f"mean_xi_{k}"] = float(mean[k])
                row[f"var_xi_{k}"] = float(var[k])
                row[f"se_xi_{k}"] = float(math.sqrt(var[k] / len(xi))) if len(xi) > 1 else math.nan
            row["disagreement_max"] = float(t["disagreement"].max())
            row["n_approx"] = int(t["n_approx"].sum())
            row["mean_in_hull"] = bool(hull_contains(sc.initial_states, mean[None, :])[0])
        else:
            row.update(status="missing", runs=0)
            for k in range(d):
                row[f"mean_xi_{k}"] = row[f"var_xi_{k}"] = row[f"se_xi_{k}"] = math.nan
            row.update(disagreement_max=math.nan, n_approx=pd.NA, mean_in_hull=pd.NA)
        rows.append(row)
    df = pd.DataFrame(rows)
    df.attrs.update(spec=man["spec"], fields=man["fields"], dir=str(path))
    return df


def plot(
    source,
    y: str,
    x: str | None = None,
    hue: str | None = None,
    *,
    ax=None,
    path: str | Path | None = None,
):
    """Plot column ``y`` of :func:`load` against the swept field ``x`` (default: the first
    swept field), one line per value of ``hue`` (default: the second swept field, if any);
    ``source`` is a store directory or a DataFrame from :func:`load`. Returns the matplotlib
    Axes; ``path`` also saves the figure (PNG/SVG/PDF by suffix). Needs the ``plots`` extra."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ParameterError(
            "plots", "ppadrc.sweep.plot needs matplotlib: pip install 'ppadrc[plots]'"
        ) from None
    df = load(source) if isinstance(source, str | Path) else source
    fields = list(df.attrs.get("fields", []))
    x = x if x is not None else (fields[0] if fields else None)
    if hue is None and len(fields) > 1:
        hue = next(f for f in fields if f != x)
    for name, col in (("x", x), ("y", y), ("hue", hue)):
        if col is not None and col not in df.columns:
            raise ParameterError(name, f"no column {col!r}; columns: {list(df.columns)}")
    if x is None:
        raise ParameterError("x", "the table has no swept field; name the x column")
    if ax is None:
        fig = Figure(figsize=(6.0, 4.0))
        ax = fig.add_subplot()
    data = df[df["status"] == "done"] if "status" in df.columns else df
    groups = [(None, data)] if hue is None else list(data.groupby(hue, sort=True))
    se = y.replace("mean_", "se_", 1) if y.startswith("mean_xi_") else None
    for key, g in groups:
        g = g.sort_values(x)
        label = None if hue is None else f"{hue} = {key}"
        if se is not None and se in g.columns:
            ax.errorbar(g[x], g[y], yerr=g[se], marker="o", capsize=2, label=label)
        else:
            ax.plot(g[x], g[y], marker="o", label=label)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if hue is not None:
        ax.legend(fontsize=8)
    if path is not None:
        ax.figure.savefig(path, dpi=110)
    return ax
