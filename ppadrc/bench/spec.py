"""The benchmark specification as plain data (``ppadrc.bench_spec/v1``) and its validation.

A spec names the algorithms (registry names), the dimensions d, the set sizes n, the point
distributions, the number of timed repeats per cell and the master seed. Every point set of a
run is a pure function of (seed, distribution, d, n, repeat) (:mod:`ppadrc.bench.cases`), so two
runs of the same spec measure the same inputs.

Limits that keep a run bounded are data too, and each is reported when it skips a cell:

* ``depth_max_n[d]``: the largest n whose returned points get an exact depth evaluation
  (:func:`ppadrc.geometry.depth.halfspace_depth` costs O(n log n) per query in 2-D,
  O(n^{d-1} log n) for d >= 3 and is implemented for d <= 4 only); every other cell gets a
  certified bracket lower <= depth <= upper of each returned point instead
  (:func:`ppadrc.geometry.depth_bounds.depth_brackets`, exact when the two meet; its subset
  enumeration visits at most ``bounds_exact_budget`` subsets per point), with this reason.
* ``max_call_seconds``: once one call of an algorithm took longer than this at some n, the
  larger n of the same (algorithm, d, distribution) are probes: their warm-up and one timed
  repeat only (recorded as ``probe``, with the time that caused it), except across a registry
  entry's method switch (``exact``: ``exact.MAX_N[d]``, ``exact2d``: ``KERNEL_MAX_N``: the
  method above it has another cost, so the cell runs in full); the timed repeats of a cell stop
  once they used repeats * max_call_seconds.
* ``call_timeout``: a call still running after this many seconds is interrupted (SIGALRM, main
  thread only) and recorded as a timeout (the warm-up call of the first cell of an (algorithm,
  d), which may compile numba kernels, gets ``warmup_timeout``); larger n of the same
  (algorithm, d, distribution) are skipped.
* ``batch_size`` / ``batch_max_points`` / ``batch_seconds``: sets per batched call
  (``centerpoint_batch``), capped so that batch_size * n <= batch_max_points and the batch's
  estimated time (per-call median times sets) stays within batch_seconds.

* ``n_cap[d]``: the default grid's largest n per d (run time on this machine; ``--n`` on the
  command line clears it); larger cells are recorded as skipped with this reason.
  ``n_cap_algorithms[name][d]`` overrides it for one algorithm (the cheap ones run further).

A (algorithm, d) pair the registry refuses (d not in the algorithm's ``dims``) is not a cell of
that algorithm: it is recorded as ``not_applicable``, not as skipped.

These timing-dependent decisions only drop work, and every drop is recorded in the result.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from ..errors import ParameterError

SPEC_SCHEMA = "ppadrc.bench_spec/v2"
#: accepted on input: v1 specs (no n_cap_algorithms / bounds_exact_budget) read with defaults
SPEC_SCHEMAS = ("ppadrc.bench_spec/v1", SPEC_SCHEMA)

DISTRIBUTIONS = (
    "gaussian",
    "uniform",
    "moment",
    "clustered",
    "duplicates",
    "near_degenerate",
)

#: default largest n with an exact depth evaluation of the returned points, per d
DEFAULT_DEPTH_MAX_N = {1: 100_000, 2: 10_000, 3: 1_000, 4: 200}

#: default grid's largest n per d (keeps ``ppadrc bench`` with defaults within its time budget)
DEFAULT_N_CAP = {2: 10_000, 3: 1_000, 4: 100, 6: 1_000}

#: per-algorithm overrides of n_cap for the cheap algorithms (about 0.1-1 s per call at 10^4;
#: ``exact`` in 3-D / 4-D: 0.2-8 s, its large-n candidates certified by group depths)
DEFAULT_N_CAP_ALGORITHMS = {
    "exact": {3: 10_000, 4: 10_000},
    "median": {1: 10_000},
    "radon": {3: 10_000, 4: 10_000, 6: 10_000},
    "tverberg": {4: 1_000},
}


@dataclass(frozen=True)
class BenchSpec:
    """One benchmark run as data (see the module docstring).

    algorithms: registry names, or ``None`` for every registered algorithm.
    dims: the dimensions d.  ns: the set sizes n (each >= 1).
    distributions: names from ``DISTRIBUTIONS``.  repeats: timed calls per cell (>= 1), each on
    its own point set.  seed: master seed (non-negative int).
    alpha: family-wise level of the guarantee checks of randomized algorithms (Bonferroni over
    their cells).
    """

    algorithms: tuple[str, ...] | None = None
    dims: tuple[int, ...] = (1, 2, 3, 4, 6)
    ns: tuple[int, ...] = (10, 100, 1000, 10000)
    distributions: tuple[str, ...] = DISTRIBUTIONS
    repeats: int = 3
    seed: int = 0
    alpha: float = 0.01
    max_call_seconds: float = 1.0
    call_timeout: float = 10.0
    warmup_timeout: float = 180.0
    batch_size: int = 200
    batch_max_points: int = 20_000
    batch_seconds: float = 1.0
    depth_max_n: dict[int, int] = field(default_factory=lambda: dict(DEFAULT_DEPTH_MAX_N))
    n_cap: dict[int, int] = field(default_factory=lambda: dict(DEFAULT_N_CAP))
    n_cap_algorithms: dict[str, dict[int, int]] = field(
        default_factory=lambda: {k: dict(v) for k, v in DEFAULT_N_CAP_ALGORITHMS.items()}
    )
    bounds_exact_budget: int = 3000
    #: (d, n, queries) rows of the exact-depth comparison with data-depth
    crosscheck: tuple[tuple[int, int, int], ...] = ((2, 1000, 200), (3, 1000, 20), (4, 200, 5))
    #: (algorithm, d, n, sets) rows of the LP-per-call baseline against a batched kernel
    baseline: tuple[tuple[str, int, int, int], ...] = (("exact2d", 2, 10, 2000),)

    def to_json(self) -> dict[str, Any]:
        out = asdict(self)
        out["schema"] = SPEC_SCHEMA
        out["depth_max_n"] = {str(k): v for k, v in self.depth_max_n.items()}
        out["n_cap"] = {str(k): v for k, v in self.n_cap.items()}
        out["n_cap_algorithms"] = {
            a: {str(k): v for k, v in m.items()} for a, m in self.n_cap_algorithms.items()
        }
        for k in ("algorithms", "dims", "ns", "distributions"):
            if out[k] is not None:
                out[k] = list(out[k])
        out["crosscheck"] = [list(r) for r in self.crosscheck]
        out["baseline"] = [list(r) for r in self.baseline]
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> BenchSpec:
        if not isinstance(data, dict):
            raise ParameterError("spec", f"expected a JSON object; got {type(data).__name__}")
        data = dict(data)
        schema = data.pop("schema", SPEC_SCHEMA)
        if schema not in SPEC_SCHEMAS:
            raise ParameterError("spec", f"expected schema in {SPEC_SCHEMAS}; got {schema!r}")
        known = set(cls.__dataclass_fields__)
        unknown = sorted(set(data) - known)
        if unknown:
            raise ParameterError(f"spec.{unknown[0]}", f"unknown field; known: {sorted(known)}")
        for k in ("algorithms", "dims", "ns", "distributions"):
            if data.get(k) is not None:
                data[k] = tuple(data[k])
        for k in ("crosscheck", "baseline"):
            if k in data:
                if not isinstance(data[k], list | tuple):
                    raise ParameterError(k, "expected a list of rows")
                data[k] = tuple(tuple(r) if isinstance(r, list | tuple) else r for r in data[k])
        for key in ("depth_max_n", "n_cap"):
            if key in data:
                dm = data[key]
                if not isinstance(dm, dict):
                    raise ParameterError(key, "expected an object {d: n}")
                try:
                    data[key] = {int(k): v for k, v in dm.items()}
                except ValueError:
                    raise ParameterError(key, "keys must be integers d") from None
        if "n_cap_algorithms" in data:
            nca = data["n_cap_algorithms"]
            if not isinstance(nca, dict) or not all(isinstance(m, dict) for m in nca.values()):
                raise ParameterError("n_cap_algorithms", "expected an object {name: {d: n}}")
            try:
                data["n_cap_algorithms"] = {
                    a: {int(k): v for k, v in m.items()} for a, m in nca.items()
                }
            except ValueError:
                raise ParameterError("n_cap_algorithms", "keys must be integers d") from None
        return validate(cls(**data))

    def cap(self, name: str, d: int) -> int | None:
        """The default grid's largest n for (algorithm, d), or None (no cap)."""
        over = self.n_cap_algorithms.get(name, {})
        return over[d] if d in over else self.n_cap.get(d)

    def algorithm_names(self) -> tuple[str, ...]:
        from ..geometry.registry import algorithms

        return tuple(algorithms()) if self.algorithms is None else self.algorithms


def _ints(name: str, values, lo: int) -> tuple[int, ...]:
    if isinstance(values, str | bytes) or not hasattr(values, "__iter__"):
        raise ParameterError(name, f"expected a list of integers; got {values!r}")
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, int):
            raise ParameterError(name, f"expected integers; got {v!r}")
        if v < lo:
            raise ParameterError(name, f"every value must be >= {lo}; got {v}")
        out.append(int(v))
    if not out:
        raise ParameterError(name, "must not be empty")
    if len(set(out)) != len(out):
        raise ParameterError(name, f"duplicate values in {out}")
    return tuple(out)


def _pos_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 1


def validate(spec: BenchSpec, extra: dict[str, Any] | None = None) -> BenchSpec:
    """Check every field; ParameterError naming the field otherwise. Also checks that every
    named algorithm exists and supports at least one requested d (pairs it does not support
    are recorded as not applicable; a cell the registry refuses for cost, e.g. n above
    ``max_n``, is skipped at run time instead, with the reason).
    ``extra``: algorithm objects by name that are not in the registry (tests)."""
    from ..geometry.registry import get_algorithm

    dims = _ints("d", spec.dims, 1)
    _ints("n", spec.ns, 1)
    if isinstance(spec.distributions, str) or not spec.distributions:
        raise ParameterError("distributions", "expected a non-empty list of names")
    for dist in spec.distributions:
        if dist not in DISTRIBUTIONS:
            raise ParameterError(
                "distributions", f"unknown distribution {dist!r}; known: {list(DISTRIBUTIONS)}"
            )
    if len(set(spec.distributions)) != len(spec.distributions):
        raise ParameterError("distributions", "duplicate names")
    if spec.algorithms is not None:
        if isinstance(spec.algorithms, str) or not spec.algorithms:
            raise ParameterError("algorithms", "expected a non-empty list of registry names")
        for name in spec.algorithms:
            if extra and name in extra:
                alg = extra[name]
            else:
                try:
                    alg = get_algorithm(name)
                except ParameterError as exc:
                    raise ParameterError("algorithms", str(exc).split(": ", 1)[-1]) from None
            bad = [d for d in dims if alg.dims is not None and d not in alg.dims]
            if bad and len(bad) == len(dims):
                raise ParameterError(
                    "d", f"algorithm {name!r} supports d in {list(alg.dims)}; got d={bad}"
                )
    for name, v, lo in (("repeats", spec.repeats, 1), ("batch_size", spec.batch_size, 1)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ParameterError(name, f"must be an integer >= {lo}; got {v!r}")
    if isinstance(spec.seed, bool) or not isinstance(spec.seed, int) or spec.seed < 0:
        raise ParameterError("seed", f"must be a non-negative integer; got {spec.seed!r}")
    if not isinstance(spec.alpha, int | float) or not 0.0 < float(spec.alpha) < 1.0:
        raise ParameterError("alpha", f"must lie in (0, 1); got {spec.alpha!r}")
    for name in ("max_call_seconds", "call_timeout", "warmup_timeout", "batch_seconds"):
        v = getattr(spec, name)
        if isinstance(v, bool) or not isinstance(v, int | float) or not v > 0:
            raise ParameterError(name, f"must be > 0; got {v!r}")
    bmp = spec.batch_max_points
    if isinstance(bmp, bool) or not isinstance(bmp, int) or bmp < 1:
        raise ParameterError("batch_max_points", f"must be an integer >= 1; got {bmp!r}")
    for row in spec.crosscheck:
        if not (isinstance(row, tuple) and len(row) == 3 and all(_pos_int(v) for v in row)):
            raise ParameterError(
                "crosscheck", f"rows are (d, n, queries) integers >= 1; got {row!r}"
            )
    for row in spec.baseline:
        ok = isinstance(row, tuple) and len(row) == 4 and all(_pos_int(v) for v in row[1:])
        if not ok or not isinstance(row[0], str):
            raise ParameterError("baseline", f"rows are (algorithm, d, n, sets); got {row!r}")
        try:
            get_algorithm(row[0])
        except ParameterError as exc:
            raise ParameterError("baseline", str(exc).split(": ", 1)[-1]) from None
    for key in ("depth_max_n", "n_cap"):
        mapping = getattr(spec, key)
        if not isinstance(mapping, dict):
            raise ParameterError(key, "expected a mapping {d: n}")
        for d, m in mapping.items():
            if isinstance(m, bool) or not isinstance(m, int) or m < 0:
                raise ParameterError(key, f"d={d}: must be an integer >= 0; got {m!r}")
    nca = spec.n_cap_algorithms
    if not isinstance(nca, dict) or not all(isinstance(m, dict) for m in nca.values()):
        raise ParameterError("n_cap_algorithms", "expected a mapping {name: {d: n}}")
    for name, m in nca.items():
        for d, v in m.items():
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ParameterError(
                    "n_cap_algorithms", f"{name} d={d}: must be an integer >= 0; got {v!r}"
                )
    b = spec.bounds_exact_budget
    if isinstance(b, bool) or not isinstance(b, int) or b < 0:
        raise ParameterError("bounds_exact_budget", f"must be an integer >= 0; got {b!r}")
    return spec
