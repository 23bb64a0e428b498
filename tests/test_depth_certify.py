"""The rational vertex certificate (``_certify.region_vertex``) with its float pre-filter gives
exactly the vertex of the plain exact search (the pre-filter drops only systems whose vertex
provably violates a constraint; the search order, the budget and the tie rule are unchanged).

``_plain_region_vertex`` below is the exact search without any filter (the implementation
before the filter), kept here as the reference."""

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import scaled
from ppadrc.geometry import _certify
from ppadrc.geometry._certify import _det, _to_ints, constraints, region_vertex, rounded_vertex


def _plain_region_vertex(P, k, hint):
    m, d = P.shape
    if d not in (2, 3) or m < d + 1:
        return None
    X, H, shift = _to_ints(np.asarray(P, dtype=np.float64), np.asarray(hint, dtype=np.float64))
    cons = constraints(X, k)
    if not cons:
        return None

    def dist(c):
        n, beta = c
        r = sum(a * h for a, h in zip(n, H)) - beta
        return float(Fraction(r) ** 2 / (sum(a * a for a in n) << (2 * shift)))

    order = sorted(range(len(cons)), key=lambda i: dist(cons[i]))
    tried = set()
    best = None
    budget = _certify.MAX_SYSTEMS
    for pool in (order[: _certify._NEAREST[d]], order):
        for T in itertools.combinations(pool, d):
            key = tuple(sorted(T))
            if key in tried:
                continue
            tried.add(key)
            budget -= 1
            if budget < 0:
                break
            N = [cons[i][0] for i in T]
            D0 = _det(N)
            if D0 == 0:
                continue
            b = [cons[i][1] for i in T]
            num = []
            for j in range(d):
                Mj = [row[:j] + [bb] + row[j + 1 :] for row, bb in zip(N, b)]
                num.append(_det(Mj))
            if D0 < 0:
                D0 = -D0
                num = [-v for v in num]
            if all(sum(a * v for a, v in zip(n, num)) >= beta * D0 for n, beta in cons):
                v = [Fraction(x, D0 << shift) for x in num]
                dd = sum((vc - Fraction(h) / (1 << shift)) ** 2 for vc, h in zip(v, H))
                if best is None or dd < best[0]:
                    best = (dd, v)
        if best is not None or budget < 0:
            break
    return None if best is None else best[1]


def _cluster(base, n_near, offsets_ulps, outliers):
    """n_near copies of ``base`` moved by a few ulps each, plus outliers (the sets that reach
    the rational certificate in the paper-3d dynamics: a collapsed cluster and a faulty point)."""
    base = np.asarray(base, dtype=np.float64)
    rows = []
    for t in range(n_near):
        r = base.copy()
        for c in range(base.size):
            for _ in range(offsets_ulps[(t * base.size + c) % len(offsets_ulps)]):
                r[c] = np.nextafter(r[c], np.inf)
        rows.append(r)
    return np.vstack([np.array(rows), np.asarray(outliers, dtype=np.float64)])


ulps = st.lists(st.integers(0, 3), min_size=1, max_size=6)
coord = st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False)


@settings(max_examples=scaled(30))
@given(
    base=st.lists(coord, min_size=3, max_size=3),
    n_near=st.integers(5, 9),
    offs=ulps,
    outliers=st.lists(st.lists(coord, min_size=3, max_size=3), min_size=1, max_size=2),
)
def test_filtered_vertex_equals_plain_search_on_collapsed_clusters(base, n_near, offs, outliers):
    P = _cluster(base, n_near, offs, outliers)
    k = (P.shape[0] + 3) // 4
    hint = P[:n_near].mean(axis=0)
    assert region_vertex(P, k, hint) == _plain_region_vertex(P, k, hint)


@settings(max_examples=scaled(30))
@given(
    pts=st.lists(st.lists(st.integers(-3, 3), min_size=3, max_size=3), min_size=5, max_size=9),
    hint=st.lists(st.integers(-2, 2), min_size=3, max_size=3),
)
def test_filtered_vertex_equals_plain_search_on_integer_sets(pts, hint):
    P = np.array(pts, dtype=np.float64)
    k = (P.shape[0] + 3) // 4
    assert region_vertex(P, k, np.array(hint, float)) == _plain_region_vertex(P, k, hint)


@pytest.mark.parametrize("seed", range(4))
def test_rounded_vertex_on_gaussian_sets_matches_plain_search(seed):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(8, 3))
    k = 2
    v = _plain_region_vertex(P, k, P.mean(axis=0))
    z = np.full(3, np.nan)
    b = rounded_vertex(P, k, P.mean(axis=0), z)
    assert v is not None and b >= 0.0
    assert list(z) == [float(c) for c in v]


def _exact_status(cons, T):
    """0 = dependent normals or vertex outside D_k, 1 = vertex inside (exact integers)."""
    sol = _certify._solve(cons, list(T), 3)
    if sol is None:
        return 0
    D0, num = sol
    return int(all(sum(a * v for a, v in zip(n, num)) >= beta * D0 for n, beta in cons))


@settings(max_examples=scaled(30))
@given(
    base=st.lists(coord, min_size=3, max_size=3),
    n_near=st.integers(5, 9),
    offs=ulps,
    outliers=st.lists(st.lists(coord, min_size=3, max_size=3), min_size=1, max_size=2),
)
def test_float_classifier_agrees_with_exact_verdicts(base, n_near, offs, outliers):
    """Every system the float classifier decides (0 = outside / dependent, 1 = inside) has that
    exact verdict; the distance lower bound never exceeds the exact squared distance."""
    P = _cluster(base, n_near, offs, outliers)
    k = (P.shape[0] + 3) // 4
    X, H, shift = _to_ints(P, P[:n_near].mean(axis=0))
    cons = constraints(X, k)
    if not cons:
        return
    order = list(range(len(cons)))
    flt = _certify._FloatCons(cons, [int(h) for h in H])
    for T in _certify._pool_systems(order):
        if T.shape[0] == 0:
            continue
        status, lb = flt.classify(T)
        for t in range(T.shape[0]):
            if status[t] != 2:
                assert status[t] == _exact_status(cons, T[t].tolist())
            sol = _certify._solve(cons, T[t].tolist(), 3)
            if sol is not None:
                D0, num = sol
                dd = sum((Fraction(x, D0) - h) ** 2 for x, h in zip(num, H))
                assert Fraction(float(lb[t])) <= dd


def test_pool_systems_are_the_plain_enumeration():
    """``_pool_systems`` lists the systems of the plain search's two pools in its order, cut at
    MAX_SYSTEMS (pool 2 without the systems already tried in pool 1)."""
    for c in (3, 5, 12, 13, 30, 60):
        order = list(np.random.default_rng(c).permutation(c))
        tried, expect, budget = set(), [], _certify.MAX_SYSTEMS
        for pool in (order[: _certify._NEAREST[3]], order):
            sysp = []
            for T in itertools.combinations(pool, 3):
                key = tuple(sorted(T))
                if key in tried:
                    continue
                tried.add(key)
                budget -= 1
                if budget < 0:
                    break
                sysp.append(list(T))
            expect.append(sysp)
        got = _certify._pool_systems(order)
        assert [g.tolist() for g in got] == expect


coord2 = st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False)


@settings(max_examples=scaled(40))
@given(
    base=st.lists(coord2, min_size=2, max_size=2),
    n_near=st.integers(3, 8),
    offs=ulps,
    outliers=st.lists(st.lists(coord2, min_size=2, max_size=2), min_size=1, max_size=3),
)
def test_2d_vertex_equals_plain_search_on_collapsed_clusters(base, n_near, offs, outliers):
    """d = 2 (``_search2``, integer distance comparisons): the vertex of the plain search on
    the sets that reach it in the paper-2d dynamics (a collapsed cluster plus faulty points)."""
    P = _cluster(base, n_near, offs, outliers)
    k = (P.shape[0] + 2) // 3
    hint = P[:n_near].mean(axis=0)
    assert region_vertex(P, k, hint) == _plain_region_vertex(P, k, hint)


@settings(max_examples=scaled(40))
@given(
    pts=st.lists(st.lists(st.integers(-3, 3), min_size=2, max_size=2), min_size=3, max_size=9),
    hint=st.lists(st.integers(-2, 2), min_size=2, max_size=2),
    level=st.integers(0, 2),
)
def test_2d_vertex_equals_plain_search_on_integer_sets(pts, hint, level):
    """d = 2 on small integer sets (duplicates, collinear subsets, ties of distance), at the
    centerpoint level and the levels just above it."""
    P = np.array(pts, dtype=np.float64)
    k = (P.shape[0] + 2) // 3 + level
    assert region_vertex(P, k, np.array(hint, float)) == _plain_region_vertex(P, k, hint)
