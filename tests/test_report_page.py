"""ppadrc report: the self-contained page and its Markdown twin, checked as text and in a real
browser (headless Chromium: screenshot + DOM after load). The browser test is skipped where no
``chromium`` is on PATH (``.ci/run`` installs it)."""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess

import pytest

pytest.importorskip("matplotlib")

from ppadrc.errors import ParameterError  # noqa: E402
from ppadrc.figures.cli import add_parser  # noqa: E402
from ppadrc.figures.html import build_report  # noqa: E402
from ppadrc.figures.reproduce import load_records, reproduce  # noqa: E402

TARGETS = "hulls-abc,rho-surface,initial-2d,final-2d"
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """A report over a real (small) reproduction, a real `ppadrc verify` table (claim L1, tiny
    profile: it refutes L1 and writes a report) and a proofs table."""
    from ppadrc.claims.verify import verify

    root = tmp_path_factory.mktemp("report")
    figs = root / "figures"
    reproduce(TARGETS, figs, runs=6, iterations=40, workers=1)
    verify("L1", profile="tiny", out=root / "verify", progress=False, stored_dir=None)
    proofs = root / "proofs.json"
    # input fixture for the renderer (the shape of `ppadrc proofs --json`: rows of objects)
    proofs.write_text(
        json.dumps(
            {
                "rows": [
                    {"step": "rho-VI-C", "value": 2.0833, "status": "checked"},
                    {"step": "renyi-0.9374", "value": 0.9375, "status": "reproduced"},
                ]
            }
        )
    )
    out = root / "page"
    summary = build_report(
        out,
        load_records(figs),
        figures_dir=figs,
        verdicts=root / "verify" / "verdicts.json",
        proofs=proofs,
        counterexamples=root / "none",
    )
    return out, summary, json.loads((root / "verify" / "verdicts.json").read_text())


def test_page_is_self_contained_with_all_tables(page):
    out, summary, verdicts = page
    html = (out / "report.html").read_text()
    n = len(TARGETS.split(","))
    assert summary["figures"] == summary["figures_embedded"] == n
    assert html.count("src='data:image/png;base64,") == n
    # nothing is fetched: every src is a data: URI, no http(s) anywhere, no external CSS/JS
    assert all(s.startswith("data:") for s in re.findall(r"src='([^']*)'", html))
    assert "http://" not in html and "https://" not in html and "<link" not in html
    for tid in ("verdict-table", "proofs-table", "numbers-table"):
        assert f"id='{tid}'" in html, tid
    rows = re.search(r"<table id='verdict-table'>(.*?)</table>", html, re.S).group(1)
    assert rows.count("<tr>") == 1 + len(verdicts["rows"])
    for r in verdicts["rows"]:  # each verdict shown with its class, its report linked
        assert f"<td class='{r['verdict']}'>{r['verdict']}</td>" in rows
        assert f">{r['report'].rsplit('/', 1)[-1]}</a>" in rows
    refuted = [r for r in verdicts["rows"] if r["verdict"] == "refuted"]
    listed = re.search(r"<ul id='counterexample-list'>(.*?)</ul>", html, re.S)
    for r in refuted:  # a refuted claim's report is also listed as a counterexample
        assert listed and r["report"].rsplit("/", 1)[-1] in listed.group(1)
    # every number the paper reports is in the numbers table
    doc = load_records(out.parent / "figures")
    expected = sum(1 for f in doc["figures"] for r in f["numbers"] if r["paper"] is not None)
    nums = re.search(r"<table id='numbers-table'>(.*?)</table>", html, re.S).group(1)
    assert nums.count("<tr>") == 1 + expected


def test_markdown_twin_has_the_same_tables(page):
    out, _, verdicts = page
    md = (out / "report.md").read_text()
    assert "## Verdicts (`ppadrc verify`)" in md
    for r in verdicts["rows"]:
        assert f"| `{r['claim']}` |" in md
    assert md.count("![") == len(TARGETS.split(","))
    for png in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md):
        assert (out / png).resolve().is_file()
    assert "| renyi-0.9374 | 0.9375 | reproduced |" in md


def test_missing_sources_say_not_run(tmp_path):
    summary = build_report(
        tmp_path, None, verdicts=tmp_path / "x.json", proofs=None, counterexamples=None
    )
    html = (tmp_path / "report.html").read_text()
    for mid in ("verdicts-missing", "proofs-missing", "numbers-missing", "counterexamples-missing"):
        assert f"id='{mid}'" in html
    assert summary["verdicts"] is None and summary["proofs"] is None


def test_bad_sources_name_the_parameter(tmp_path):
    bad = tmp_path / "v.json"
    bad.write_text("{not json")
    with pytest.raises(ParameterError) as ei:
        build_report(tmp_path / "o", None, verdicts=bad, proofs=None)
    assert ei.value.parameter == "verdicts"
    bad.write_text(json.dumps({"schema": "something/v1"}))
    with pytest.raises(ParameterError) as ei:
        build_report(tmp_path / "o", None, verdicts=bad, proofs=None)
    assert ei.value.parameter == "verdicts"
    p = argparse.ArgumentParser()
    add_parser(p.add_subparsers(dest="command"))
    args = p.parse_args(["report", "--out", str(tmp_path / "r"), "--figures", str(tmp_path)])
    with pytest.raises(ParameterError) as ei:
        args.func(args)
    assert ei.value.parameter == "figures"


def _chromium(args: list[str], tmp_path, name: str) -> subprocess.CompletedProcess:
    exe = shutil.which("chromium")
    profile = tmp_path / f"profile-{name}"
    profile.mkdir()
    return subprocess.run(
        [exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
        capture_output=True,
        text=True,
        timeout=180,
    )


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium is not installed")
def test_page_renders_in_headless_chromium(page, tmp_path):
    from PIL import Image, ImageStat

    out, summary, verdicts = page
    url = (out / "report.html").resolve().as_uri()
    shot = tmp_path / "shot.png"
    res = _chromium(["--window-size=1400,3000", f"--screenshot={shot}", url], tmp_path, "shot")
    assert res.returncode == 0, res.stderr[-2000:]
    im = Image.open(shot).convert("RGB")
    assert im.size == (1400, 3000)
    # not blank: the page has text, tables and figures, i.e. many non-white pixels and colour
    grey = im.convert("L")
    dark = sum(grey.histogram()[:200]) / (im.size[0] * im.size[1])
    assert dark > 0.02
    assert max(ImageStat.Stat(im).stddev) > 20
    assert len(im.getcolors(maxcolors=1 << 20) or []) > 200
    res = _chromium(["--dump-dom", url], tmp_path, "dom")
    assert res.returncode == 0, res.stderr[-2000:]
    dom = res.stdout
    n = summary["figures"]
    # the page's own load handler ran in the browser and found every figure decoded
    m = re.search(r'id="load-status" data-ok="(\d+)" data-total="(\d+)"', dom)
    assert m, dom[:500]
    assert (int(m.group(1)), int(m.group(2))) == (n, n)
    assert dom.count('data-loaded="yes"') == n and 'data-loaded="no"' not in dom
    assert 'id="verdict-table"' in dom and 'id="numbers-table"' in dom
    assert 'id="proofs-table"' in dom
    assert dom.count("<tr>") >= 1 + len(verdicts["rows"])


def test_proofs_v1_table_links_reports_and_lists_failures(tmp_path):
    rep = tmp_path / "proofs" / "step_L1-weights.json"
    rep.parent.mkdir()
    rep.write_text("{}")
    doc = {  # the shape `ppadrc proofs --json` prints (input fixture for the renderer)
        "schema": "ppadrc.proofs/v1",
        "rows": [
            {
                "id": "step/L1-weights",
                "number": "Lemma 1",
                "label": "ltv (proof)",
                "kind": "step",
                "status": "refuted",
                "verdict": "FAILS",
                "margin": -1.0,
                "hypotheses": "ok",
                "why": "",
                "alpha": 0.0,
                "report": str(rep),
                "seconds": 1.5,
            },
            {
                "id": "number/rho-VI-C",
                "number": "Section VI-C",
                "label": "rho",
                "kind": "number",
                "status": "consistent",
                "verdict": "agrees",
                "margin": 0.1,
                "hypotheses": "ok",
                "why": "",
                "alpha": 0.0,
                "report": None,
                "seconds": 0.1,
            },
        ],
    }
    (tmp_path / "proofs.json").write_text(json.dumps(doc))
    summary = build_report(
        tmp_path / "page",
        None,
        verdicts=None,
        proofs=tmp_path / "proofs.json",
        counterexamples=None,
    )
    html = (tmp_path / "page" / "report.html").read_text()
    table = re.search(r"<table id='proofs-table'>(.*?)</table>", html, re.S).group(1)
    heads = re.findall(r"<th>([^<]*)</th>", table)
    assert heads == ["id", "number", "label", "verdict", "margin", "hypotheses", "why", "report"]
    assert "<a href='../proofs/step_L1-weights.json'>step_L1-weights.json</a>" in table
    assert "<td class='refuted'>FAILS</td>" in table
    assert summary["proofs"] == 2 and summary["counterexamples"] == [str(rep)]
