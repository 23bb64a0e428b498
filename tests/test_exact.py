"""Tests of the exact Tukey median (registry entry ``exact``) and its batched 3-D numba kernel.

Deterministic: seeded numpy generators and derandomized Hypothesis. Families: Gaussian, uniform,
moment curve (float and integer t), scaled by 1e-6 / 1e6 (and shifted by 1e6), duplicates,
all-equal, collinear, axis-aligned and tilted flats (small-integer coordinates), n <= d + 1.

What is asserted:
* the returned point's exact depth (``halfspace_depth``) is >= ceil(n/(d+1)) and equals the
  certificate, or ``DegenerateInputError`` is raised -- and then the raise is justified (the
  LP region has zero margin, i.e. no interior; in 2-D also checked by exact rational brute force:
  no representable arrangement vertex reaches the guarantee);
* no raise for the families where a float64 point of the guaranteed depth is known to exist:
  all equal, collinear (median data point), n <= d + 1 (a data point), axis-aligned flats and
  general position with n >= d + 3 / duplicates of such a set (empirical on these seeds: with
  n = d + 2 the region D_2 is usually the single Radon point, not representable);
* the depth is >= the best depth over a brute-force candidate set (data points + intersections
  of d hyperplanes through data points, exact rationals rounded and float solves);
* the region depth used for screening equals ``halfspace_depth``;
* the batched kernel meets ceil(m/4) on every set (or flags sets where ``tukey_median`` also
  fails), agrees with ``halfspace_depth``, and its numba entries are callable from numba code;
* bad input raises ParameterError.
"""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numba import njit
from oracles import depth_2d_oracle

from conftest import scaled
from ppadrc.errors import DegenerateInputError, ParameterError
from ppadrc.geometry import centerpoint, centerpoint_batch, get_algorithm, halfspace_depth
from ppadrc.geometry import exact as ex
from ppadrc.geometry._predicates import PERMS
from ppadrc.geometry.exact import (
    BATCH_MAX_N,
    MAX_N,
    exact3d_batch,
    exact3d_one,
    exact3d_padded,
    guarantee,
    tukey_median,
)
from ppadrc.geometry.kernels import centerpoint_3d, centerpoint_3d_certified

# families where a representable point of depth >= ceil(n/(d+1)) is known to exist
STRICT = (
    "gaussian",
    "uniform",
    "moment",
    "moment_int",
    "scaled_small",
    "scaled_large",
    "shifted",
    "duplicates_light",
    "all_equal",
    "collinear",
    "axis_flat",
    "tiny_n",
)
# families where DegenerateInputError is allowed (and then checked to be justified)
# (collinear_float: t * v + o rounded is not exactly collinear but a very thin full-dimensional
# set, whose deep regions are slivers without float64 points)
LENIENT = ("radon", "duplicates", "collinear_float", "grid", "tilted", "tilted_int", "tilted_odd")
FLAT = ("axis_flat", "tilted", "tilted_int", "tilted_odd")


def family(kind: str, n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """An (n', d) set of the named family (n' may differ from n where the family needs it)."""
    gp_min = d + 3  # general position: n >= d + 3 (n = d + 2 is the "radon" family)
    if kind in ("gaussian", "uniform", "moment", "moment_int", "scaled_small", "scaled_large"):
        n = max(n, gp_min)
    if kind == "gaussian":
        x = rng.normal(size=(n, d))
    elif kind == "uniform":
        x = rng.uniform(-1.0, 1.0, size=(n, d))
    elif kind == "moment":
        t = rng.uniform(-2.0, 2.0, size=n)
        x = np.stack([t ** (j + 1) for j in range(d)], axis=1)
    elif kind == "moment_int":
        t = rng.choice(np.arange(-8, 9), size=min(n, 17), replace=False).astype(float)
        x = np.stack([t ** (j + 1) for j in range(d)], axis=1)
    elif kind == "scaled_small":
        x = rng.normal(size=(n, d)) * 1e-6
    elif kind == "scaled_large":
        x = rng.normal(size=(n, d)) * 1e6
    elif kind == "shifted":
        x = 1e6 + rng.normal(size=(max(n, gp_min), d))
    elif kind == "radon":
        x = rng.normal(size=(d + 2, d))
    elif kind == "duplicates":
        base = rng.normal(size=(max(1, (n + 1) // 2), d))
        x = base[rng.integers(0, base.shape[0], size=n)]
    elif kind == "duplicates_light":
        base = rng.normal(size=(max(n, 3 * (d + 1)), d))
        rep = base[rng.choice(base.shape[0], size=max(1, base.shape[0] // 4), replace=False)]
        x = np.concatenate([base, rep])
    elif kind == "all_equal":
        x = np.repeat(rng.normal(size=(1, d)), n, axis=0)
    elif kind == "collinear":
        t = rng.integers(-4, 5, size=n).astype(float)
        v = rng.integers(-3, 4, size=d).astype(float)
        if not v.any():
            v[0] = 1.0
        x = t[:, None] * v[None, :] + rng.integers(-2, 3, size=d)
    elif kind == "collinear_float":
        x = rng.normal(size=(n, 1)) * rng.normal(size=(1, d)) + rng.normal(size=(1, d))
    elif kind == "axis_flat":  # some coordinates constant (a 1- or 2-flat in 3-D, up to 3 in 4-D)
        x = rng.normal(size=(max(n, d + 2), d))
        ncon = int(rng.integers(1, d - 1)) if d >= 3 else 1
        cols = rng.choice(d, size=ncon, replace=False)
        x[:, cols] = rng.integers(-2, 3, size=ncon).astype(float)
    elif kind == "tilted":  # integer points on x_d = c - sum of the others
        x = rng.integers(-3, 4, size=(n, d)).astype(float)
        x[:, -1] = float(rng.integers(-2, 3)) - x[:, :-1].sum(axis=1)
    elif kind == "tilted_int":  # integer points on x_d = a . x_rest + c, small integer a
        x = rng.integers(-3, 4, size=(n, d)).astype(float)
        a = rng.integers(-2, 3, size=d - 1).astype(float)
        x[:, -1] = x[:, :-1] @ a + float(rng.integers(-2, 3))
    elif kind == "tilted_odd":  # integer points on 3 x_0 + 5 x_1 + 7 x_2 = 0 (+ free x_3)
        u = rng.integers(-3, 4, size=(n, 2)).astype(float)
        basis = np.array([[7.0, 0.0, -3.0], [0.0, 7.0, -5.0]])
        x3 = u @ basis
        x = x3 if d == 3 else np.hstack([x3, rng.integers(-2, 3, size=(n, 1)).astype(float)])
    elif kind == "grid":
        x = rng.integers(-2, 3, size=(n, d)).astype(float)
    elif kind == "tiny_n":
        x = rng.normal(size=(int(rng.integers(1, d + 2)), d))
    else:
        raise ValueError(kind)
    return np.ascontiguousarray(x, dtype=np.float64)


def kinds_for(d: int) -> list[str]:
    out = list(STRICT + LENIENT)
    if d < 3:
        out = [k for k in out if k not in FLAT or k == "axis_flat"]
        out = [k for k in out if k != "tilted_odd"]
    return out


def check_result(x: np.ndarray, kind: str) -> None:
    """The main property: depth >= ceil(n/(d+1)) and consistent, or a justified raise."""
    n, d = x.shape
    g = guarantee(n, d)
    try:
        res = centerpoint(x, "exact")
    except DegenerateInputError as err:
        assert kind not in STRICT, f"{kind}: unexpected DegenerateInputError: {err}"
        assert err.guarantee == g and err.best_depth < g
        if err.affine_dim == d:
            span = float(np.ptp(x, axis=0).max())
            assert err.margin is not None and err.margin <= 1e-9 * span, err
        return
    assert res.depth >= g, (kind, res.depth, g)
    assert res.depth == res.certificate["depth"]
    assert res.guarantee == g
    assert res.certificate["lp_level"] >= g or res.certificate["affine_dim"] < d
    assert np.all(np.isfinite(res.point))


# ----------------------------------------------------------------------------------------------
# main property over the families
# ----------------------------------------------------------------------------------------------


@settings(
    max_examples=scaled(220),
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    d=st.sampled_from([2, 3, 4]),
    kind_index=st.integers(0, 100),
    n=st.integers(1, 14),
    seed=st.integers(0, 2**32 - 1),
)
def test_depth_meets_guarantee_hypothesis(d, kind_index, n, seed):
    kinds = kinds_for(d)
    kind = kinds[kind_index % len(kinds)]
    if d == 4:
        n = min(n, 10)
    x = family(kind, n, d, np.random.default_rng(seed))
    check_result(x, kind)


@pytest.mark.parametrize("d", [2, 3, 4])
def test_every_family_seeded(d):
    rng = np.random.default_rng(100 + d)
    reps = {2: 6, 3: 5, 4: 2}[d]
    for kind in kinds_for(d):
        for _ in range(reps):
            n = int(rng.integers(1, {2: 16, 3: 13, 4: 10}[d]))
            check_result(family(kind, n, d, rng), kind)


def test_larger_sets_and_tukey_median_depth():
    rng = np.random.default_rng(7)
    for d, n in [(2, 120), (3, 40), (4, 16)]:
        x = rng.normal(size=(n, d))
        p, cert = tukey_median(x)
        assert cert["depth"] == halfspace_depth(x, p)[0] >= guarantee(n, d)
        assert cert["lp_level"] == cert["depth"]  # Gaussian: the LP level is attained
        assert cert["margin"] >= 0 and cert["n_constraints"] > 0
        assert cert["margin_at_depth"] >= 0


# ----------------------------------------------------------------------------------------------
# known configurations
# ----------------------------------------------------------------------------------------------


def test_unit_square_centre():
    p, cert = tukey_median([[0, 0], [1, 0], [1, 1], [0, 1]])
    assert np.array_equal(p, [0.5, 0.5]) and cert["depth"] == 2


def test_convex_quadrilateral_raises_with_zero_margin():
    # D_2 is the crossing of the diagonals, (1/3, 1/3)-like rational point: not a float64
    x = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [2.0, 1.5]]) / 7.0
    with pytest.raises(DegenerateInputError) as info:
        tukey_median(x)
    assert info.value.margin == 0.0 and info.value.best_depth == 1 and info.value.guarantee == 2


def test_all_equal_and_single_point():
    x = np.full((7, 3), 0.1)
    p, cert = tukey_median(x)
    assert np.array_equal(p, x[0]) and cert["depth"] == 7
    p, cert = tukey_median([[1.0, 2.0, 3.0, 4.0]])
    assert np.array_equal(p, [1, 2, 3, 4]) and cert["depth"] == 1


def test_one_dimensional_median():
    p, cert = tukey_median([[3.0], [1.0], [2.0], [10.0], [-5.0]])
    assert p[0] == 2.0 and cert["depth"] == 3


def test_axis_aligned_flat_keeps_constant_coordinate_exactly():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(12, 3))
    x[:, 1] = 0.1  # not a short dyadic number
    p, cert = tukey_median(x)
    assert p[1] == 0.1 and cert["affine_dim"] == 2
    assert cert["depth"] >= guarantee(12, 3)
    x4 = rng.normal(size=(9, 4))
    x4[:, 0] = -2.5
    x4[:, 3] = 1.0 / 3.0
    p, cert = tukey_median(x4)
    assert p[0] == -2.5 and p[3] == 1.0 / 3.0 and cert["affine_dim"] == 2


def test_tilted_plane_point_exactly_on_plane():
    rng = np.random.default_rng(4)
    x = rng.integers(-3, 4, size=(11, 3)).astype(float)
    x[:, 2] = 1.0 - x[:, 0] - x[:, 1]
    p, cert = tukey_median(x)
    assert cert["affine_dim"] == 2 and cert["depth"] >= guarantee(11, 3)
    assert sum(Fraction(float(c)) for c in p) == 1  # exactly on x + y + z = 1


def test_moment_curve_beats_coordinatewise_median():
    t = np.arange(1.0, 14.0)
    x = np.stack([t, t**2, t**3], axis=1)
    p, cert = tukey_median(x)
    assert cert["depth"] >= guarantee(13, 3)
    assert halfspace_depth(x, np.median(x, axis=0))[0] < cert["depth"]


# ----------------------------------------------------------------------------------------------
# brute force: data points + intersections of d hyperplanes through data points
# ----------------------------------------------------------------------------------------------


def _det_fr(m):
    if len(m) == 1:
        return m[0][0]
    return sum(
        (-1) ** c * m[0][c] * _det_fr([row[:c] + row[c + 1 :] for row in m[1:]])
        for c in range(len(m))
        if m[0][c] != 0
    )


def _exact_hyperplanes(x):
    n, d = x.shape
    P = [[Fraction(float(c)) for c in p] for p in x]
    seen = {}
    for S in itertools.combinations(range(n), d):
        V = [[a - b for a, b in zip(P[i], P[S[0]])] for i in S[1:]]
        nv = [(-1) ** j * _det_fr([r[:j] + r[j + 1 :] for r in V]) if V else 1 for j in range(d)]
        if d == 1:
            nv = [Fraction(1)]
        if all(c == 0 for c in nv):
            continue
        beta = sum(a * b for a, b in zip(nv, P[S[0]]))
        lead = next(c for c in nv if c != 0)
        key = tuple(c / lead for c in nv) + (beta / lead,)
        seen[key] = (nv, beta)
    return list(seen.values())


def _rational_vertices(x, with_float=False):
    """Exact intersection points of d hyperplanes through data points (Cramer's rule); with
    ``with_float`` also the float64 solutions of the same systems."""
    d = x.shape[1]
    hyps = _exact_hyperplanes(x)
    out, flt = [], []
    for T in itertools.combinations(hyps, d):
        M = [list(h[0]) for h in T]
        det = _det_fr(M)
        if det == 0:
            continue
        sol = []
        for j in range(d):
            Mj = [row[:j] + [h[1]] + row[j + 1 :] for row, h in zip(M, T)]
            sol.append(_det_fr(Mj) / det)
        out.append(sol)
        if with_float:
            Mf = np.array([[float(c) for c in row] for row in M])
            flt.append(np.linalg.solve(Mf, np.array([float(h[1]) for h in T])))
    return (out, flt) if with_float else out


def brute_force_best(x) -> int:
    verts, flt = _rational_vertices(x, with_float=True)
    cands = [np.array([float(c) for c in v]) for v in verts] + flt + list(x)
    cands = np.unique(np.array(cands), axis=0)
    return int(halfspace_depth(x, cands).max())


@pytest.mark.parametrize("d,n_max,reps", [(2, 9, 40), (3, 7, 12)], ids=["2d", "3d"])
def test_not_worse_than_brute_force(d, n_max, reps):
    rng = np.random.default_rng(50 + d)
    kinds = ["gaussian", "grid", "duplicates", "moment_int", "collinear", "radon", "tilted"]
    for r in range(reps):
        kind = kinds[r % len(kinds)]
        if kind == "tilted" and d == 2:
            kind = "uniform"
        x = family(kind, int(rng.integers(3, n_max + 1)), d, rng)[:n_max]
        best = brute_force_best(x)
        try:
            _, cert = tukey_median(x)
            got = cert["depth"]
        except DegenerateInputError as err:
            got = err.best_depth
            assert best < guarantee(*x.shape), "brute force found a point of guaranteed depth"
        assert got >= best, (kind, x.tolist(), got, best)


def test_2d_raises_are_justified_by_exact_brute_force():
    """Every raise in 2-D: no representable arrangement vertex has the guaranteed depth (the
    deepest regions are polygons with such vertices), while some rational vertex does."""
    rng = np.random.default_rng(8)
    raised = 0
    for r in range(60):
        kind = ("radon", "duplicates")[r % 2]
        x = family(kind, int(rng.integers(4, 11)), 2, rng)
        try:
            tukey_median(x)
            continue
        except DegenerateInputError:
            raised += 1
        g = guarantee(*x.shape)
        deep = [v for v in _rational_vertices(x) if depth_2d_oracle(x, v) >= g]
        assert deep, "the centerpoint theorem guarantees a rational point of depth g"
        assert not any(all(Fraction(float(c)) == c for c in v) for v in deep)
        if raised >= 12:
            break
    assert raised > 0


# ----------------------------------------------------------------------------------------------
# the exact region depth used for screening and in the kernel
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("d", [2, 3, 4])
def test_region_depth_equals_halfspace_depth(d):
    rng = np.random.default_rng(20 + d)
    for r in range(12 if d < 4 else 6):
        kind = ("gaussian", "grid", "duplicates", "moment_int")[r % 4]
        x = family(kind, int(rng.integers(d + 1, 12 if d < 4 else 9)), d, rng)
        P, _ = ex._scale(x)
        if ex._affine_basis(P)[1] < d:
            continue
        idx, _, _, pos, neg = ex._hyperplanes(P, *PERMS[d], *PERMS[3])
        i, j = rng.integers(0, len(P), size=2)
        Q = np.vstack([P, (P[i] + P[j]) / 2, P.mean(axis=0), rng.normal(size=(4, d)) * 0.3])
        got = ex._region_depth(P, idx, pos, neg, Q, *PERMS[d])
        assert np.array_equal(got, halfspace_depth(P, Q))


# ----------------------------------------------------------------------------------------------
# batched 3-D kernel
# ----------------------------------------------------------------------------------------------


def _batch_sets(rng, b, n):
    kinds = [
        "gaussian",
        "uniform",
        "moment",
        "moment_int",
        "duplicates",
        "grid",
        "collinear",
        "axis_flat",
        "tilted",
        "scaled_small",
        "scaled_large",
        "shifted",
    ]
    sets = np.empty((b, n, 3))
    for i in range(b):
        kind = kinds[i % len(kinds)]
        x = family(kind, n, 3, rng)
        if x.shape[0] < n:
            x = np.vstack([x, x[rng.integers(0, x.shape[0], size=n - x.shape[0])]])
        sets[i] = x[:n]
    return sets


def test_batch_kernel_guarantee_on_every_set():
    rng = np.random.default_rng(31)
    for n in (4, 5, 7, 10, 13, 16):
        sets = _batch_sets(rng, 60, n)
        counts = rng.integers(1, n + 1, size=60)
        for c in (None, counts):
            pts, dep = exact3d_batch(sets, c, on_failure="flag")
            m = np.full(60, n) if c is None else counts
            for b in range(60):
                x = sets[b, : m[b]]
                if dep[b] == -1:  # flagged: tukey_median (retried inside) fails too
                    with pytest.raises(DegenerateInputError):
                        tukey_median(x)
                    continue
                assert dep[b] >= -(-m[b] // 4)
                assert halfspace_depth(x, pts[b])[0] == dep[b]


def test_batch_kernel_modes_agree():
    rng = np.random.default_rng(32)
    sets = rng.normal(size=(300, 10, 3))
    p1, d1 = exact3d_batch(sets, climb=True, verify=True)
    p2, d2 = exact3d_batch(sets, climb=True, verify=False)
    assert np.array_equal(p1, p2) and np.array_equal(d1, d2)  # region depth == depth3d_one
    p3, d3 = exact3d_batch(sets, climb=False)
    assert np.all(d3 >= 3) and np.all(d1 >= d3)
    # the registry's batch path (d = 3: the kernel with climb) and the LP path (scipy) reach
    # the same depth level on these sets
    p4, d4 = centerpoint_batch(sets[:40], "exact")
    assert np.array_equal(d4, d1[:40])
    single = np.array([centerpoint(s, "exact").depth for s in sets[:40]])
    assert np.array_equal(d4, single)


def test_batch_other_dimensions_and_large_n():
    rng = np.random.default_rng(33)
    sets2 = rng.normal(size=(5, 9, 2))
    pts, dep = centerpoint_batch(sets2, "exact")
    assert all(halfspace_depth(sets2[b], pts[b])[0] == dep[b] >= 3 for b in range(5))
    big = rng.normal(size=(2, BATCH_MAX_N + 3, 3))
    pts, dep = exact3d_batch(big)
    assert all(halfspace_depth(big[b], pts[b])[0] == dep[b] >= 5 for b in range(2))


def test_batch_failure_modes():
    found = None
    rng = np.random.default_rng(34)
    for _ in range(50):  # 5 points in 3-D: D_2 is usually the single Radon point
        x = rng.normal(size=(5, 3))
        try:
            tukey_median(x)
        except DegenerateInputError:
            found = x
            break
    assert found is not None
    bad = np.stack([found, np.random.default_rng(1).normal(size=(5, 3))])
    with pytest.raises(DegenerateInputError):
        exact3d_batch(bad)
    pts, dep = exact3d_batch(bad, on_failure="flag")
    assert dep[0] == -1 and dep[1] >= 2
    assert any(np.array_equal(pts[0], p) for p in found)  # fallback: a data point


@njit(cache=True)
def _user_kernel(bufs, counts, out):
    """A dynamics-style numba loop over padded buffers."""
    depths = np.empty(bufs.shape[0], dtype=np.int64)
    for b in range(bufs.shape[0]):
        depths[b] = exact3d_padded(bufs[b], counts[b], 0, True, False, out[b])
    return depths


def test_numba_callable_entries():
    rng = np.random.default_rng(35)
    bufs = np.full((40, 16, 3), np.nan)  # padding is never read
    counts = rng.integers(6, 17, size=40)
    for b in range(40):
        bufs[b, : counts[b]] = rng.normal(size=(counts[b], 3)) * 3.0 + 5.0
    out = np.empty((40, 3))
    dep = _user_kernel(bufs, counts, out)
    for b in range(40):
        x = bufs[b, : counts[b]]
        assert dep[b] >= -(-counts[b] // 4)
        assert halfspace_depth(x, out[b])[0] == dep[b]
    # pre-scaled single-set entry
    x = rng.normal(size=(10, 3))
    P = np.ldexp(x, -math.frexp(np.abs(x).max())[1])
    z, e = exact3d_one(P, 0, False, True)
    assert e >= 3 and halfspace_depth(P, z)[0] == e
    z, e = exact3d_one(P, 5, False, True)  # a level above the Tukey median depth: flagged
    assert e == -1 or halfspace_depth(P, z)[0] == e >= 5
    # invalid input of the padded entry
    o = np.empty(3)
    assert exact3d_padded(bufs[0], 0, 0, True, True, o) == -2
    assert exact3d_padded(bufs[0], 17, 0, True, True, o) == -2
    assert exact3d_padded(bufs[0], counts[0] + 1, 0, True, True, o) == -2  # NaN padding


# ----------------------------------------------------------------------------------------------
# registry and bad input
# ----------------------------------------------------------------------------------------------


def test_registry_entry():
    alg = get_algorithm("exact")
    assert alg.compute_batch is not None and alg.dims == (1, 2, 3, 4)
    assert alg.probability is None and not alg.randomized
    for n, d in [(10, 3), (12, 2), (7, 4), (1, 3)]:
        assert alg.guarantee(n, d) == math.ceil(n / (d + 1))
    assert alg.describe()["batched"]


def test_bad_input():
    with pytest.raises(ParameterError):
        tukey_median([[0.0, np.nan], [1.0, 2.0]])
    with pytest.raises(ParameterError):
        tukey_median([[0.0, np.inf], [1.0, 2.0]])
    with pytest.raises(ParameterError):
        tukey_median(np.zeros((3, 5)))  # d = 5
    with pytest.raises(ParameterError):
        tukey_median(np.zeros(4))  # not (n, d)
    with pytest.raises(ParameterError):
        tukey_median(np.zeros((0, 3)))
    with pytest.raises(ParameterError):
        tukey_median(np.random.default_rng(0).normal(size=(MAX_N[3] + 1, 3)))
    with pytest.raises(DegenerateInputError):
        tukey_median([[1.0, 0.0], [0.0, 5e-324], [1.0, 1.0]])  # no exact scaling to [-1, 1]
    with pytest.raises(ParameterError):
        centerpoint([["a", "b"]], "exact")
    sets = np.random.default_rng(0).normal(size=(3, 6, 3))
    with pytest.raises(ParameterError):
        exact3d_batch(sets[:, :, :2])
    with pytest.raises(ParameterError):
        exact3d_batch(sets, counts=[1, 2])
    with pytest.raises(ParameterError):
        exact3d_batch(sets, counts=[0, 2, 3])
    with pytest.raises(ParameterError):
        exact3d_batch(sets, counts=[1.5, 2, 3])
    with pytest.raises(ParameterError):
        exact3d_batch(sets, on_failure="ignore")
    bad = sets.copy()
    bad[1, 0, 0] = np.nan
    with pytest.raises(ParameterError):
        exact3d_batch(bad)
    tiny = sets.copy()
    tiny[2, 0, 0] = 5e-324  # beside a coordinate 4: no exact power-of-two scaling
    tiny[2, 0, 1] = 4.0
    with pytest.raises(DegenerateInputError, match="point_sets"):
        exact3d_batch(tiny)


# ----------------------------------------------------------------------------------------------
# the per-set 3-D kernel of the dynamics: paper-3d regression sets (issue 6)
# ----------------------------------------------------------------------------------------------

_DATA = Path(__file__).parent / "data"


def _fixture_sets():
    out = []
    for name in ("paper3d_rounding_failures.json", "paper3d_rounding_hard_sets.json"):
        doc = json.loads((_DATA / name).read_text())
        for s in doc["sets"]:
            pts = np.array([[float.fromhex(c) for c in p] for p in s["points"]])
            out.append(pytest.param(pts, id=f"{doc['commit']}-run{s['run']}-t{s['t']}"))
    return out


@pytest.mark.parametrize("pts", _fixture_sets())
def test_paper3d_rounding_sets_get_a_rigorous_tight_bound(pts):
    """Sets on which ``centerpoint_3d`` aborted the paper-3d experiment (the set collapsed to a
    cluster a few ulps to 1e-4 wide plus far points; D_k holds no double). The kernel returns its
    point's exact depth and, below k, a distance bound within the dynamics' rounding-level
    tolerance 2**-40 * max|x| (``ROUNDING_TOL_REL``, not raised) whose certificate is checked
    with the rational oracle: a point of D_k within the bound."""
    from test_magnitudes import check_kernel_bound

    from ppadrc.dynamics import ROUNDING_TOL_REL

    m = len(pts)
    out = np.empty(3)
    cert = np.empty((2, 3))
    dep, k, viol, e = centerpoint_3d_certified(pts, m, out, cert)
    check_kernel_bound(pts, out, dep, k, viol, cert, e)
    assert viol <= np.abs(pts).max() * ROUNDING_TOL_REL
    assert centerpoint_3d(pts, m, np.empty(3)) == (dep, k, viol)
