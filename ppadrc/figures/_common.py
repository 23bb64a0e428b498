"""Shared machinery of the figure targets: lazy matplotlib, the simulation cache, results.

* :func:`require_matplotlib` imports matplotlib lazily (object-oriented API, no pyplot, no
  global backend switch) and raises :class:`~ppadrc.errors.ParameterError` naming the ``plots``
  extra when it is missing.
* :class:`Context` holds what every target shares: output directory, seed, run-count and
  iteration overrides, worker count, and a cache of simulations. A simulation is
  :func:`ppadrc.montecarlo.simulate` with its checkpoint in ``OUT/.cache/<name>-<digest>-s<seed>
  -r<runs>/``, so re-running a target (or another target on the same scenario) recomputes
  nothing, and an interrupted reproduction resumes.
* :class:`FigureResult` is what a target returns: the scenario(s), seed, runs and iterations it
  used, the numbers the paper reports beside ours, the ways ours differ and why, the files.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..scenario import Scenario, load_scenario

SCHEMA = "ppadrc.figure/v1"

#: colours close to the paper's description (blue agents, red faulty, green hull/mean, yellow C)
BLUE, RED, GREEN, YELLOW, GREY = "#1f5fbf", "#c62828", "#2e7d32", "#f9c80e", "#777777"
CASE_COLOURS = ("#1f77b4", "#d62728", "#2ca02c")


def require_matplotlib(command: str = "ppadrc reproduce"):
    """The matplotlib ``Figure`` class (3-D projection registered), or ParameterError naming the
    ``plots`` extra when matplotlib is not installed."""
    try:
        import matplotlib  # noqa: F401
        import mpl_toolkits.mplot3d  # noqa: F401  (registers projection="3d")
        from matplotlib.figure import Figure
    except ImportError:
        raise ParameterError(
            "plots",
            f"{command} needs matplotlib, which is not installed: pip install 'ppadrc[plots]'",
        ) from None
    return Figure


def number(quantity: str, ours: Any, paper: Any = None, note: str = "") -> dict[str, Any]:
    """One row of "the paper's value beside ours" (``paper`` None: the paper reports none)."""
    return {"quantity": quantity, "paper": paper, "ours": _plain(ours), "note": note}


def _plain(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return [_plain(v) for v in x.tolist()]
    if isinstance(x, list | tuple):
        return [_plain(v) for v in x]
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


def fmt(x: Any, digits: int = 3) -> str:
    """Compact text of a number / vector / bool / None for captions and tables."""
    if x is None:
        return "—"
    if isinstance(x, bool | np.bool_):
        return "yes" if x else "no"
    if isinstance(x, int | np.integer):
        return str(int(x))
    if isinstance(x, float | np.floating):
        v = float(x)
        if not math.isfinite(v):
            return str(v)
        if v != 0 and (abs(v) < 10**-(digits) or abs(v) >= 1e5):
            return f"{v:.{digits}g}"
        return f"{v:.{digits}f}"
    if isinstance(x, list | tuple | np.ndarray):
        return "(" + ", ".join(fmt(v, digits) for v in x) + ")"
    return str(x)


@dataclass
class FigureResult:
    """What a reproduce target returns (``to_json`` is the ``ppadrc.figure/v1`` record)."""

    name: str
    title: str
    paper_figure: str
    scenarios: list[dict[str, Any]]
    seed: int | None
    runs: int | None
    iterations: int | None
    numbers: list[dict[str, Any]] = field(default_factory=list)
    differences: list[str] = field(default_factory=list)
    files: dict[str, str] = field(default_factory=dict)
    status: str = "ok"
    wall_time_s: float = 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": SCHEMA,
            "name": self.name,
            "title": self.title,
            "paper_figure": self.paper_figure,
            "status": self.status,
            "scenarios": self.scenarios,
            "seed": self.seed,
            "runs": self.runs,
            "iterations": self.iterations,
            "numbers": self.numbers,
            "differences": self.differences,
            "files": self.files,
            "wall_time_s": round(self.wall_time_s, 3),
        }


def scenario_record(sc: Scenario, changes: dict[str, Any] | None = None) -> dict[str, Any]:
    return {"name": sc.name, "digest": sc.digest(), "changes": changes or {}}


@dataclass
class Context:
    """Settings shared by the targets of one reproduction, and its simulation cache.

    runs / iterations: None uses each scenario's own values (the paper's 1,000 runs × 1,000
    iterations); an override is stated on every figure it affects."""

    out: Path
    seed: int = 0
    runs: int | None = None
    iterations: int | None = None
    workers: int | None = None
    progress: bool = False
    _memo: dict[tuple, dict[str, np.ndarray]] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        from .._validate import check_seed

        self.out = Path(self.out)
        self.seed = check_seed(self.seed)
        for name in ("runs", "iterations", "workers"):
            v = getattr(self, name)
            if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v < 1):
                raise ParameterError(name, f"must be an int >= 1 (or omitted); got {v!r}")
        if self.runs is not None and self.runs < 2:
            raise ParameterError("runs", f"sample statistics need at least 2 runs; got {self.runs}")

    # ------------------------------------------------------------------ scenarios
    def scenario(self, name: str, **changes: Any) -> tuple[Scenario, dict[str, Any]]:
        """A preset with ``changes`` (and the iteration override) applied, and its record."""
        sc = load_scenario(name)
        ch = dict(changes)
        if self.iterations is not None:
            ch["iterations"] = self.iterations
        if ch:
            sc = sc.replace(**ch)
        return sc, scenario_record(sc, ch)

    def n_runs(self, sc: Scenario) -> int:
        return self.runs if self.runs is not None else sc.runs

    # ------------------------------------------------------------------ simulations
    def simulate(self, sc: Scenario, seed: int | None = None) -> dict[str, np.ndarray]:
        """``montecarlo.simulate`` of ``sc`` (runs 0..R-1 of ``seed``), cached on disk and in
        memory. Errors of the simulation (e.g. DegenerateInputError) propagate unchanged."""
        from ..montecarlo import simulate

        seed = self.seed if seed is None else seed
        R = self.n_runs(sc)
        key = (sc.digest(), seed, R)
        if key in self._memo:
            return self._memo[key]
        ck = self.out / ".cache" / f"{sc.name}-{sc.digest()}-s{seed}-r{R}"
        kw = dict(runs=R, seed=seed, workers=self.workers, progress=self.progress)
        try:
            res = simulate(sc, checkpoint_dir=ck, **kw)
        except ParameterError as exc:
            if exc.parameter != "out":
                raise
            # a cache written by other code (versions / code digest differ): ours to replace
            shutil.rmtree(ck, ignore_errors=True)
            res = simulate(sc, checkpoint_dir=ck, **kw)
        self._memo[key] = res
        return res

    def xi(self, sc: Scenario, seed: int | None = None) -> np.ndarray:
        """ξ per run: the mean over the normal agents of x_i(T), shape (R, d)."""
        return self.simulate(sc, seed)["finals"].mean(axis=1)


def caption_lines(res: FigureResult, extra: list[str] | None = None) -> list[str]:
    """The text every figure carries: scenario(s), seed, runs × iterations, and extra lines."""
    scs = _scenarios_text(res.scenarios)
    lines = [f"ppadrc reproduce --figure {res.name}  |  {res.paper_figure}"]
    if res.runs is not None:
        lines.append(
            f"scenario: {scs}  |  seed {res.seed}  |  {res.runs} runs × {res.iterations} "
            "iterations (paper: 1000 × 1000)"
        )
    elif scs:
        lines.append(f"data: {scs}  |  no simulation")
    return lines + list(extra or [])


def _scenarios_text(records: list[dict[str, Any]]) -> str:
    """``name [changes]`` per scenario; several variants of one preset that differ only in the
    noise (one per panel) are summarised as ``name × k noise cases (see panels)``."""
    if len(records) > 1 and len({r["name"] for r in records}) == 1:
        rest = [{k: v for k, v in r["changes"].items() if k != "noise"} for r in records]
        if all(x == rest[0] for x in rest):
            tail = "" if not rest[0] else " " + _changes_text(rest[0])
            return f"{records[0]['name']}{tail} × {len(records)} noise cases (see panels)"
    return ", ".join(
        r["name"] + ("" if not r["changes"] else " " + _changes_text(r["changes"])) for r in records
    )


def _changes_text(ch: dict[str, Any]) -> str:
    parts = []
    for k, v in ch.items():
        if isinstance(v, dict):
            parts.append(f"{k}=" + ",".join(f"{kk}:{vv}" for kk, vv in v.items()))
        else:
            parts.append(f"{k}={v}")
    return "[" + "; ".join(parts) + "]"


def new_figure(width: float, height: float, caption: list[str]):
    """A matplotlib Figure of ``width`` × ``height`` inches plus a band at the bottom holding
    the caption lines. Returns (figure, bottom) with ``bottom`` the figure fraction the axes
    must stay above."""
    Figure = require_matplotlib()
    band = 0.18 + 0.17 * len(caption)
    fig = Figure(figsize=(width, height + band))
    bottom = band / (height + band)
    fig.text(
        0.01,
        0.01,
        "\n".join(caption),
        fontsize=7.5,
        family="monospace",
        va="bottom",
        ha="left",
        color="#333333",
    )
    return fig, bottom


def save_figure(fig, out: Path, name: str) -> dict[str, str]:
    """Write ``name``.png (110 dpi) and ``name``.svg into ``out`` atomically (temp + rename);
    SVG ids are salted with the name, so the SVG does not change between identical runs."""
    import matplotlib

    out.mkdir(parents=True, exist_ok=True)
    files = {}
    for ext, kw in (("png", {"dpi": 110}), ("svg", {})):
        path = out / f"{name}.{ext}"
        fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{name}.", suffix=f".{ext}.tmp")
        os.close(fd)
        try:
            with matplotlib.rc_context({"svg.hashsalt": f"ppadrc-{name}"}):
                fig.savefig(
                    tmp, format=ext, metadata={"Date": None} if ext == "svg" else None, **kw
                )
            os.replace(tmp, path)
            readable(path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        files[ext] = str(path)
    return files


def readable(path: str | os.PathLike) -> None:
    """Give a file written through a temp file (mode 0600) the usual mode 0666 & ~umask."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, 0o666 & ~mask)


class Timer:
    def __init__(self) -> None:
        self.t0 = time.perf_counter()

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


# ---------------------------------------------------------------------- drawing helpers
def polygon_order(points: np.ndarray) -> np.ndarray:
    """Vertices of the 2-D convex hull of ``points`` in counter-clockwise order (drawing only;
    the geometry itself is computed by :mod:`ppadrc.geometry.hull`)."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=float)
    return pts[ConvexHull(pts).vertices]


def hull_faces(points: np.ndarray) -> list[np.ndarray]:
    """Triangles of the 3-D convex hull of ``points`` (drawing only)."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=float)
    return [pts[s] for s in ConvexHull(pts).simplices]


def draw_hull_2d(ax, points, *, colour, fill=False, alpha=0.25, label=None, lw=1.6, zorder=1):
    from matplotlib.patches import Polygon

    poly = polygon_order(points)
    ax.add_patch(
        Polygon(
            poly,
            closed=True,
            fill=fill,
            facecolor=colour if fill else "none",
            edgecolor=colour,
            alpha=alpha if fill else 1.0,
            lw=lw,
            label=label,
            zorder=zorder,
        )
    )


def draw_hull_3d(ax, points, *, colour, alpha=0.18, label=None, edge=None):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    coll = Poly3DCollection(
        hull_faces(points),
        facecolor=colour,
        edgecolor=edge or colour,
        alpha=alpha,
        linewidths=0.4,
        label=label,
    )
    ax.add_collection3d(coll)
    return coll


def draw_box(ax, low, high, *, colour=RED, label=None, alpha=0.15):
    """The faulty agents' message region (a box) in 2-D (filled) or 3-D (edges)."""
    low, high = np.asarray(low, float), np.asarray(high, float)
    if low.size == 2:
        from matplotlib.patches import Rectangle

        ax.add_patch(
            Rectangle(
                low,
                *(high - low),
                facecolor=colour,
                edgecolor=colour,
                alpha=alpha,
                label=label,
                zorder=0,
            )
        )
        return
    import itertools

    corners = np.array(list(itertools.product(*zip(low, high))))
    first = True
    for a, b in itertools.combinations(range(8), 2):
        if np.sum(corners[a] != corners[b]) == 1:
            ax.plot(
                *zip(corners[a], corners[b]), color=colour, lw=0.9, label=label if first else None
            )
            first = False


def set_equal_3d(ax, pts: np.ndarray) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-9) * 1.05
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))
