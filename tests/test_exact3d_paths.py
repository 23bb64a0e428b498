"""exact3d: the kernels' first LP stage without the thin-region certificate, and the large-n
fallback of ``exact3d_batch``.

``exact3d_first(P, k)`` must return exactly what ``exact3d_one(P, k, False, False)`` returns
whenever that depth is >= k (the kernels discard the point otherwise), on collapsed clusters too
(the sets of the consensus rounds where the certificate is skipped); ``exact3d_batch`` for
n > ``exact.MAX_N[3]`` returns points whose exact depth (``halfspace_depth``) is >= ceil(m/4).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ppadrc.geometry._scaling import scaled_copy
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.geometry.exact import MAX_N
from ppadrc.geometry.exact3d import exact3d_batch, exact3d_first, exact3d_one

coord = st.integers(min_value=-8, max_value=8)
point = st.tuples(coord, coord, coord)


@st.composite
def collapsed_sets(draw):
    """A cluster of small integer offsets times 2**-e around a centre, plus far points: the shape
    of received sets while the agents' values collapse (e from 0 to 60)."""
    e = draw(st.integers(min_value=0, max_value=60))
    centre = draw(st.tuples(*[st.floats(-1.0, 1.0, allow_nan=False)] * 3))
    near = draw(st.lists(point, min_size=4, max_size=9))
    far = draw(st.lists(point, min_size=0, max_size=3))
    pts = [[c + math.ldexp(o, -e) for c, o in zip(centre, p)] for p in near]
    pts += [[float(o) for o in p] for p in far]
    return np.array(pts, dtype=float)


def _check_first(P: np.ndarray) -> None:
    m = len(P)
    k = (m + 3) // 4
    Ps, _, ok = scaled_copy(P.copy(), m)
    assert ok
    p1, d1 = exact3d_one(Ps, k, False, False)
    p2, d2 = exact3d_first(Ps, k)
    if d1 >= k:
        assert d2 == d1
        assert np.array_equal(p1, p2)
    else:
        assert d2 == -1 and d1 == -1


@given(collapsed_sets())
def test_first_stage_matches_exact3d_one_on_collapsed_sets(P):
    _check_first(P)


@given(st.lists(point, min_size=1, max_size=12))
def test_first_stage_matches_exact3d_one_on_integer_sets(pts):
    # duplicates, coplanar and collinear sets included
    _check_first(np.array(pts, dtype=float))


def test_first_stage_exercises_the_thin_region_path():
    """A set whose first LP centre is not in D_k (the skipped certificate's case) still gets the
    same answer; the deterministic collapsed cluster below reaches that branch."""
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(200):
        e = int(rng.integers(40, 56))
        c = rng.uniform(-1, 1, 3)
        near = c + np.ldexp(rng.integers(-3, 4, (6, 3)).astype(float), -e)
        far = rng.uniform(-1, 1, (2, 3))
        P = np.vstack([near, far])
        Ps, _, _ = scaled_copy(P.copy(), 8)
        _, d = exact3d_one(Ps, 2, False, False)
        hits += d < 2
        _check_first(P)
    assert hits > 0  # the thin-region branch was taken at least once


def test_batch_large_n_uses_the_centerpoint_dispatcher():
    rng = np.random.default_rng(7)
    n = MAX_N[3] + 20
    sets = rng.normal(size=(2, n, 3))
    counts = np.array([n, 12])
    points, depths = exact3d_batch(sets, counts)
    for b in range(2):
        m = counts[b]
        exact = halfspace_depth(sets[b, :m], points[b][None, :])[0]
        assert exact == depths[b]
        assert depths[b] >= (m + 3) // 4
