"""Cross-check exact depth against the external data-depth package (skipped when absent).

data-depth returns depth / n; multiply by n and round. Install: see README (torch CPU first)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from conftest import scaled
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.testing.strategies import point_sets

dd = pytest.importorskip("depth.model.multivariate", reason="data-depth not installed")

pytestmark = pytest.mark.crosscheck


@settings(max_examples=scaled(150))
@given(st.data())
def test_depth_agrees_with_data_depth(data):
    """All point-set families (degenerate ones included); queries are data points and random
    points. Queries *near* a degenerate position (a rounded midpoint of two data points) are
    excluded here, and so are sets with tiny non-zero coordinates (below 1e-6): data-depth
    decides both with a floating-point tolerance, see below."""
    d = data.draw(st.sampled_from([2, 3]))
    pts = data.draw(point_sets(d=d, n_min=2, n_max=25))
    nz = np.abs(pts[pts != 0])
    assume(nz.size == 0 or nz.min() >= 1e-6)
    seed = data.draw(st.integers(0, 2**31))
    rng = np.random.default_rng(seed)
    qs = np.vstack([pts[: min(3, len(pts))], rng.normal(size=(3, d)) * np.abs(pts).max()])
    ref = np.rint(np.asarray(dd.halfspace(qs, pts, exact=True, method="recursive")) * len(pts))
    assert np.array_equal(ref.astype(int), halfspace_depth(pts, qs))


def test_rounded_midpoints_exact_oracle_decides():
    """On the rounded midpoint q = fl((p0 + p1)/2) of two points, q is exactly on the segment
    only sometimes; ppadrc agrees with the exact Fraction oracle every time, data-depth's
    'exact' method (floating-point tolerance) does not."""
    from oracles import depth_2d_oracle

    ours = theirs = 0
    for s in range(200):
        P = np.random.default_rng(s).normal(size=(2, 2))
        q = P.mean(axis=0)
        truth = depth_2d_oracle(P, q)
        ours += int(halfspace_depth(P, q)[0] == truth)
        theirs += int(
            round(dd.halfspace(q[None], P, exact=True, method="recursive")[0] * 2) == truth
        )
    assert ours == 200
    assert theirs < 200


def test_depth_agrees_with_data_depth_large_2d():
    rng = np.random.default_rng(7)
    pts, qs = rng.normal(size=(1000, 2)), rng.normal(size=(200, 2))
    ref = np.rint(np.asarray(dd.halfspace(qs, pts, exact=True, method="recursive")) * 1000)
    assert np.array_equal(ref.astype(int), halfspace_depth(pts, qs))


def test_tiny_coordinates_exact_oracle_decides():
    """Found by the cross-check: with points (0, 0) and (1e-18, 1e-36), data-depth's 'exact'
    method gives depth 2 to both data points (its tolerance merges them); the exact answer is 1
    (a line through one point can leave the other outside), which ppadrc returns."""
    from oracles import depth_2d_oracle

    P = np.array([[0.0, 0.0], [1e-18, 1e-36]])
    truth = [depth_2d_oracle(P, q) for q in P]
    assert truth == [1, 1]
    assert halfspace_depth(P, P).tolist() == truth
    theirs = np.rint(np.asarray(dd.halfspace(P, P, exact=True, method="recursive")) * 2)
    assert theirs.astype(int).tolist() != truth
