"""Exact Tukey depth against independent brute-force oracles (Python Fractions)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from oracles import (
    closed_count,
    depth_2d_oracle,
    depth_general_position_oracle,
    depth_random_directions_upper,
)

from conftest import scaled
from ppadrc.errors import DegenerateInputError, ParameterError
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.testing.strategies import KINDS, point_sets, queries_for


@settings(max_examples=scaled(300))
@given(st.data())
def test_depth_2d_matches_oracle_all_families(data):
    kind = data.draw(st.sampled_from([k for k in KINDS if not k.startswith("coplanar")]))
    pts = data.draw(point_sets(d=2, n_max=14, kind=kind))
    qs = data.draw(queries_for(pts))
    got = halfspace_depth(pts, qs)
    for q, g in zip(qs, got):
        assert g == depth_2d_oracle(pts, q)


@settings(max_examples=scaled(150))
@given(st.data())
def test_depth_nd_matches_general_position_oracle(data):
    d = data.draw(st.sampled_from([3, 4]))
    pts = data.draw(point_sets(d=d, n_max=10 if d == 3 else 8, kind="gaussian"))
    qs = data.draw(queries_for(pts))
    got = halfspace_depth(pts, qs)
    checked = 0
    for q, g in zip(qs, got):
        ref = depth_general_position_oracle(pts, q)
        if ref is not None:
            assert g == ref
            checked += 1
    assume(checked > 0)


@settings(max_examples=scaled(200))
@given(st.data())
def test_depth_nd_degenerate_upper_bound_and_identities(data):
    """Degenerate families: depth <= every closed count (random and data-induced directions),
    doubling the multiset doubles the depth, and exact symmetries (coordinate permutation,
    sign flips, power-of-two scaling) leave it unchanged."""
    d = data.draw(st.sampled_from([3, 4]))
    pts = data.draw(point_sets(d=d, n_max=9 if d == 3 else 7))
    qs = data.draw(queries_for(pts, k_max=2))
    got = halfspace_depth(pts, qs)
    rng = np.random.default_rng(0)
    for q, g in zip(qs, got):
        assert g <= depth_random_directions_upper(pts, q, rng, k=60)
        for p in pts[:4]:
            v = p - q
            if np.any(v):
                assert g <= closed_count(pts, q, v)
    assert np.array_equal(halfspace_depth(np.vstack([pts, pts]), qs), 2 * got)
    perm = data.draw(st.permutations(list(range(d))))
    signs = np.array(data.draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=d, max_size=d)))
    tp = pts[:, perm] * signs * 8.0
    tq = qs[:, perm] * signs * 8.0
    assert np.array_equal(halfspace_depth(tp, tq), got)


@settings(max_examples=scaled(120))
@given(st.data())
def test_depth_embedded_plane_equals_2d_depth(data):
    """Points and (exactly representable) queries on a tilted integer plane in R^3 (or R^4 with
    two fixed relations):
    the depth equals the 2-D depth of the projections (dropping coordinates is an affine bijection
    of the plane)."""
    d = data.draw(st.sampled_from([3, 4]))
    n = data.draw(st.integers(1, 10))
    seed = data.draw(st.integers(0, 2**31))
    rng = np.random.default_rng(seed)
    xy = rng.integers(-3, 4, size=(n, 2)).astype(float)
    # dyadic queries (data points, midpoints, quarter points) lift exactly onto the plane
    mid = 0.5 * (xy[0] + xy[-1])
    qxy = np.vstack(
        [xy[: min(2, n)], mid, 0.25 * xy[0] + 0.75 * xy[-1], rng.integers(-3, 4, (1, 2))]
    )
    a, b = rng.integers(-2, 3, size=2)

    def lift(u):
        cols = [u[:, 0], u[:, 1], a * u[:, 0] + b * u[:, 1] + 1.0]
        if d == 4:
            cols.append(u[:, 0] - 2.0 * u[:, 1])
        return np.stack(cols, axis=1)

    got = halfspace_depth(lift(xy), lift(qxy))
    for q, g in zip(qxy, got):
        assert g == depth_2d_oracle(xy, q)


def test_depth_known_values():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    assert halfspace_depth(square, [0.5, 0.5])[0] == 2
    assert halfspace_depth(square, [0.5, 0.0])[0] == 1  # on an edge: a tilted line leaves one
    assert halfspace_depth(square, [0.0, 0.0])[0] == 1  # a vertex counts itself
    assert halfspace_depth(square, [2.0, 2.0])[0] == 0
    line = np.array([[0, 0], [1, 1], [2, 2], [3, 3]], float)
    assert halfspace_depth(line, [1.5, 1.5])[0] == 2
    assert halfspace_depth(line, [1.5, 1.6])[0] == 0
    dup = np.zeros((5, 3))
    assert halfspace_depth(dup, np.zeros(3))[0] == 5
    simplex = np.vstack([np.zeros(4), np.eye(4)])
    assert halfspace_depth(simplex, np.full(4, 0.1))[0] == 1


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_depth_scale_invariance_exact(scale):
    rng = np.random.default_rng(1)
    pts = rng.normal(size=(40, 2))
    qs = rng.normal(size=(20, 2)) * 0.5
    base = halfspace_depth(pts, qs)
    # power-of-two scaling is exact; decimal scales checked against the oracle
    assert np.array_equal(halfspace_depth(pts * 2.0**-20, qs * 2.0**-20), base)
    sp, sq = pts * scale, qs * scale
    got = halfspace_depth(sp, sq)
    assert [depth_2d_oracle(sp, q) for q in sq] == list(got)


def test_depth_near_degenerate_exactness():
    """Query within one ulp of a line through two data points: float orientation would be
    unreliable, exact predicates decide."""
    p = np.array([[0.1, 0.1], [0.3, 0.3], [0.0, 1.0], [1.0, 0.0]])
    for q in ([0.2, 0.2], [0.2, np.nextafter(0.2, 1)], [np.nextafter(0.2, 0), 0.2]):
        q = np.array(q)
        assert halfspace_depth(p, q)[0] == depth_2d_oracle(p, q)


def test_depth_large_n_against_oracle_sample():
    rng = np.random.default_rng(2)
    pts = rng.normal(size=(300, 2))
    qs = rng.normal(size=(5, 2))
    got = halfspace_depth(pts, qs)
    assert [depth_2d_oracle(pts, q) for q in qs] == list(got)
    pts3 = rng.normal(size=(60, 3))
    got3 = halfspace_depth(pts3, qs[:2, :1].repeat(3, axis=1) * 0.1)
    assert got3.shape == (2,)
    assert all(
        g <= depth_random_directions_upper(pts3, q, rng, 50)
        for g, q in zip(got3, qs[:2, :1].repeat(3, axis=1) * 0.1)
    )


@pytest.mark.parametrize(
    "points, queries",
    [
        (np.array([[np.nan, 0.0]]), np.zeros((1, 2))),
        (np.zeros((3, 2)), np.array([[np.inf, 0.0]])),
        (np.zeros((3, 2)), np.zeros((1, 3))),
        (np.zeros(3), np.zeros(3)),
        (np.zeros((3, 5)), np.zeros((1, 5))),
    ],
)
def test_depth_bad_input(points, queries):
    with pytest.raises(ParameterError):
        halfspace_depth(points, queries)


def test_depth_tiny_beside_unit_is_exact():
    """1e-300 beside 1 used to be rejected (products underflowed); it is exact now. Only spans
    that an exact power-of-two scaling cannot hold (e.g. 5e-324 beside 1) are refused."""
    pts = np.array([[1.0, 0.0], [1e-300, 0.0], [0.0, 1e-300], [1e-300, 1e-300], [-1.0, 1.0]])
    qs = np.vstack([pts, np.zeros((1, 2)), [[5e-301, 5e-301]]])
    assert list(halfspace_depth(pts, qs)) == [depth_2d_oracle(pts, q) for q in qs]
    with pytest.raises(DegenerateInputError, match="points"):
        halfspace_depth(np.array([[1.0, 0.0], [5e-324, 0.0]]), np.zeros((1, 2)))


def test_depth_1d():
    x = np.array([[0.0], [1.0], [2.0], [2.0]])
    assert list(halfspace_depth(x, np.array([[2.0], [1.0], [3.0]]))) == [2, 2, 0]


def test_depth2d_one_in_numba_code_equals_halfspace_depth():
    """``depth2d_one`` (the exact 2-D depth the kernels call inside numba code) against the
    public ``halfspace_depth`` on general, duplicated, collinear and wide-magnitude sets, and
    SCALE_FAILED for non-finite input."""
    from ppadrc.geometry.depth import SCALE_FAILED, depth2d_one

    rng = np.random.default_rng(1)
    sets = [rng.standard_normal((m, 2)) for m in (1, 2, 3, 5, 9, 17)]
    sets.append(np.repeat(rng.standard_normal((3, 2)), 3, axis=0))
    sets.append(np.outer(np.arange(7.0), [1.0, 2.0]))
    wide = rng.standard_normal((8, 2))
    wide[0] *= 2.0**300
    wide[1] *= 2.0**-300
    sets.append(wide)
    for P in sets:
        queries = np.vstack([P, P.mean(axis=0), rng.standard_normal((4, 2))])
        ref = halfspace_depth(P, queries)
        got = [depth2d_one(P, q[0], q[1]) for q in queries]
        assert got == ref.tolist()
    bad = sets[4].copy()
    bad[0, 0] = np.nan
    assert depth2d_one(bad, 0.0, 0.0) == SCALE_FAILED
    assert depth2d_one(sets[4], np.inf, 0.0) == SCALE_FAILED
