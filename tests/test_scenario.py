"""Tests of ppadrc.scenario: defaults (the paper's reading), strict field validation."""

from __future__ import annotations

import copy
import json

import pytest

from ppadrc.errors import ParameterError
from ppadrc.network.from_scenario import build_graphs, hypothesis_report, max_window
from ppadrc.scenario import Scenario, load_scenario


def _data(name: str = "paper-privacy") -> dict:
    return load_scenario(name).to_json()


def _expect(data: dict, parameter: str) -> ParameterError:
    with pytest.raises(ParameterError) as exc:
        Scenario.from_json(data)
    assert exc.value.parameter == parameter, exc.value
    return exc.value


def test_include_self_defaults_to_the_papers_reading():
    data = _data()
    del data["include_self"]
    sc = Scenario.from_json(data)
    assert sc.include_self is False and sc.reading == "paper"
    assert sc.to_json()["include_self"] is False
    variant = sc.replace(include_self=True)
    assert variant.include_self is True and variant.reading == "include_self"
    assert Scenario.from_json(json.loads(json.dumps(variant.to_json()))).include_self is True


@pytest.mark.parametrize("value", ["yes", 1, 0, None, "false"])
@pytest.mark.parametrize("field", ["include_self", "allow_violations"])
def test_flags_must_be_bool(field, value):
    data = _data()
    data[field] = value
    err = _expect(data, field)
    assert "true or false" in str(err)


@pytest.mark.parametrize("value", [0, -1, 1.5, True, None, "2"])
def test_max_window_must_be_int_at_least_one(value):
    data = _data()
    data["graph"]["max_window"] = value
    err = _expect(data, "graph.max_window")
    assert ">= 1" in str(err)


def test_max_window_is_used_and_reported():
    sc = load_scenario("paper-privacy").replace(
        iterations=20, graph={"kind": "complete", "max_window": 3}
    )
    assert max_window(sc) == (3, "graph.max_window")
    rep = hypothesis_report(sc, build_graphs(sc))
    assert rep.ok and rep.reachability.max_window == 3
    assert rep.to_json()["repeated_reachability"]["max_window"] == 3


@pytest.mark.parametrize(
    "path, parameter",
    [
        (("seed",), "seed"),
        (("include_self_",), "include_self_"),
        (("graph", "min_normal"), "graph.min_normal"),
        (("graph", "maxwindow"), "graph.maxwindow"),
        (("noise", "sigma"), "noise.sigma"),
        (("step_size", "gamma"), "step_size.gamma"),
        (("faulty", "number"), "faulty.number"),
        (("faulty", "strategy", "center"), "faulty.strategy.center"),
    ],
)
def test_unknown_fields_are_errors(path, parameter):
    data = _data()
    obj = data
    for key in path[:-1]:
        obj = obj[key]
    obj[path[-1]] = 1
    err = _expect(data, parameter)
    assert "unknown field" in str(err)


def test_replace_rejects_unknown_fields():
    with pytest.raises(ParameterError) as exc:
        load_scenario("paper-privacy").replace(iteration=5)
    assert exc.value.parameter == "iteration"


def test_graph_fields_depend_on_the_kind():
    data = _data("paper-2d")
    ring = copy.deepcopy(data)
    ring["graph"] = {"kind": "ring", "min_normal_in": 5}  # a random-graph field on a ring
    _expect(ring, "graph.min_normal_in")
    for kind, field, value in [
        ("ring", "bidirectional", "yes"),
        ("star", "center", 10),
        ("star", "center", -1),
        ("star", "direction", "sideways"),
        ("periodic_switching", "period", 1),
        ("periodic_switching", "faulty_edges", "some"),
        ("random_in_neighbourhoods", "min_normal_in", -1),
        ("random_in_neighbourhoods", "min_normal_in", 2.5),
        ("random_in_neighbourhoods", "max_normal_in", "7"),
        ("random_in_neighbourhoods", "faulty_links", "some"),
        ("random_in_neighbourhoods", "faulty_links", 3),  # |F| = 2
        ("random_in_neighbourhoods", "require_rooted_each_round", 1),
        ("random_in_neighbourhoods", "max_resample", -1),
    ]:
        bad = copy.deepcopy(data)
        bad["graph"] = {"kind": kind, field: value}
        _expect(bad, f"graph.{field}")
    bad = copy.deepcopy(data)
    bad["graph"] = {"kind": "teleport"}
    _expect(bad, "graph.kind")
    bad["graph"] = "complete"
    _expect(bad, "graph")


def test_explicit_sequence_is_validated():
    data = _data()
    data["graph"] = {"kind": "explicit"}
    _expect(data, "graph.sequence")
    data["graph"] = {"kind": "explicit", "sequence": {"n": 4, "rounds": [[[0, 1]]]}}
    err = _expect(data, "graph.sequence")
    assert "n = 6" in str(err)
    data["graph"] = {"kind": "explicit", "sequence": {"n": 6, "rounds": [[[0, 6]]]}}
    _expect(data, "graph.graph_sequence.rounds[0]")
    data["graph"] = {"kind": "explicit", "sequence": {"n": 6, "rounds": [[[0, 1]]]}}
    sc = Scenario.from_json(data)
    assert build_graphs(sc).shape == (sc.iterations, 6, 6)


def test_scenario_must_be_an_object():
    with pytest.raises(ParameterError) as exc:
        Scenario.from_json([1, 2])
    assert exc.value.parameter == "scenario"
