"""Point sets of a benchmark run, deterministic in (seed, distribution, d, n, repeat).

Each set draws from its own stream ``SeedSequence(seed, spawn_key=(dist index, d, n, repeat))``
(repeat -1 is the warm-up set), so a cell's inputs do not depend on which other cells run, and
the randomized algorithms' generators use a separate key (``algorithm_seed``).

Distributions (``DISTRIBUTIONS``; the adversarial and degenerate families of the issue):

* ``gaussian``: i.i.d. standard normal coordinates.
* ``uniform``: uniform in the cube [-1, 1]^d.
* ``moment``: (t, t^2, ..., t^d) on the moment curve, t uniform in [-1, 1] (points in convex
  position in every projection; the coordinate-wise median can have depth 1).
* ``clustered``: three tight clusters (sd 0.05) at distance about 10 from each other, plus about
  5 % outliers at scale 1000.
* ``duplicates``: max(1, n // 10) distinct Gaussian points, each point of the set a copy of one
  of them (heavy exact duplicates).
* ``near_degenerate``: points of a random affine hyperplane (a line for d = 2), computed in
  floating point, so they are collinear / coplanar only up to rounding.

(:mod:`ppadrc.testing.points` holds Hypothesis strategies of the same families for the property
tests; a benchmark needs plain seeded arrays up to n = 10^4, hence these generators.)
"""

from __future__ import annotations

import zlib

import numpy as np

from ..errors import ParameterError
from .spec import DISTRIBUTIONS

WARMUP = -1  # repeat index of the warm-up set


def _stream(seed: int, dist: str, d: int, n: int, repeat: int, salt: int = 0):
    key = (DISTRIBUTIONS.index(dist), d, n, repeat + 1, salt)
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key))


def algorithm_seed(seed: int, name: str, dist: str, d: int, n: int, repeat: int) -> int:
    """The int seed passed as ``rng`` to algorithm ``name`` on this set (stable across runs)."""
    salt = zlib.crc32(name.encode()) + 1
    return int(_stream(seed, dist, d, n, repeat, salt).integers(0, 2**31 - 1))


def make_points(dist: str, n: int, d: int, seed: int, repeat: int = 0) -> np.ndarray:
    """The (n, d) float64 point set of (dist, n, d, seed, repeat)."""
    if dist not in DISTRIBUTIONS:
        raise ParameterError("distributions", f"unknown distribution {dist!r}")
    if n < 1 or d < 1:
        raise ParameterError("n" if n < 1 else "d", f"must be >= 1; got n={n}, d={d}")
    rng = _stream(seed, dist, d, n, repeat)
    if dist == "gaussian":
        x = rng.normal(size=(n, d))
    elif dist == "uniform":
        x = rng.uniform(-1.0, 1.0, size=(n, d))
    elif dist == "moment":
        t = rng.uniform(-1.0, 1.0, size=n)
        x = np.stack([t ** (j + 1) for j in range(d)], axis=1)
    elif dist == "clustered":
        centres = rng.normal(size=(3, d)) * 10.0
        x = centres[rng.integers(0, 3, size=n)] + 0.05 * rng.normal(size=(n, d))
        out = rng.random(n) < 0.05
        x[out] = 1000.0 * rng.normal(size=(int(out.sum()), d))
    elif dist == "duplicates":
        base = rng.normal(size=(max(1, n // 10), d))
        x = base[rng.integers(0, base.shape[0], size=n)]
    else:  # near_degenerate
        if d == 1:
            x = np.full((n, 1), rng.normal())
        else:
            q, _ = np.linalg.qr(rng.normal(size=(d, d)))
            x = rng.normal(size=(1, d)) + rng.normal(size=(n, d - 1)) @ q[:, : d - 1].T
    return np.ascontiguousarray(x, dtype=np.float64)


def make_batch(dist: str, n: int, d: int, seed: int, size: int) -> np.ndarray:
    """(size, n, d) sets for the batched throughput measurement (repeats 10^6 + k)."""
    return np.stack([make_points(dist, n, d, seed, 1_000_000 + k) for k in range(size)])
