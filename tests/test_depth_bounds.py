"""Certified depth brackets (``ppadrc.geometry.depth_bounds``): lower <= exact <= upper against
the exact ``halfspace_depth`` for d = 1..4 on degenerate input (grid points: duplicates, q equal
to data points, coplanar sets, q outside the hull), every certificate re-verified in plain
Fraction arithmetic, d = 6 against the exact depth of a lifted 3-D set, bad input."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ppadrc.errors import ParameterError
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.geometry.depth_bounds import (
    Bracket,
    convex_combination,
    depth_bounds,
    depth_brackets,
    halfspace_count,
    verify_bracket,
)


def exact_depth(X: np.ndarray, q: np.ndarray) -> int:
    return int(halfspace_depth(X, q[None, :])[0])


@st.composite
def point_sets(draw, dims=(1, 2, 3, 4), max_n=14, scales=(1.0, 2.0**-40, 0.1, 1e5), min_n=1):
    """Small grid point sets (duplicates, collinear/coplanar subsets come for free), optionally
    flattened onto a hyperplane, scaled; q a data point, a midpoint, a grid point or far out."""
    d = draw(st.sampled_from(dims))
    n = draw(st.integers(min_n, max_n))
    coord = st.integers(-3, 3)
    X = np.array(draw(st.lists(st.tuples(*[coord] * d), min_size=n, max_size=n)), float)
    if d >= 2 and draw(st.booleans()):
        X[:, -1] = X[:, 0]  # coplanar: every point on x_d = x_1
    kind = draw(st.sampled_from(["point", "mid", "grid", "outside"]))
    if kind == "point":
        q = X[draw(st.integers(0, n - 1))].copy()
    elif kind == "mid":
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        q = (X[i] + X[j]) / 2
    elif kind == "grid":
        q = np.array(draw(st.tuples(*[st.integers(-6, 6)] * d)), float) / 2
    else:
        q = X.max(axis=0) + 1.0
    scale = draw(st.sampled_from(scales))
    return X * scale, q * scale, kind


@given(point_sets())
def test_bracket_contains_the_exact_depth_and_certificates_verify(case):
    X, q, kind = case
    (b,) = depth_brackets(X, q)
    exact = exact_depth(X, q)
    assert b.lower <= exact <= b.upper
    assert verify_bracket(X, q, b)
    if kind == "outside":
        assert b.lower == b.upper == 0
    if b.exact:
        assert b.method == "exact" and b.lower == exact
    lo, hi = depth_bounds(X, q)
    assert (int(lo[0]), int(hi[0])) == (b.lower, b.upper)


@given(point_sets(max_n=8, scales=(1.0, 2.0**-40, 2.0**30)))
def test_small_sets_are_exact(case):
    """n <= 8: the subset enumeration (sum of C(n, k) <= 256 subsets) settles the depth when
    the input is exact on the grid (power-of-two scales: q is exactly on or clearly off every
    affine hull; with q within rounding of a hull neither LP certificate may verify, and the
    bracket then stays open, see test_near_degenerate_query_keeps_a_valid_bracket)."""
    X, q, _ = case
    (b,) = depth_brackets(X, q)
    assert b.exact and b.lower == exact_depth(X, q)


@given(
    point_sets(dims=(3,), max_n=12),
    st.permutations(range(6)),
    st.lists(st.booleans(), min_size=6, max_size=6),
)
def test_d6_brackets_the_exact_depth_of_a_lifted_3d_set(case, perm, flips):
    """x -> (x, x) permuted and sign-flipped is an injective linear map R^3 -> R^6 computed
    exactly, so the depth in R^6 equals the exact 3-D depth."""
    X, q, _ = case
    sign = np.where(flips, -1.0, 1.0)
    X6 = (np.hstack([X, X])[:, list(perm)]) * sign
    q6 = (np.concatenate([q, q])[list(perm)]) * sign
    (b,) = depth_brackets(X6, q6)
    exact = exact_depth(X, q)
    assert b.lower <= exact <= b.upper
    assert verify_bracket(X6, q6, b)


def test_near_degenerate_query_keeps_a_valid_bracket():
    # q = fl((x0 + x1) / 2) is off the segment by rounding only: exact depth 0 or 1
    X = np.array([[0.1, 0.0, 0.0], [0.2, 0.0, 0.1]])
    q = (X[0] + X[1]) / 2
    (b,) = depth_brackets(X, q)
    assert b.lower <= exact_depth(X, q) <= b.upper and verify_bracket(X, q, b)


def test_d6_gaussian_bracket_is_certified_and_informative():
    rng = np.random.default_rng(7)
    X = rng.normal(size=(300, 6))
    q = np.median(X, axis=0)
    (b,) = depth_brackets(X, q)
    assert verify_bracket(X, q, b)
    # every subset of the packing has at most d + 1 = 7 points
    assert all(len(s) <= 7 for s in b.subsets)
    assert b.lower >= 20 and b.upper <= 150  # the bracket is not vacuous (n = 300)
    assert halfspace_count(X, q, b.direction) == b.upper


@given(point_sets(dims=(4,), min_n=31, max_n=45))
def test_group_depths_on_degenerate_grid_sets_in_4d(case):
    """n > GROUP_SIZE[4] = 30: the group-depth bound runs on duplicates, coplanar sets and
    queries on data points; the bracket still contains the exact depth and re-verifies."""
    X, q, _ = case
    (b,) = depth_brackets(X, q)
    assert b.lower <= exact_depth(X, q) <= b.upper
    assert verify_bracket(X, q, b)


@pytest.mark.parametrize("d, n", [(3, 600), (4, 100)])
def test_group_depth_lower_bound_is_certified(d, n):
    """n > GROUP_SIZE[d]: the sum of exact depths over a partition into groups bounds the depth
    from below (and beats the simplex packing on a Gaussian sample)."""
    import dataclasses

    rng = np.random.default_rng(11)
    X = rng.normal(size=(n, d))
    q = np.median(X, axis=0)
    (b,) = depth_brackets(X, q)
    assert b.lower_method == "group_depths" and sum(b.group_depths) == b.lower
    assert b.lower <= exact_depth(X, q) <= b.upper
    assert verify_bracket(X, q, b)
    (plain,) = depth_brackets(X, q, group_depths=False)
    assert plain.lower < b.lower and plain.lower <= exact_depth(X, q)
    k = len(b.groups)
    bad = dataclasses.replace(b, group_depths=[t + 1 for t in b.group_depths], lower=b.lower + k)
    assert not verify_bracket(X, q, bad)  # claimed group depths are recomputed
    bad = dataclasses.replace(b, groups=b.groups[1:], group_depths=b.group_depths[1:])
    assert not verify_bracket(X, q, bad)  # the groups must partition X


def test_all_points_equal_to_q():
    X = np.ones((5, 6))
    (b,) = depth_brackets(X, X[0])
    assert b.lower == b.upper == 5 and verify_bracket(X, X[0], b)


def test_duplicates_and_query_on_data_points_in_d6():
    rng = np.random.default_rng(3)
    base = rng.normal(size=(6, 6))
    X = np.vstack([base] * 4)  # each point four times: depth of a vertex >= 4
    (b,) = depth_brackets(X, base[0])
    assert b.lower >= 4 and verify_bracket(X, base[0], b)


def test_verifier_rejects_tampered_certificates():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(40, 3))
    q = np.median(X, axis=0)
    (b,) = depth_brackets(X, q, exact_budget=0)
    assert verify_bracket(X, q, b) and b.subsets
    s0, w0 = b.subsets[0], b.weights[0]
    bad = Bracket(b.lower, b.upper, [s0, s0], [w0, w0], b.direction, b.upper_count)
    assert not verify_bracket(X, q, bad)  # not disjoint
    w_bad = (w0[0] + Fraction(1, 2**60),) + w0[1:]
    bad = Bracket(
        b.lower, b.upper, [s0] + b.subsets[1:], [w_bad] + b.weights[1:], b.direction, b.upper_count
    )
    assert not verify_bracket(X, q, bad)  # weights no longer exact
    bad = Bracket(b.lower, b.upper - 1, b.subsets, b.weights, b.direction, b.upper_count - 1)
    assert not verify_bracket(X, q, bad)  # count of the direction misreported


def test_convex_combination_on_a_degenerate_support():
    # q = (1, 0) lies on the segment [(0, 0), (2, 0)]; the support also holds dependent points
    P = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [4.0, 0.0]])
    idx, w = convex_combination(P, np.array([1.0, 0.0]), [0, 1, 3])
    assert sum(w) == 1 and all(v > 0 for v in w)
    assert sum(wi * Fraction(P[i, 0]) for i, wi in zip(idx, w)) == 1
    assert convex_combination(P, np.array([1.0, 1.0]), [0, 1, 2, 3]) is None


@pytest.mark.parametrize(
    "kwargs, param",
    [
        (dict(points=[[np.nan, 0.0]], queries=[0.0, 0.0]), "points"),
        (dict(points=[[1.0, 0.0]], queries=[0.0, 0.0, 0.0]), "queries"),
        (dict(points=[[1.0, 0.0]], queries=[0.0, 0.0], seed=-1), "seed"),
        (dict(points=[[1.0, 0.0]], queries=[0.0, 0.0], exact_budget=-1), "exact_budget"),
        (dict(points=[[1.0, 0.0]], queries=[0.0, 0.0], random_directions=0), "random_directions"),
        (dict(points=np.zeros((0, 2)), queries=[0.0, 0.0]), "points"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, param):
    with pytest.raises(ParameterError) as exc:
        depth_bounds(**kwargs)
    assert exc.value.parameter == param
