"""The ``ppadrc privacy`` handlers, called through an argparse parser built here."""

from __future__ import annotations

import argparse
import json

import pytest

from ppadrc.errors import HypothesisViolation, ParameterError
from ppadrc.privacy.cli import add_parser


def _parse(argv):
    p = argparse.ArgumentParser()
    add_parser(p.add_subparsers(dest="command"))
    return p.parse_args(argv)


def _run(argv):
    args = _parse(argv)
    out = args.func(args)
    json.dumps(out)  # JSON-able
    return out


def test_exact():
    out = _run(
        [
            "privacy",
            "exact",
            "--scenario",
            "paper-privacy",
            "--alpha",
            "2",
            "--iterations",
            "50",
            "--coupling-runs",
            "1",
        ]
    )
    assert out["schema"] == "ppadrc.privacy_exact/v1"
    assert out["verdict"] == "consistent"
    assert out["estimate"] < out["theorem4_bound"]
    assert out["paper"]["alpha2_estimate"] == 1.2863


@pytest.mark.parametrize("method", ["white-box", "gaussian", "knn"])
def test_audit(method):
    out = _run(
        [
            "privacy",
            "audit",
            "--scenario",
            "paper-privacy",
            "--runs",
            "30",
            "--alpha",
            "2",
            "--method",
            method,
            "--iterations",
            "5",
            "--no-progress",
        ]
    )
    assert out["schema"] == "ppadrc.privacy_audit/v1"
    assert out["method"] == method and out["confidence"] == 0.95
    assert out["verdict"] in ("consistent", "refuted") and out["n_samples"][0] == 30
    assert {"estimate", "bound", "theorem4_bound", "seeds"} <= set(out)


def test_dp():
    out = _run(["privacy", "dp", "--scenario", "paper-privacy", "--delta", "1e-5"])
    assert out["schema"] == "ppadrc.privacy_dp/v1" and len(out["table"]) == 6


def test_bad_alpha_names_parameter():
    with pytest.raises(ParameterError) as ei:
        _run(["privacy", "exact", "--alpha", "1", "--iterations", "5"])
    assert ei.value.parameter == "alpha"


def test_outside_hypotheses(tmp_path):
    from ppadrc.scenario import load_scenario

    sc = load_scenario("paper-privacy").replace(
        allow_violations=True,
        step_size={"kind": "constant", "value": 0.2, "gamma_l": 0.2, "gamma_m": 0.2},
    )
    f = tmp_path / "s.json"
    f.write_text(json.dumps(sc.to_json()))
    with pytest.raises(HypothesisViolation, match="gamma_l"):
        _run(["privacy", "exact", "--scenario", str(f), "--iterations", "5"])
