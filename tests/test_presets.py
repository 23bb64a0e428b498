"""Tests of the shipped presets (ppadrc/presets/*.json): the paper's reading, stated explicitly,
and the paper's hypotheses on every round of the graphs they generate."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest

from ppadrc import dynamics
from ppadrc.network.from_scenario import build_graphs, graph_is_random, hypothesis_report
from ppadrc.presets import _generate
from ppadrc.scenario import PRESETS, load_scenario

SEEDS = range(4)
RUNS = range(25)


def _raw(name: str) -> dict:
    return json.loads((resources.files("ppadrc") / "presets" / f"{name}.json").read_text())


def _graphs(sc):
    """The graph sequences of SEEDS x RUNS runs (one shared sequence for fixed graphs)."""
    if not graph_is_random(sc):
        yield build_graphs(sc)
        return
    for seed in SEEDS:
        for run in RUNS:
            yield build_graphs(sc, dynamics.run_streams(seed, run)["graph"])


def _rooted_rounds(a: np.ndarray) -> np.ndarray:
    """Independent oracle: Ḡ(t) has a vertex v whose values reach everybody (boolean closure
    by repeated squaring of I + A, with A[i, j] = j sends to i)."""
    n = a.shape[-1]
    r = (a | np.eye(n, dtype=bool)).astype(np.int64)
    for _ in range(int(np.ceil(np.log2(max(n, 2))))):
        r = np.minimum(r @ r, 1)
    return np.any(np.all(r > 0, axis=-2), axis=-1)


def test_presets_exist():
    assert set(PRESETS) == {
        "paper-2d",
        "paper-2d-partial",
        "paper-3d",
        "paper-3d-approx",
        "paper-privacy",
        "paper-privacy-prime",
    }


def test_paper_3d_approx_is_paper_3d_with_the_n6_option():
    """The same robots, faults, noise and steps as paper-3d; the depth-n/6 option; k >= 6
    normal in-neighbours (n_f = 1 < ceil(m/6) needs m >= 7)."""
    a, b = _raw("paper-3d-approx"), _raw("paper-3d")
    assert a.pop("centerpoint_depth") == "n/6"
    assert a["graph"].pop("min_normal_in") == 6 and b["graph"].pop("min_normal_in") == 5
    for key in ("initial_states", "faulty", "graph", "noise", "step_size", "centerpoint"):
        assert a[key] == b[key], key


@pytest.mark.parametrize("name", PRESETS)
def test_preset_states_the_papers_reading(name):
    raw = _raw(name)
    assert raw["include_self"] is False  # stated explicitly, not left to a default
    assert raw["graph"]["max_window"] == 1
    assert "paper's reading" in raw["notes"]["include_self"]
    assert "N_i^in" in raw["notes"]["graph"]
    assert load_scenario(name).reading == "paper"


@pytest.mark.parametrize("name", PRESETS)
def test_preset_graphs_satisfy_the_papers_condition_every_round(name):
    """n_f(t)·(d+1) < |N_i^in(t)| (i ∉ N_i^in) for every (t, i), counted here from the
    adjacency, and Ḡ(t) rooted every round, over many seeds' graphs; the hypothesis report
    agrees."""
    sc = load_scenario(name)
    nb, d = sc.n_normal, sc.dimension
    n_in_seen: set[int] = set()
    count = 0
    for adj in _graphs(sc):
        assert adj.shape == (sc.iterations, sc.n_agents, sc.n_agents)
        assert not np.diagonal(adj, axis1=1, axis2=2).any()  # i never hears itself
        n_in = adj[:, :nb, :].sum(axis=2)
        n_f = adj[:, :nb, nb:].sum(axis=2)
        assert np.all((d + 1) * n_f < n_in), int(np.count_nonzero((d + 1) * n_f >= n_in))
        assert _rooted_rounds(adj[:, :nb, :nb]).all()
        rep = hypothesis_report(sc, adj)
        assert rep.ok and rep.fault.printed_ok and rep.reading == "paper"
        assert rep.reachability.n_windows == sc.iterations and rep.reachability.longest == 1
        n_in_seen |= set(np.unique(n_in).tolist())
        count += 1
    assert count == (len(SEEDS) * len(RUNS) if graph_is_random(sc) else 1)
    if name.startswith("paper-2d"):  # both faulty robots + k in 5..7 normal ones
        assert n_in_seen == {7, 8, 9}
    elif name == "paper-3d":  # one faulty robot + k in 5..9 normal ones
        assert n_in_seen == {6, 7, 8, 9, 10}
    elif name == "paper-3d-approx":  # one faulty robot + k in 6..9 normal ones (n_f < m/6)
        assert n_in_seen == {7, 8, 9, 10}
        assert np.all(rep.fault.g == -(-rep.fault.m // 6))
    else:  # complete graph: 4 normal + 1 faulty
        assert n_in_seen == {5}


def test_include_self_variant_of_paper_2d_is_counted_honestly():
    sc = load_scenario("paper-2d").replace(include_self=True, iterations=300)
    adj = build_graphs(sc, dynamics.run_streams(0, 0)["graph"])
    rep = hypothesis_report(sc, adj)
    assert rep.reading == "include_self" and rep.ok
    assert np.array_equal(rep.fault.m, rep.fault.n_in + 1)
    # the old preset (k >= 4 normal in-neighbours, self included) met only the variant's
    # condition: the paper's printed one fails where k = 4 (|N_in| = 6, 2 < 6/3 is false)
    old = sc.replace(graph={**sc.graph, "min_normal_in": 4})
    adj = build_graphs(old, dynamics.run_streams(0, 0)["graph"])
    rep = hypothesis_report(old, adj)
    assert rep.ok and rep.fault.printed_ok is False
    k4 = adj[:, :8, :8].sum(axis=2) == 4
    assert rep.fault.n_printed_violations == int(np.count_nonzero(k4)) > 0
    paper = hypothesis_report(old.replace(include_self=False), adj)
    assert not paper.ok and paper.fault.n_violations == rep.fault.n_printed_violations


def test_generator_reproduces_the_preset_files(tmp_path, monkeypatch):
    monkeypatch.setattr(_generate, "HERE", tmp_path)
    _generate.main()
    for name in PRESETS:
        assert json.loads((tmp_path / f"{name}.json").read_text()) == _raw(name), name
