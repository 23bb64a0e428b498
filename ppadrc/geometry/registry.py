"""One registry of centerpoint algorithms.

Each entry declares its proven depth guarantee g(n, d) (deterministic, or with a stated
probability), its complexity and its reference, and returns the point together with a
certificate where the algorithm has one. ``centerpoint`` always reports the *exact* Tukey depth
of the returned point (computed by :func:`ppadrc.geometry.depth.halfspace_depth`), so a caller can
check the guarantee instead of trusting it.

Determinism: randomized algorithms (``radon``) draw from ``rng``; ``rng=None`` means the fixed
seed ``DEFAULT_SEED`` (0), so every call with the same input returns the same point. Pass an
int seed or a ``numpy.random.Generator`` for other (independent) draws.

Method choice of the exact entries (by n and d; every returned point's exact depth is reported):

* ``exact``: d = 1: lower median (any n); d = 2, 3, 4 with n <= 400, 60, 25 (``exact.MAX_N``):
  the Tukey median by LPs over the enumerated depth-region halfspaces; larger n: a centerpoint
  (depth >= ceil(n/(d+1)), not necessarily the deepest point) by cutting planes
  (``cutting_plane``). d = 3 batches with n <= 60 use the numba batch kernel.
* ``exact2d``: n <= 200 (``exact2d.KERNEL_MAX_N``): the O(n^3) pair-halfplane numba kernel
  (results bit-identical to earlier versions); larger n: cutting planes.
* ``median`` (d = 1): the lower median, any n.

No entry has an n limit: the enumeration methods are used only where their O(n^d) tables fit;
the cutting-plane method needs O(n) memory plus bounded work blocks.

Paper notation: for a set of |N| points in R^d an algorithm with guarantee g tolerates
n_f < g(|N|, d) faulty points (a point of depth > n_f lies in the convex hull of the normal
points); the fault condition (eq. 5 of the paper) must use the algorithm's real g.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import as_point_batch, as_points
from ..errors import ParameterError


@dataclass
class CenterpointResult:
    """A centerpoint with its evidence.

    point: the centerpoint s (shape (d,)).
    depth: exact Tukey depth of ``point`` w.r.t. the input (None only if verification was skipped).
    guarantee: the algorithm's declared g(n, d) for this input.
    probability: None for a deterministic guarantee, else the declared success probability.
    certificate: algorithm-specific JSON-able evidence (e.g. a Tverberg partition, LP level).
    """

    point: np.ndarray
    depth: int | None
    guarantee: int
    probability: float | None
    algorithm: str
    certificate: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "algorithm": self.algorithm,
            "point": [float(v) for v in self.point],
            "depth": None if self.depth is None else int(self.depth),
            "guarantee": int(self.guarantee),
            "guarantee_probability": self.probability,
            "meets_guarantee": None if self.depth is None else bool(self.depth >= self.guarantee),
            "certificate": self.certificate,
        }


# compute(points (n,d) float64, rng) -> (point (d,), certificate dict)
ComputeFn = Callable[[np.ndarray, np.random.Generator], tuple[np.ndarray, dict[str, Any]]]
# compute_batch(point_sets (B,n,d) float64, rng) -> (points (B,d), depths (B,) int64)
BatchFn = Callable[[np.ndarray, np.random.Generator], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class CenterpointAlgorithm:
    """A registered centerpoint algorithm.

    guarantee(n, d) -> int is the proven depth of the returned point (with probability
    ``probability`` when that is not None). ``dims`` lists the supported dimensions (None = any).
    """

    name: str
    summary: str
    guarantee: Callable[[int, int], int]
    guarantee_text: str
    complexity: str
    reference: str
    compute: ComputeFn
    compute_batch: BatchFn | None = None
    probability: float | None = None
    dims: tuple[int, ...] | None = None
    max_n: int | None = None
    randomized: bool = False

    def describe(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "summary": self.summary,
            "guarantee": self.guarantee_text,
            "guarantee_probability": self.probability,
            "complexity": self.complexity,
            "reference": self.reference,
            "dims": None if self.dims is None else list(self.dims),
            "max_n": self.max_n,
            "randomized": self.randomized,
            "batched": self.compute_batch is not None,
        }


_REGISTRY: dict[str, CenterpointAlgorithm] = {}

DEFAULT_SEED = 0  # the seed of ``rng=None`` (module docstring)


def _generator(rng: np.random.Generator | int | None) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    return np.random.default_rng(DEFAULT_SEED if rng is None else rng)


def register(alg: CenterpointAlgorithm) -> CenterpointAlgorithm:
    if alg.name in _REGISTRY:
        raise ValueError(f"centerpoint algorithm {alg.name!r} registered twice")
    _REGISTRY[alg.name] = alg
    return alg


_IMPLEMENTATIONS = ("exact", "exact2d", "radon", "tverberg", "median")


def _ensure_loaded() -> None:
    """Import the implementation modules; importing one registers its algorithm."""
    import importlib

    for name in _IMPLEMENTATIONS:
        importlib.import_module(f"{__package__}.{name}")


def algorithms() -> dict[str, CenterpointAlgorithm]:
    """All registered algorithms by name."""
    _ensure_loaded()
    return dict(_REGISTRY)


def get_algorithm(name: str) -> CenterpointAlgorithm:
    _ensure_loaded()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise ParameterError(
            "algorithm", f"unknown centerpoint algorithm {name!r}; known: {sorted(_REGISTRY)}"
        ) from None


def _check_supported(alg: CenterpointAlgorithm, n: int, d: int) -> None:
    if alg.dims is not None and d not in alg.dims:
        raise ParameterError(
            "points", f"algorithm {alg.name!r} supports d in {alg.dims}; got d={d}"
        )
    if alg.max_n is not None and n > alg.max_n:
        raise ParameterError(
            "points", f"algorithm {alg.name!r} is limited to n <= {alg.max_n}; got n={n}"
        )


def centerpoint(
    points,
    algorithm: str = "exact",
    *,
    rng: np.random.Generator | int | None = None,
    verify: bool = True,
) -> CenterpointResult:
    """Compute a centerpoint s of ``points`` (shape (n, d)) with the named algorithm.

    The returned ``depth`` is the exact Tukey depth of the point (``verify=False`` skips it).
    ``rng``: Generator, int seed, or None for the fixed ``DEFAULT_SEED`` (deterministic).
    """
    from .depth import halfspace_depth

    alg = get_algorithm(algorithm)
    pts = as_points(points)
    n, d = pts.shape
    _check_supported(alg, n, d)
    gen = _generator(rng)
    point, cert = alg.compute(pts, gen)
    point = np.asarray(point, dtype=np.float64).reshape(d)
    depth = int(halfspace_depth(pts, point[None, :])[0]) if verify else None
    return CenterpointResult(
        point=point,
        depth=depth,
        guarantee=int(alg.guarantee(n, d)),
        probability=alg.probability,
        algorithm=alg.name,
        certificate=cert,
    )


def centerpoint_batch(
    point_sets, algorithm: str = "exact2d", *, rng: np.random.Generator | int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Centerpoints of many independent point sets at once.

    point_sets: array of shape (B, n, d). Returns (points (B, d), exact depths (B,)).
    Falls back to a loop over ``compute`` for algorithms without a batched kernel. ``rng`` as in
    ``centerpoint`` (None: the fixed ``DEFAULT_SEED``).
    """
    from .depth import halfspace_depth

    alg = get_algorithm(algorithm)
    sets = as_point_batch(point_sets)
    b, n, d = sets.shape
    _check_supported(alg, n, d)
    gen = _generator(rng)
    if alg.compute_batch is not None:
        return alg.compute_batch(sets, gen)
    out = np.empty((b, d))
    depths = np.empty(b, dtype=np.int64)
    for k in range(b):
        p, _ = alg.compute(sets[k], gen)
        out[k] = p
        depths[k] = halfspace_depth(sets[k], out[k][None, :])[0]
    return out, depths
