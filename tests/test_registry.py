"""The centerpoint registry's contract (``ppadrc.geometry.registry``): lookup, refusals, the
result's evidence and JSON, determinism of ``rng``, the batch fallback."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ppadrc.errors import ParameterError
from ppadrc.geometry import registry
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.geometry.registry import (
    DEFAULT_SEED,
    CenterpointAlgorithm,
    CenterpointResult,
    algorithms,
    centerpoint,
    centerpoint_batch,
    get_algorithm,
)

POINTS = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0], [1.0, 2.0], [3.0, 1.0]])


def test_every_implementation_is_registered_once_under_its_name():
    algs = algorithms()
    assert sorted(algs) == sorted(registry._IMPLEMENTATIONS)
    assert all(a.name == name for name, a in algs.items())
    with pytest.raises(ValueError, match="registered twice"):
        registry.register(algs["exact"])
    assert algorithms() is not registry._REGISTRY  # a copy: callers cannot unregister


def test_unknown_algorithm_names_the_known_ones():
    with pytest.raises(ParameterError) as exc:
        get_algorithm("nope")
    assert exc.value.parameter == "algorithm"
    assert "'nope'" in str(exc.value)
    assert all(name in str(exc.value) for name in registry._IMPLEMENTATIONS)


def test_describe_holds_every_declared_field():
    radon = get_algorithm("radon").describe()
    assert radon == {
        "name": "radon",
        "summary": get_algorithm("radon").summary,
        "guarantee": get_algorithm("radon").guarantee_text,
        "guarantee_probability": 0.999,
        "complexity": get_algorithm("radon").complexity,
        "reference": get_algorithm("radon").reference,
        "dims": None,
        "max_n": None,
        "randomized": True,
        "batched": False,
    }
    ex = get_algorithm("exact2d").describe()
    assert ex["dims"] == [2] and ex["batched"] is True and ex["randomized"] is False
    assert get_algorithm("tverberg").describe()["max_n"] == 2000


def test_algorithm_entries_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        get_algorithm("exact").name = "other"


@pytest.mark.parametrize(
    "alg, pts, match",
    [
        ("exact2d", np.zeros((5, 3)), r"supports d in \(2,\); got d=3"),
        ("median", np.zeros((5, 2)), r"supports d in \(1,\); got d=2"),
        ("tverberg", np.arange(2001.0).reshape(2001, 1), r"limited to n <= 2000; got n=2001"),
    ],
)
def test_unsupported_input_is_refused_naming_points(alg, pts, match):
    for call in (lambda: centerpoint(pts, alg), lambda: centerpoint_batch(pts[None], alg)):
        with pytest.raises(ParameterError, match=match) as exc:
            call()
        assert exc.value.parameter == "points"


def test_tverberg_at_its_limit_is_accepted():
    registry._check_supported(get_algorithm("tverberg"), 2000, 1)
    registry._check_supported(get_algorithm("exact"), 10**6, 4)


def test_result_reports_the_exact_depth_and_the_guarantee():
    r = centerpoint(POINTS, "exact2d")
    assert isinstance(r, CenterpointResult) and r.algorithm == "exact2d"
    assert r.point.shape == (2,) and r.point.dtype == np.float64
    assert r.depth == int(halfspace_depth(POINTS, r.point[None, :])[0])
    assert r.guarantee == get_algorithm("exact2d").guarantee(6, 2) == 2
    assert r.probability is None
    j = r.to_json()
    assert j == {
        "algorithm": "exact2d",
        "point": [float(v) for v in r.point],
        "depth": r.depth,
        "guarantee": 2,
        "guarantee_probability": None,
        "meets_guarantee": r.depth >= 2,
        "certificate": r.certificate,
    }
    assert isinstance(j["depth"], int) and isinstance(j["guarantee"], int)


def test_verify_false_skips_the_depth():
    r = centerpoint(POINTS, "exact2d", verify=False)
    assert r.depth is None
    j = r.to_json()
    assert j["depth"] is None and j["meets_guarantee"] is None


def test_meets_guarantee_is_depth_at_least_guarantee():
    base = dict(point=np.zeros(2), probability=None, algorithm="x")
    assert CenterpointResult(depth=2, guarantee=2, **base).to_json()["meets_guarantee"] is True
    assert CenterpointResult(depth=1, guarantee=2, **base).to_json()["meets_guarantee"] is False
    assert CenterpointResult(depth=3, guarantee=2, **base).certificate == {}


def test_radon_probability_is_reported():
    r = centerpoint(np.random.default_rng(3).standard_normal((40, 2)), "radon")
    assert r.probability == 0.999 and r.to_json()["guarantee_probability"] == 0.999


def test_rng_none_is_the_default_seed_and_seeds_give_independent_draws():
    pts = np.random.default_rng(5).standard_normal((60, 3))
    a = centerpoint(pts, "radon").point
    b = centerpoint(pts, "radon", rng=DEFAULT_SEED).point
    c = centerpoint(pts, "radon", rng=np.random.default_rng(DEFAULT_SEED)).point
    assert DEFAULT_SEED == 0
    assert np.array_equal(a, b) and np.array_equal(a, c)
    others = [centerpoint(pts, "radon", rng=s).point for s in (1, 2, 3)]
    assert any(not np.array_equal(a, o) for o in others)
    g = np.random.default_rng(9)
    assert registry._generator(g) is g


def test_batch_with_a_kernel_and_the_fallback_loop_agree_with_single_calls():
    rng = np.random.default_rng(11)
    sets = rng.standard_normal((3, 9, 2))
    pts, depths = centerpoint_batch(sets, "exact2d")
    assert pts.shape == (3, 2) and depths.shape == (3,)
    for k in range(3):
        assert depths[k] == halfspace_depth(sets[k], pts[k][None, :])[0]
    # tverberg has no batched kernel: the loop, with depths computed exactly
    assert get_algorithm("tverberg").compute_batch is None
    tp, td = centerpoint_batch(sets, "tverberg")
    assert tp.shape == (3, 2) and td.dtype == np.int64
    for k in range(3):
        single = centerpoint(sets[k], "tverberg")
        assert np.array_equal(tp[k], single.point) and td[k] == single.depth


def test_batch_fallback_draws_from_one_generator_in_order():
    sets = np.random.default_rng(4).standard_normal((4, 30, 2))
    pts, _ = centerpoint_batch(sets, "radon", rng=7)
    g = np.random.default_rng(7)
    alg = get_algorithm("radon")
    for k in range(4):
        p, _ = alg.compute(sets[k], g)
        assert np.array_equal(pts[k], p)
    assert np.array_equal(pts, centerpoint_batch(sets, "radon", rng=7)[0])


def test_a_registered_algorithm_needs_its_declared_fields():
    fields = {f.name for f in dataclasses.fields(CenterpointAlgorithm)}
    assert {"name", "guarantee", "compute", "probability", "dims", "max_n"} <= fields
    alg = CenterpointAlgorithm(
        name="t",
        summary="",
        guarantee=lambda n, d: 1,
        guarantee_text="",
        complexity="",
        reference="",
        compute=lambda p, g: (p[0], {}),
    )
    assert alg.compute_batch is None and alg.probability is None and alg.dims is None
    assert alg.max_n is None and alg.randomized is False


def test_default_algorithms():
    assert centerpoint(POINTS).algorithm == "exact"
    sets = np.stack([POINTS, POINTS[::-1]])
    pts, depths = centerpoint_batch(sets)
    ref, ref_depths = centerpoint_batch(sets, "exact2d")
    assert np.array_equal(pts, ref) and np.array_equal(depths, ref_depths)
