"""ppadrc reproduce: every target runs (small run counts), writes PNG + SVG and a record that
states scenario, seed, runs and the paper's values; the numeric helpers against independent
computations; bad input; the core install does not import the optional libraries."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ppadrc.errors import ParameterError
from ppadrc.scenario import load_scenario

pytest.importorskip("matplotlib")

from ppadrc.figures import target_names  # noqa: E402
from ppadrc.figures._common import Context  # noqa: E402
from ppadrc.figures.cli import add_parser  # noqa: E402
from ppadrc.figures.hulls import l_k, membership_curve, theorem3_bound  # noqa: E402
from ppadrc.figures.mahalanobis import mahalanobis_sq, p_sim, p_theory  # noqa: E402
from ppadrc.figures.privacy import rho_formula  # noqa: E402
from ppadrc.figures.reproduce import reproduce  # noqa: E402

#: small settings for the default test run (the paper's 1000 × 1000 is the benchmark)
SMALL = {"runs": 6, "iterations": 15, "workers": 1}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ppadrc")
    add_parser(p.add_subparsers(dest="command"))
    return p


# ------------------------------------------------------------------------------ helpers
coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False, width=32)


@given(
    pts=st.lists(st.tuples(coord, coord), min_size=3, max_size=8, unique=True),
    qs=st.lists(st.tuples(coord, coord), min_size=1, max_size=20),
    r=st.floats(0, 5, allow_nan=False),
)
def test_membership_2d_matches_rectangle_oracle(pts, qs, r):
    """In 2-D with noise on x_2, C(r) = [min x_1, max x_1] × [min x_2 − r, max x_2 + r]."""
    x0, xi = np.array(pts, dtype=float), np.array(qs, dtype=float)
    got = membership_curve(x0, [1], xi, np.array([r]))[0]
    lo, hi = x0.min(axis=0), x0.max(axis=0)
    inside = (
        (xi[:, 0] >= lo[0])
        & (xi[:, 0] <= hi[0])
        & (xi[:, 1] >= lo[1] - r)
        & (xi[:, 1] <= hi[1] + r)
    )
    # hull_contains decides the free coordinate with tolerance 1e-9 x scale: skip the knife edge
    edge = np.minimum(np.abs(xi[:, 0] - lo[0]), np.abs(xi[:, 0] - hi[0])) <= 1e-7
    if np.any(edge):
        return
    assert got == pytest.approx(inside.mean(), abs=0)


def test_membership_agrees_with_hull_C_in_3d():
    from ppadrc.geometry.hull import hull_C, hull_contains

    rng = np.random.default_rng(3)
    x0 = rng.uniform(-1, 1, (10, 3))
    xi = rng.normal(0, 0.8, (300, 3))
    for r in (0.0, 0.3, 1.0):
        direct = hull_contains(hull_C(x0, [0], r), xi).mean()
        assert membership_curve(x0, [0], xi, np.array([r]))[0] == direct


def test_theorem3_bound_values():
    r = np.array([0.0, 1.0, 3.0])
    assert theorem3_bound([1.0], [0.0], r) == pytest.approx([0.0, 0.0, 1 - 1 / 9])
    assert theorem3_bound([1.0], [1.0], r) == pytest.approx([0.0, 0.75, 1 - 1 / 16])
    # product over the noisy dimensions; l + r <= 0 gives 0
    two = theorem3_bound([1.0, 4.0], [1.0, 1.0], [3.0])[0]
    assert two == pytest.approx((1 - 1 / 16) * (1 - 4 / 16))
    assert theorem3_bound([1.0], [-2.0], [1.0])[0] == 0.0


def test_l_k_is_distance_to_the_nearer_end():
    x0 = np.array([[0.0, -1.0], [1.0, 3.0]])
    assert l_k(x0, [1], np.array([0.5, 0.0])) == pytest.approx([1.0])
    assert l_k(x0, [1], np.array([0.5, 2.5])) == pytest.approx([0.5])


def test_mahalanobis_plug_in_identity():
    """With the sample mean and covariance (ddof 1), mean D_M² = d (R − 1)/R exactly."""
    rng = np.random.default_rng(0)
    xi = rng.normal(size=(50, 3)) @ np.array([[1, 0, 0], [0.5, 2, 0], [0, 0.3, 0.2]])
    m, S = xi.mean(axis=0), np.cov(xi, rowvar=False)
    d2 = mahalanobis_sq(xi, m, S)
    direct = np.einsum("ij,jk,ik->i", xi - m, np.linalg.inv(S), xi - m)
    assert d2 == pytest.approx(direct, rel=1e-10)
    assert d2.mean() == pytest.approx(3 * 49 / 50, rel=1e-12)
    assert p_sim(d2, [np.inf, -1.0]).tolist() == [1.0, 0.0]
    assert p_theory(2, [1.0, 2.0, 4.0]).tolist() == [0.0, 0.0, 0.5]


def test_rho_formula_is_the_library_rho():
    sc = load_scenario("paper-privacy")
    for lam, ups in ((0.7, 0.65), (2.0, 0.75), (3.9, 0.98)):
        s2 = sc.replace(noise=dict(sc.noise, scale=lam, decay=ups))
        assert float(rho_formula(s2.n_agents, lam, ups, s2.gamma_l)) == pytest.approx(s2.rho())
    assert math.isinf(float(rho_formula(6, 2.0, 0.5, 0.4)))


# ------------------------------------------------------------------------------ targets
@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    doc = reproduce("all", out, seed=0, **SMALL)
    return out, doc


def test_every_target_writes_png_svg_and_a_record(small_run):
    out, doc = small_run
    names = [f["name"] for f in doc["figures"]]
    assert names == target_names()
    index = json.loads((out / "reproduce.json").read_text())
    assert [f["name"] for f in index["figures"]] == names
    from PIL import Image

    for f in doc["figures"]:
        png, svg = out / f"{f['name']}.png", out / f"{f['name']}.svg"
        assert png.stat().st_size > 5000 and svg.read_text().lstrip().startswith("<?xml")
        w, h = Image.open(png).size
        assert w >= 500 and h >= 400
        assert f["schema"] == "ppadrc.figure/v1" and f["scenarios"] and f["paper_figure"]
        assert f["status"] == "ok", (f["name"], f["differences"])
        if f["runs"] is not None:  # a simulated figure states seed, runs and iterations
            assert (f["seed"], f["runs"], f["iterations"]) == (0, SMALL["runs"], 15)
        # the paper's value beside ours: every target has at least one row with both
        assert any(n["paper"] is not None and n["ours"] is not None for n in f["numbers"]), f[
            "name"
        ]
    assert (out / "reproduce.md").read_text().count("![") == len(names)


def test_records_hold_the_papers_numbers(small_run):
    _, doc = small_run
    figs = {f["name"]: f for f in doc["figures"]}
    paper = {(f["name"], n["quantity"]): n["paper"] for f in doc["figures"] for n in f["numbers"]}
    assert paper[("final-2d", "sample mean of ξ")] == [-0.160, 0.239]
    assert paper[("final-3d", "sample mean of ξ")] == [0.051, 0.250, -0.312]
    h2 = {n["quantity"]: n for n in figs["hausdorff-2d"]["numbers"]}
    assert h2["μ(A)"]["paper"] == 1.77 and h2["δ(A, C) = D_H(A, C) at r = 0.3"]["paper"] == 0.919
    assert [
        h2[f"case {j} (λ = {lam}, υ = {u}): var(ξ_2)"]["paper"]
        for j, (lam, u) in enumerate(((2.0, 0.75), (2.5, 0.75), (2.5, 0.85)), 1)
    ] == [0.066, 0.117, 0.219]
    pv = {n["quantity"]: n for n in figs["privacy"]["numbers"]}
    assert pv["bound coefficient ρ·dist² (D_α <= coefficient × α)"]["paper"] == 0.9374
    # Theorem 4's ρ·dist² for Section VI-C, and the paper's number with (υ − (1 − γ_l))²
    assert pv["bound coefficient ρ·dist² (D_α <= coefficient × α)"]["ours"] == pytest.approx(
        6 * 0.75**2 / (2 * 4 * (0.75**2 - 0.36)) * 0.05, rel=1e-9
    )
    assert (
        round(
            pv["the paper's coefficient recomputed with (υ − (1 − γ_l))² for υ² − (1 − γ_l)²"][
                "ours"
            ],
            3,
        )
        == 0.937
    )


def test_hausdorff_membership_cross_check_in_record(small_run):
    _, doc = small_run
    for name in ("hausdorff-2d", "hausdorff-3d"):
        f = next(f for f in doc["figures"] if f["name"] == name)
        rows = [n for n in f["numbers"] if "P^Si{ξ ∈ C} at r = 0.3" in n["quantity"]]
        assert len(rows) == 3
        for n in rows:  # hull_C membership == the exact split (stated in the note)
            assert n["note"].endswith(f"{n['ours']:.4f}")


def test_svg_is_deterministic(tmp_path):
    a = reproduce("hulls-abc,rho-surface", tmp_path / "a")
    b = reproduce("hulls-abc,rho-surface", tmp_path / "b")
    for fa, fb in zip(a["figures"], b["figures"]):
        assert (tmp_path / "a" / f"{fa['name']}.svg").read_bytes() == (
            tmp_path / "b" / f"{fb['name']}.svg"
        ).read_bytes()


def test_simulation_cache_is_reused(tmp_path):
    ctx = Context(tmp_path, runs=4, iterations=15, workers=1)
    sc, _ = ctx.scenario("paper-2d")
    first = ctx.simulate(sc)["finals"]
    ctx2 = Context(tmp_path, runs=4, iterations=15, workers=1)
    again = ctx2.simulate(sc)["finals"]  # from the on-disk checkpoint
    assert np.array_equal(first, again)
    from ppadrc.dynamics import run_batch

    direct, _, _ = run_batch(sc, 0, range(4))
    assert np.array_equal(first, direct)


@pytest.mark.slow
def test_hausdorff_3d_at_paper_T_reports_the_engine_stop(tmp_path):
    """With noise on x_1 only (Section VI-B), the exact 3-D engine stops (README finding)."""
    doc = reproduce("hausdorff-3d", tmp_path, runs=2, workers=1)
    f = doc["figures"][0]
    assert f["status"] == "partial"
    stops = [n for n in f["numbers"] if n["quantity"].endswith("simulation")]
    assert stops and all(n["ours"] == "stopped" for n in stops)
    assert (tmp_path / "hausdorff-3d.png").exists()


# ------------------------------------------------------------------------------ CLI, errors
def test_cli_list_and_run(tmp_path):
    args = _parser().parse_args(["reproduce", "--list"])
    listed = args.func(args)
    assert [t["name"] for t in listed["targets"]] == target_names()
    args = _parser().parse_args(
        ["reproduce", "--figure", "initial-2d", "--out", str(tmp_path), "--no-progress"]
    )
    doc = args.func(args)
    assert doc["figures"][0]["files"]["png"].endswith("initial-2d.png")


@pytest.mark.parametrize(
    "argv, parameter",
    [
        (["reproduce", "--figure", "fig-99"], "figure"),
        (["reproduce", "--figure", " "], "figure"),
        (["reproduce", "--figure", "final-2d", "--runs", "1"], "runs"),
        (["reproduce", "--figure", "final-2d", "--iterations", "0"], "iterations"),
        (["reproduce", "--figure", "final-2d", "--seed", "-1"], "seed"),
    ],
)
def test_bad_input_names_the_parameter(tmp_path, argv, parameter):
    args = _parser().parse_args([*argv, "--out", str(tmp_path / "o")])
    with pytest.raises(ParameterError) as ei:
        args.func(args)
    assert ei.value.parameter == parameter
    assert not (tmp_path / "o").exists()


def test_missing_matplotlib_names_the_extra(monkeypatch):
    from ppadrc.figures._common import require_matplotlib

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ParameterError) as ei:
        require_matplotlib()
    assert ei.value.parameter == "plots" and "ppadrc[plots]" in str(ei.value)


def test_core_imports_do_not_pull_optional_libraries():
    code = (
        "import sys, ppadrc.figures, ppadrc.figures.cli, ppadrc.sweep, ppadrc.sweep.cli, "
        "ppadrc.scenario\n"
        "bad = [m for m in ('matplotlib', 'pyarrow', 'pandas', 'dask', 'distributed', 'tqdm') "
        "if m in sys.modules]\n"
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
