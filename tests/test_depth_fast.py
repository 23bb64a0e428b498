"""The float-filtered depth recursion (d = 3, 4) against the exact oracles.

``halfspace_depth`` in d = 3, 4 runs the filtered recursion (``depth._depth_nd_fast``): signs
from float cofactor vectors when they clear a rigorous error bound, the exact ``det_sign`` of the
original rows otherwise, and a float pre-sort of each great circle verified exactly. It must give
exactly the values of the Fraction oracle (``oracles.depth_3d_oracle``, any position) and of the
unfiltered reference recursion (``_halfspace_depth_reference``) on every family, degenerate ones
first: queries on data points, duplicates, coplanar / collinear / cospherical sets, the moment
curve, n = d + 2, mixed magnitudes and sets perturbed by one ulp off a plane.
"""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import depth_3d_oracle

from conftest import scaled
from ppadrc.geometry.depth import (
    _CD3,
    _CF3,
    _PERMS3,
    _PSIGNS3,
    _halfspace_depth_reference,
    _prepare,
    depth3d_one,
    halfspace_depth,
)
from ppadrc.testing.strategies import KINDS, point_sets, queries_for


@settings(max_examples=scaled(150))
@given(st.data())
def test_fast_3d_matches_fraction_oracle_every_family(data):
    kind = data.draw(st.sampled_from(KINDS))
    pts = data.draw(point_sets(d=3, n_min=1, n_max=9, kind=kind))
    qs = data.draw(queries_for(pts))
    got = halfspace_depth(pts, qs)
    for q, g in zip(qs, got):
        assert g == depth_3d_oracle(pts, q)


@settings(max_examples=scaled(120))
@given(st.data())
def test_fast_4d_matches_reference_recursion_every_family(data):
    kind = data.draw(st.sampled_from(KINDS))
    pts = data.draw(point_sets(d=4, n_min=1, n_max=9, kind=kind))
    qs = data.draw(queries_for(pts))
    assert np.array_equal(halfspace_depth(pts, qs), _halfspace_depth_reference(pts, qs))


@settings(max_examples=scaled(60))
@given(st.data())
def test_fast_numba_entry_matches_oracle(data):
    """``depth3d_one`` (the numba entry the 3-D kernels use) on scaled input."""
    kind = data.draw(st.sampled_from(KINDS))
    pts = data.draw(point_sets(d=3, n_min=1, n_max=8, kind=kind))
    qs = data.draw(queries_for(pts, k_max=2))
    P, Q = _prepare(pts, qs)
    for q, qs_ in zip(qs, Q):
        got = depth3d_one(P, qs_.copy(), _CF3.copy(), _CD3.copy(), _PERMS3.copy(), _PSIGNS3.copy())
        assert got == depth_3d_oracle(pts, q)


def _cospherical() -> np.ndarray:
    """The 24 + 6 integer points of norm 3: signed permutations of (1, 2, 2) and (0, 0, 3)."""
    pts = set()
    for base in ((1, 2, 2), (0, 0, 3)):
        for perm in itertools.permutations(base):
            for signs in itertools.product((-1, 1), repeat=3):
                pts.add(tuple(s * c for s, c in zip(signs, perm)))
    return np.array(sorted(pts), dtype=np.float64)


def _moment(d: int, ts) -> np.ndarray:
    t = np.asarray(ts, dtype=np.float64)
    return np.stack([t ** (j + 1) for j in range(d)], axis=1)


def _queries(P: np.ndarray) -> np.ndarray:
    """Data points, their mean, midpoints of data points and the origin."""
    n = P.shape[0]
    mids = [(P[i] + P[(i + 1) % n]) / 2 for i in range(min(n, 4))]
    return np.vstack([P[: min(n, 4)], P.mean(axis=0), np.array(mids), np.zeros(P.shape[1])])


def test_fast_3d_degenerate_families_match_oracle():
    rng = np.random.default_rng(5)
    cases = {
        "cospherical": _cospherical(),
        "moment": _moment(3, [-3, -2, -1, 0, 1, 2, 3, 0.5]),
        "n=d+2": rng.integers(-3, 4, size=(5, 3)).astype(float),
        "coplanar": np.column_stack([rng.integers(-3, 4, size=(9, 2)), np.zeros(9)]),
        "duplicates": np.repeat(rng.normal(size=(4, 3)), 3, axis=0),
        "collinear": np.outer(np.arange(-3, 5), [1.0, 2.0, -1.0]) + 0.5,
    }
    for name, P in cases.items():
        qs = _queries(P)
        got = halfspace_depth(P, qs)
        want = [depth_3d_oracle(P, q) for q in qs]
        assert list(got) == want, name


def test_fast_one_ulp_off_a_plane_matches_reference():
    """Near-degenerate: integer points on a plane, half of them moved by one ulp off it (every
    float filter near the plane is inconclusive; the exact fallback decides)."""
    rng = np.random.default_rng(11)
    for d in (3, 4):
        n = 14 if d == 3 else 9
        P = rng.integers(-4, 5, size=(n, d)).astype(float)
        P[:, -1] = 1.0
        P[::2, -1] = np.nextafter(1.0, 2.0)
        qs = np.vstack([_queries(P), P.mean(axis=0) + 0.0])
        assert np.array_equal(halfspace_depth(P, qs), _halfspace_depth_reference(P, qs))
        if d == 3:
            assert list(halfspace_depth(P, qs)) == [depth_3d_oracle(P, q) for q in qs]


@pytest.mark.parametrize(
    ("d", "n", "kind"),
    [
        (3, 120, "gaussian"),
        (3, 80, "grid"),
        (3, 60, "moment"),
        (4, 30, "gaussian"),
        (4, 24, "grid"),
        (4, 20, "moment"),
    ],
)
def test_fast_larger_sets_match_reference(d, n, kind):
    rng = np.random.default_rng(d * 1000 + n)
    if kind == "gaussian":
        P = rng.normal(size=(n, d))
    elif kind == "grid":
        P = rng.integers(-2, 3, size=(n, d)).astype(float)
    else:
        P = _moment(d, rng.integers(-4, 5, size=n))
    qs = np.vstack([_queries(P), rng.normal(size=(3, d)) * 0.3])
    assert np.array_equal(halfspace_depth(P, qs), _halfspace_depth_reference(P, qs))
