"""Sweep specifications (schema ``ppadrc.sweep/v1``): which scenario variants a sweep runs.

A spec is a JSON object::

    {"schema": "ppadrc.sweep/v1",
     "scenario": "paper-2d",               # preset name, path to a scenario JSON, or the object
     "runs": 200, "seed": 0,               # runs 0..R-1 of seed S in every cell
     "set":  {"step_size.gamma_l": 0.5, "step_size.gamma_m": 0.9},  # optional base overrides
     "grid": {"noise.scale": [0.5, 2.0], "step_size.value": [0.6, 0.8]},
     "random": {"n": 8, "seed": 1,
                "fields": {"noise.decay": {"uniform": [0.6, 0.9]}}},
     "chunk": 50}                          # optional: runs per job (results do not depend on it)

Fields are dotted paths into the scenario JSON (``ppadrc scenario show NAME``); an integer
component indexes a list (``initial_states.0.1``). Each path must exist in the scenario. ``grid``
is the Cartesian product of its value lists, in the order given; a key ``"a,b"`` links fields
(``"step_size.value,step_size.gamma_l": [[0.6, 0.6], [0.8, 0.8]]``). ``random`` draws ``n``
points with ``numpy.random.default_rng(seed)``: ``uniform [lo, hi]``, ``loguniform [lo, hi]``
(0 < lo), ``integers [lo, hi]`` (inclusive) or ``choice [v, ...]``. With both, every grid point
is combined with every random draw. Every cell's scenario is validated (the paper's constraints,
the dynamics' support) before anything runs; an error names the field and the cell.

All cells use runs 0..R-1 of the same seed S (common random numbers): two cells differ only by
their parameters, not by the draws. A run is a pure function of (scenario, seed, run index).
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import HypothesisViolation, ParameterError
from ..scenario import Scenario, load_scenario

SCHEMA = "ppadrc.sweep/v1"
SPEC_FIELDS = (
    "schema",
    "name",
    "description",
    "scenario",
    "runs",
    "seed",
    "set",
    "grid",
    "random",
    "chunk",
)
DISTRIBUTIONS = ("uniform", "loguniform", "integers", "choice")


@dataclass(frozen=True)
class Cell:
    """One scenario variant of a sweep: its index, the swept values (dotted path -> value), the
    scenario JSON, and a digest of (scenario, seed, runs)."""

    index: int
    params: dict[str, Any]
    scenario: dict[str, Any]
    digest: str

    def label(self) -> str:
        return ", ".join(f"{k}={json.dumps(v)}" for k, v in self.params.items())


@dataclass
class SweepSpec:
    raw: dict[str, Any]
    name: str
    base: dict[str, Any]
    runs: int
    seed: int
    chunk: int | None
    fields: list[str]
    cells: list[Cell]


# ----------------------------------------------------------------------------- dotted paths
def _split(path: Any, where: str) -> list[str]:
    if not isinstance(path, str) or not path or any(p == "" for p in path.split(".")):
        raise ParameterError(
            where, f"a field must be a dotted path like 'noise.scale'; got {path!r}"
        )
    return path.split(".")


def get_path(data: Any, path: str, where: str, scenario_name: str = "the scenario") -> Any:
    """The value at dotted ``path`` in ``data``; ParameterError naming ``where`` when a
    component does not exist."""
    cur = data
    done: list[str] = []
    for comp in _split(path, where):
        if isinstance(cur, dict):
            if comp not in cur:
                at = ".".join(done) or "the top level"
                raise ParameterError(
                    where,
                    f"{scenario_name} has no field {comp!r} at {at}; fields there: "
                    f"{sorted(cur)} (see `ppadrc scenario show`)",
                )
            cur = cur[comp]
        elif isinstance(cur, list):
            if not comp.isdigit() or int(comp) >= len(cur):
                raise ParameterError(
                    where,
                    f"{'.'.join(done)} is a list of {len(cur)} entries; {comp!r} is not an index "
                    f"in [0, {len(cur)})",
                )
            cur = cur[int(comp)]
        else:
            raise ParameterError(
                where, f"{'.'.join(done)} is a value ({cur!r}), it has no field {comp!r}"
            )
        done.append(comp)
    return cur


def set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set the (existing) dotted ``path`` of ``data`` to a deep copy of ``value``."""
    comps = path.split(".")
    cur: Any = data
    for comp in comps[:-1]:
        cur = cur[int(comp)] if isinstance(cur, list) else cur[comp]
    last = comps[-1]
    if isinstance(cur, list):
        cur[int(last)] = copy.deepcopy(value)
    else:
        cur[last] = copy.deepcopy(value)


# ----------------------------------------------------------------------------- parsing
def _int(spec: dict, key: str, default: Any, lo: int) -> Any:
    v = spec.get(key, default)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ParameterError(key, f"must be an int >= {lo}; got {v!r}")
    return v


def _read(spec: Any) -> tuple[dict[str, Any], Path | None]:
    if isinstance(spec, dict):
        return copy.deepcopy(spec), None
    p = Path(spec)
    if not p.is_file():
        raise ParameterError("spec", f"sweep spec file not found: {p}")
    try:
        return json.loads(p.read_text()), p.parent
    except json.JSONDecodeError as exc:
        raise ParameterError("spec", f"{p} is not valid JSON: {exc}") from None


def _base_scenario(ref: Any, spec_dir: Path | None) -> Scenario:
    if isinstance(ref, dict):
        return Scenario.from_json(ref)
    if not isinstance(ref, str) or not ref:
        raise ParameterError("scenario", f"must be a preset name, a path or an object; got {ref!r}")
    cand = Path(ref)
    if spec_dir is not None and not cand.is_absolute() and not cand.exists():
        alt = spec_dir / cand
        if alt.exists():
            ref = str(alt)
    return load_scenario(ref)


def _grid_points(grid: Any, base: dict, name: str) -> tuple[list[str], list[dict[str, Any]]]:
    if not isinstance(grid, dict):
        raise ParameterError("grid", f"must be an object of field -> list of values; got {grid!r}")
    if not grid:
        raise ParameterError("grid", "is empty: give at least one field with a list of values")
    fields: list[str] = []
    axes = []
    for key, values in grid.items():
        keys = [k.strip() for k in str(key).split(",")]
        where = f"grid.{key}"
        for k in keys:
            get_path(base, k, where, name)
            if k in fields:
                raise ParameterError(where, f"field {k!r} appears twice in the grid")
            fields.append(k)
        if not isinstance(values, list) or not values:
            raise ParameterError(where, f"needs a non-empty list of values; got {values!r}")
        if len(keys) > 1:
            for v in values:
                if not isinstance(v, list) or len(v) != len(keys):
                    raise ParameterError(
                        where, f"linked fields need lists of {len(keys)} values; got {v!r}"
                    )
            axes.append([dict(zip(keys, v)) for v in values])
        else:
            axes.append([{keys[0]: v} for v in values])
    points = []
    for combo in itertools.product(*axes):
        pt: dict[str, Any] = {}
        for part in combo:
            pt.update(part)
        points.append(pt)
    return fields, points


def _finite_pair(v: Any, where: str) -> tuple[float, float]:
    ok = (
        isinstance(v, list)
        and len(v) == 2
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v)
        and all(math.isfinite(x) for x in v)
    )
    if not ok or not v[0] <= v[1]:
        raise ParameterError(where, f"needs [lo, hi] with finite lo <= hi; got {v!r}")
    return float(v[0]), float(v[1])


def _random_points(rnd: Any, base: dict, name: str, taken: list[str]):
    if not isinstance(rnd, dict):
        raise ParameterError("random", f"must be an object with n, seed, fields; got {rnd!r}")
    unknown = sorted(set(rnd) - {"n", "seed", "fields"})
    if unknown:
        raise ParameterError(f"random.{unknown[0]}", "unknown field; allowed: n, seed, fields")
    n = rnd.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError("random.n", f"must be an int >= 1; got {n!r}")
    seed = rnd.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("random.seed", f"must be an int >= 0; got {seed!r}")
    fields = rnd.get("fields")
    if not isinstance(fields, dict) or not fields:
        raise ParameterError("random.fields", "is empty: give at least one field -> distribution")
    draws = []
    for path, dist in fields.items():
        where = f"random.fields.{path}"
        get_path(base, path, where, name)
        if path in taken:
            raise ParameterError(where, f"field {path!r} is also in the grid")
        if not isinstance(dist, dict) or len(dist) != 1 or next(iter(dist)) not in DISTRIBUTIONS:
            raise ParameterError(
                where, f"needs one of {{{', '.join(DISTRIBUTIONS)}: ...}}; got {dist!r}"
            )
        kind, arg = next(iter(dist.items()))
        if kind == "choice":
            if not isinstance(arg, list) or not arg:
                raise ParameterError(where, f"choice needs a non-empty list; got {arg!r}")
        else:
            lo, hi = _finite_pair(arg, where)
            if kind == "loguniform" and not lo > 0:
                raise ParameterError(where, f"loguniform needs 0 < lo; got {arg!r}")
            if kind == "integers" and (lo != int(lo) or hi != int(hi)):
                raise ParameterError(where, f"integers needs integer bounds; got {arg!r}")
        draws.append((path, kind, arg))
    rng = np.random.default_rng(seed)
    points = []
    for _ in range(n):
        pt: dict[str, Any] = {}
        for path, kind, arg in draws:
            if kind == "uniform":
                pt[path] = float(rng.uniform(arg[0], arg[1]))
            elif kind == "loguniform":
                pt[path] = float(math.exp(rng.uniform(math.log(arg[0]), math.log(arg[1]))))
            elif kind == "integers":
                pt[path] = int(rng.integers(int(arg[0]), int(arg[1]) + 1))
            else:
                pt[path] = copy.deepcopy(arg[int(rng.integers(len(arg)))])
        points.append(pt)
    return list(fields), points


def cell_digest(scenario: dict[str, Any], seed: int, runs: int) -> str:
    blob = json.dumps({"scenario": scenario, "seed": seed, "runs": runs}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _validate_cell(index: int, params: dict[str, Any], data: dict[str, Any]) -> Scenario:
    """The cell's Scenario, validated; errors name the field and the cell."""
    from .. import dynamics

    label = ", ".join(f"{k}={json.dumps(v)}" for k, v in params.items())
    try:
        sc = Scenario.from_json(data)
        dynamics.check_supported(sc)
        if not dynamics.graph_is_random(sc):
            dynamics.check_hypotheses(sc, dynamics.build_graphs(sc))
        return sc
    except ParameterError as exc:
        hint = ""
        if exc.parameter in ("step_size.value", "step_size.gamma_l", "step_size.gamma_m"):
            hint = (
                ' (γ_l <= γ <= γ_m: widen them with "set", e.g. "set": {"step_size.gamma_l": '
                '0.5, "step_size.gamma_m": 0.9}, or sweep them together with a linked key '
                '"step_size.value,step_size.gamma_l,step_size.gamma_m")'
            )
        raise ParameterError(
            exc.parameter, f"sweep cell {index} ({label}): {exc.message}{hint}"
        ) from None
    except HypothesisViolation as exc:
        msg, prefix = str(exc), f"{exc.parameter}: "
        if msg.startswith(prefix):
            msg = msg[len(prefix) :]
        raise HypothesisViolation(
            f"{exc.parameter or 'scenario'}: sweep cell {index} ({label}): {msg}",
            parameter=exc.parameter,
        ) from None


def load_spec(spec: dict[str, Any] | str | Path) -> SweepSpec:
    """Parse and validate a sweep spec (a dict or a JSON file) and every cell's scenario."""
    raw, spec_dir = _read(spec)
    if not isinstance(raw, dict):
        raise ParameterError("spec", f"must be a JSON object; got {type(raw).__name__}")
    if raw.get("schema") != SCHEMA:
        raise ParameterError("schema", f"expected {SCHEMA!r}; got {raw.get('schema')!r}")
    unknown = sorted(set(raw) - set(SPEC_FIELDS))
    if unknown:
        raise ParameterError(unknown[0], f"unknown field of the sweep spec; allowed: {SPEC_FIELDS}")
    if "scenario" not in raw:
        raise ParameterError("scenario", "missing: a preset name, a scenario file or an object")
    base_sc = _base_scenario(raw["scenario"], spec_dir)
    name = f"scenario {base_sc.name!r}"
    base = base_sc.to_json()
    sets = raw.get("set", {})
    if not isinstance(sets, dict):
        raise ParameterError("set", f"must be an object of field -> value; got {sets!r}")
    for path, value in sets.items():
        get_path(base, path, f"set.{path}", name)
        set_path(base, path, value)
    runs = _int(raw, "runs", base_sc.runs, 1)
    seed = _int(raw, "seed", 0, 0)
    chunk = _int(raw, "chunk", None, 1)
    if "grid" not in raw and "random" not in raw:
        raise ParameterError("grid", "the spec needs a 'grid' or a 'random' design (or both)")
    fields: list[str] = []
    grid_pts: list[dict[str, Any]] = [{}]
    if "grid" in raw:
        fields, grid_pts = _grid_points(raw["grid"], base, name)
    rand_pts: list[dict[str, Any]] = [{}]
    if "random" in raw:
        rfields, rand_pts = _random_points(raw["random"], base, name, fields)
        fields = fields + rfields
    cells = []
    for i, (g, r) in enumerate(itertools.product(grid_pts, rand_pts)):
        params = {**g, **r}
        data = copy.deepcopy(base)
        for path, value in params.items():
            set_path(data, path, value)
        js = _validate_cell(i, params, data).to_json()
        cells.append(Cell(i, params, js, cell_digest(js, seed, runs)))
    return SweepSpec(
        raw=raw,
        name=str(raw.get("name", base_sc.name)),
        base=base,
        runs=runs,
        seed=seed,
        chunk=chunk,
        fields=fields,
        cells=cells,
    )
