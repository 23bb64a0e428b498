"""Large-n certificates of the cutting-plane centerpoint (group depths), the bracket's escalating
group sizes, and the bench rules that go with them (method switch, batch depths)."""

from __future__ import annotations

import numpy as np
import pytest

from ppadrc.bench import BenchSpec, run_bench
from ppadrc.errors import DegenerateInputError, ParameterError
from ppadrc.geometry.cutting_plane import GROUP_CERT_MIN_N, cutting_plane_centerpoint, guarantee
from ppadrc.geometry.depth import halfspace_depth
from ppadrc.geometry.depth_bounds import GROUP_SIZE, depth_brackets, verify_bracket
from ppadrc.geometry.exact import MAX_N, _compute_batch


def _check_group_certificate(pts: np.ndarray, p: np.ndarray, cert: dict) -> None:
    """The certificate re-checked from scratch: the groups partition the points, each recorded
    group depth is the exact depth of p in its group, their sum is the bound, >= g, and the
    exact depth of p in the whole set is at least the bound."""
    n, d = pts.shape
    groups = cert["groups"]
    assert sorted(i for g in groups for i in g) == list(range(n))
    got = [int(halfspace_depth(pts[g], p[None])[0]) for g in groups]
    assert got == cert["group_depths"]
    assert sum(got) == cert["depth_lower_bound"] >= guarantee(n, d) == cert["guarantee"]
    assert int(halfspace_depth(pts, p[None])[0]) >= cert["depth_lower_bound"]


@pytest.mark.parametrize("dist", ["gaussian", "uniform"])
def test_4d_above_threshold_is_certified_by_group_depths(dist):
    rng = np.random.default_rng(11)
    n = GROUP_CERT_MIN_N[4] + 50
    pts = rng.normal(size=(n, 4)) if dist == "gaussian" else rng.uniform(-1, 1, size=(n, 4))
    p, cert = cutting_plane_centerpoint(pts)
    assert cert["depth_method"] == "group_depths" and "depth" not in cert
    _check_group_certificate(pts, p, cert)


def test_at_threshold_the_certificate_stays_exact():
    """n <= GROUP_CERT_MIN_N[4]: the old behaviour, exact depth in the certificate."""
    pts = np.random.default_rng(3).normal(size=(60, 4))
    assert 60 <= GROUP_CERT_MIN_N[4]
    p, cert = cutting_plane_centerpoint(pts)
    assert cert["depth_method"] == "exact" and "depth_lower_bound" not in cert
    assert cert["depth"] == int(halfspace_depth(pts, p[None])[0]) >= guarantee(60, 4)


def test_batch_reports_exact_depths_even_with_group_certificates():
    rng = np.random.default_rng(5)
    sets = rng.normal(size=(2, GROUP_CERT_MIN_N[4] + 20, 4))
    pts, deps = _compute_batch(sets, rng)
    for b in range(2):
        assert deps[b] == int(halfspace_depth(sets[b], pts[b][None])[0])
        assert deps[b] >= guarantee(sets.shape[1], 4)


def test_bracket_target_escalates_group_sizes_and_stays_certified():
    """On the moment curve in 4-D (max depth close to n/5) the groups of GROUP_SIZE[4] points
    fall short of g; with target=g larger groups are tried. Both brackets are certified."""
    t = np.random.default_rng(2).uniform(-1, 1, size=240)
    pts = np.stack([t, t**2, t**3, t**4], axis=1)
    assert pts.shape[0] > GROUP_SIZE[4]
    q, _ = cutting_plane_centerpoint(pts)
    exact = int(halfspace_depth(pts, q[None])[0])
    assert exact >= guarantee(240, 4)
    plain = depth_brackets(pts, q, exact_budget=0)[0]
    aimed = depth_brackets(pts, q, exact_budget=0, target=exact)[0]
    for br in (plain, aimed):
        assert br.lower <= exact <= br.upper
        assert verify_bracket(pts, q, br)
    assert aimed.lower > plain.lower  # measured: 49 against 39 (exact 53)
    # the target only changes the lower bound's groups, not the upper bound
    assert aimed.upper == plain.upper


def test_bracket_target_is_validated():
    with pytest.raises(ParameterError) as exc:
        depth_brackets(np.zeros((3, 2)), np.zeros(2), target=-1)
    assert exc.value.parameter == "target"


def test_slow_calls_do_not_carry_over_the_method_switch():
    """exact in 2-D: n <= MAX_N[2] is the LP Tukey median, above it cutting planes. With a
    tiny max_call_seconds every call is 'slow'; the cell just above the switch still runs in
    full, the next one (same method as its slow predecessor) is a probe: warm-up and one timed
    repeat, with time and depth."""
    n0, n1, n2 = 20, MAX_N[2] + 10, MAX_N[2] + 20
    spec = BenchSpec(
        algorithms=("exact",),
        dims=(2,),
        ns=(n0, n1, n2),
        distributions=("gaussian",),
        repeats=2,
        max_call_seconds=1e-9,
        crosscheck=(),
        baseline=(),
    )
    out = run_bench(spec, progress=False)
    by_n = {c["n"]: c for c in out["cells"]}
    assert by_n[n0]["status"] == "ok" and "probe" not in by_n[n0]
    assert by_n[n1]["status"] == "ok" and "probe" not in by_n[n1]
    assert by_n[n2]["status"] == "ok"
    assert by_n[n2]["probe"].startswith(f"one timed repeat only: a call at n={n1} already took")
    assert by_n[n2]["time"]["n"] == 1 and by_n[n2]["depth"]["count"] >= 1


def test_batch_skipped_when_exact_depth_is_out_of_reach():
    spec = BenchSpec(
        algorithms=("exact",),
        dims=(3,),
        ns=(20,),
        distributions=("gaussian",),
        repeats=1,
        depth_max_n={3: 10},
        crosscheck=(),
        baseline=(),
    )
    (cell,) = run_bench(spec, progress=False)["cells"]
    assert cell["batch"]["status"] == "skipped"
    assert cell["batch"]["reason"].startswith("batched depths are exact: n=20 > depth_max_n[3]")
    assert cell["depth"]["method"] == "certified_bounds"


@pytest.mark.parametrize("d, n", [(3, 100), (4, 300)])
def test_flat_up_to_rounding_is_refused_at_once(d, n):
    """Points of a tilted hyperplane computed in floating point (the bench's near_degenerate
    class): full-dimensional only by rounding noise; refused before any depth work."""
    rng = np.random.default_rng(7)
    q, _ = np.linalg.qr(rng.normal(size=(d, d)))
    pts = rng.normal(size=(1, d)) + rng.normal(size=(n, d - 1)) @ q[:, : d - 1].T
    with pytest.raises(DegenerateInputError, match="flat up to rounding") as exc:
        cutting_plane_centerpoint(pts)
    assert exc.value.guarantee == guarantee(n, d) and exc.value.best_depth == -1


def test_thin_but_above_rounding_is_still_solved():
    """A plane with 1e-12 noise is thin, not flat up to rounding: still certified."""
    rng = np.random.default_rng(12)
    pts = rng.normal(size=(200, 3))
    pts[:, -1] = 0.1 * pts[:, :-1].sum(axis=1) + 1e-12 * rng.normal(size=200)
    p, cert = cutting_plane_centerpoint(pts)
    assert cert["depth"] == int(halfspace_depth(pts, p[None])[0]) >= guarantee(200, 3)
