"""The mutation-sampling driver (``benchmarks/mutation_sample.py``): the sample, the planting
and restoring of a mutant, killed/survived, resume, triage and the score's interval."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

pytest.importorskip("mutmut", reason='the mutation extra: pip install -e ".[mutation]"')

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location(
    "mutation_sample", ROOT / "benchmarks" / "mutation_sample.py"
)
ms = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ms)

TOY = """def double(x):
    return x * 2


def label():
    return "toy"
"""
# kills every mutant of double(); the mutants of label() survive
RUNNER = f'{sys.executable} -c "import toy; assert toy.double(3) == 6"'


def test_sample_is_seeded_sorted_and_without_replacement():
    a = ms.draw_sample(100, 10, 3)
    assert a == ms.draw_sample(100, 10, 3) == sorted(set(a)) and len(a) == 10
    assert a != ms.draw_sample(100, 10, 4)
    assert ms.draw_sample(5, 0, 0) == ms.draw_sample(5, 9, 0) == [0, 1, 2, 3, 4]


def test_score_interval_is_clopper_pearson_and_exact_when_exhaustive():
    from scipy.stats import beta

    res = [{"key": str(i), "status": "killed"} for i in range(18)]
    res += [{"key": "a", "status": "survived"}, {"key": "b", "status": "survived"}]
    rep = {"results": res, "n_mutants": 100, "triage": {"a": {"verdict": "equivalent"}}}
    s = ms.score(rep, 0.05)
    assert (s["killed"], s["equivalent"], s["survived"]) == (18, 1, 1)
    assert s["untriaged_survivors"] == ["b"] and s["score"] == 18 / 19
    assert s["interval"] == [beta.ppf(0.025, 18, 2), beta.ppf(0.975, 19, 1)]
    assert s["interval"][0] < 18 / 19 < s["interval"][1] and not s["exhaustive"]
    rep["n_mutants"] = 20
    assert ms.score(rep, 0.05)["interval"] is None
    rep["triage"]["b"] = {"verdict": "equivalent"}
    assert ms.score(rep, 0.05)["score"] == 1.0


def test_run_plants_restores_resumes_and_triages(tmp_path, monkeypatch):
    (tmp_path / "toy.py").write_text(TOY)
    monkeypatch.chdir(tmp_path)
    mutants = ms.enumerate_mutants("toy.py")
    assert len(mutants) >= 2
    out = tmp_path / "rep.json"
    argv = ["toy.py", "--runner", RUNNER, "--sample", "0", "--out", str(out), "--timeout", "60"]
    assert ms.main(argv + ["--check"]) == 1  # label()'s mutant survives, untriaged
    assert (tmp_path / "toy.py").read_text() == TOY  # restored after every mutant
    rep = json.loads(out.read_text())
    assert rep["schema"] == ms.SCHEMA and rep["n_mutants"] == len(mutants)
    by = {r["key"]: r for r in rep["results"]}
    survived = [k for k, r in by.items() if r["status"] == "survived"]
    killed = [k for k, r in by.items() if r["status"] == "killed"]
    assert killed and survived
    assert all('"toy"' in by[k]["diff"] for k in survived)  # the string of label()
    # resume: nothing left to run, the same results
    assert ms.main(["toy.py", "--resume", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["results"] == rep["results"]
    # triage: unknown keys refused, known ones make the score exact
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"999:9": {"verdict": "equivalent", "reason": "-"}}))
    with pytest.raises(SystemExit, match="not mutants"):
        ms.main(["--triage", str(bad), "--out", str(out)])
    tri = tmp_path / "tri.json"
    tri.write_text(json.dumps({k: {"verdict": "equivalent", "reason": "label"} for k in survived}))
    assert ms.main(["--triage", str(tri), "--out", str(out)]) == 0
    assert json.loads(out.read_text())["summary"]["score"] == 1.0
    # a changed module is refused on resume
    (tmp_path / "toy.py").write_text(TOY + "\n\ndef more():\n    return 1 + 1\n")
    with pytest.raises(SystemExit, match="module changed"):
        ms.main(["toy.py", "--resume", "--out", str(out)])


def test_summary_of_several_reports(tmp_path, capsys):
    rep = {
        "schema": ms.SCHEMA,
        "module": "m.py",
        "runner": "r",
        "seed": 0,
        "n_mutants": 2,
        "results": [{"key": "1:0", "status": "killed"}],
        "triage": {},
    }
    p = tmp_path / "r.json"
    p.write_text(json.dumps(rep))
    assert ms.main(["--summary", str(p)]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["m.py"]["killed"] == 1 and got["m.py"]["n_mutants"] == 2
    p.write_text(json.dumps({**rep, "schema": "other"}))
    with pytest.raises(SystemExit, match="not a"):
        ms.main(["--summary", str(p)])


def test_triage_is_inherited_for_the_same_mutants_only(tmp_path, monkeypatch):
    (tmp_path / "toy.py").write_text(TOY)
    monkeypatch.chdir(tmp_path)
    first, second = tmp_path / "a.json", tmp_path / "b.json"
    base = ["toy.py", "--runner", RUNNER, "--sample", "0", "--timeout", "60"]
    assert ms.main([*base, "--out", str(first), "--check"]) == 1
    rep = json.loads(first.read_text())
    survived = [r["key"] for r in rep["results"] if r["status"] == "survived"]
    tri = tmp_path / "tri.json"
    tri.write_text(json.dumps({k: {"verdict": "equivalent", "reason": "label"} for k in survived}))
    ms.main(["--triage", str(tri), "--out", str(first)])
    assert ms.main([*base, "--out", str(second), "--triage-from", str(first), "--check"]) == 0
    assert sorted(json.loads(second.read_text())["inherited_triage"]) == sorted(survived)
    # a different mutant at the same key is not covered by the old triage
    (tmp_path / "toy.py").write_text(TOY.replace('"toy"', '"other"'))
    third = tmp_path / "c.json"
    assert ms.main([*base, "--out", str(third), "--triage-from", str(first), "--check"]) == 1
