"""Hypothesis strategies for point sets, including adversarial and degenerate families.

Public through :mod:`ppadrc.testing.strategies`.

Families (``point_sets(kind=...)``):
- ``gaussian``: i.i.d. normal coordinates (general position with probability 1);
- ``grid``: small integers (many duplicates, collinear and coplanar subsets);
- ``moment``: points on the moment curve (t, t^2, ..., t^d) (coordinate-wise median can have
  depth 1);
- ``duplicates``: a gaussian set with some points repeated;
- ``collinear``: integer multiples of an integer direction plus an integer offset;
- ``coplanar_axis``: a gaussian set with the last coordinate fixed (d >= 3);
- ``coplanar_tilted``: integer points on an integer plane x_d = c - sum of the others (d >= 3);
- ``scaled``: gaussian scaled by 1e-6 or 1e6.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

KINDS = (
    "gaussian",
    "grid",
    "moment",
    "duplicates",
    "collinear",
    "coplanar_axis",
    "coplanar_tilted",
    "scaled",
)


def _rng(draw) -> np.random.Generator:
    return np.random.default_rng(draw(st.integers(0, 2**32 - 1)))


@st.composite
def point_sets(
    draw, d: int | None = None, n_min: int = 1, n_max: int = 12, kind: str | None = None
):
    """Draw an (n, d) float64 array from one of the families in ``KINDS``."""
    d = draw(st.sampled_from([2, 3, 4])) if d is None else d
    kinds = [k for k in KINDS if d >= 3 or not k.startswith("coplanar")]
    kind = draw(st.sampled_from(kinds)) if kind is None else kind
    n = draw(st.integers(n_min, n_max))
    rng = _rng(draw)
    if kind == "gaussian":
        x = rng.normal(size=(n, d))
    elif kind == "grid":
        x = rng.integers(-2, 3, size=(n, d)).astype(float)
    elif kind == "moment":
        t = rng.uniform(-2, 2, size=n)
        x = np.stack([t ** (j + 1) for j in range(d)], axis=1)
    elif kind == "duplicates":
        base = rng.normal(size=(max(1, (n + 1) // 2), d))
        x = base[rng.integers(0, base.shape[0], size=n)]
    elif kind == "collinear":
        t = rng.integers(-4, 5, size=n).astype(float)
        v = rng.integers(-3, 4, size=d).astype(float)
        if not v.any():
            v[0] = 1.0
        x = t[:, None] * v[None, :] + rng.integers(-2, 3, size=d)
    elif kind == "coplanar_axis":
        x = rng.normal(size=(n, d))
        x[:, -1] = float(rng.integers(-2, 3))
    elif kind == "coplanar_tilted":
        x = rng.integers(-3, 4, size=(n, d)).astype(float)
        x[:, -1] = float(rng.integers(-2, 3)) - x[:, :-1].sum(axis=1)
    elif kind == "scaled":
        x = rng.normal(size=(n, d)) * draw(st.sampled_from([1e-6, 1e6]))
    else:
        raise ValueError(f"unknown kind {kind!r}")
    return np.ascontiguousarray(x, dtype=np.float64)


@st.composite
def queries_for(draw, points: np.ndarray, k_max: int = 4):
    """Queries that stress the depth function: data points, the mean, midpoints of data
    points (on hull faces / edges), the origin and a random point near the set."""
    rng = _rng(draw)
    n, d = points.shape
    qs = [points[rng.integers(0, n)], points.mean(axis=0), np.zeros(d)]
    if n >= 2:
        i, j = rng.integers(0, n, size=2)
        qs.append(0.5 * (points[i] + points[j]))
    span = float(np.abs(points).max()) or 1.0
    qs.append(points.mean(axis=0) + rng.normal(size=d) * span * 0.3)
    k = draw(st.integers(1, min(k_max, len(qs))))
    return np.array(qs[:k])
