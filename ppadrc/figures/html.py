"""The verification report page (``ppadrc report``): one self-contained HTML file and a
Markdown twin.

The page holds, in this order: the verdict table of ``ppadrc verify`` (read from its
``verdicts.json``), the table of ``ppadrc proofs`` (read from its JSON output), links to the
counterexample reports, every number the paper reports beside ours (from the figures'
``ppadrc.figure/v1`` records), and the figures themselves. A table whose source is missing is
shown as "not run" with the command that produces it -- rows are never invented.

Self-contained: the PNGs are embedded as ``data:`` URIs, the style sheet is inline, and the
only script is an inline one that, once the page has loaded, marks every figure as loaded or
not and writes ``figures loaded: k/n`` into ``#load-status`` (a browser test reads it). No
network access is needed to view it. The Markdown twin links the PNG files instead.
"""

from __future__ import annotations

import base64
import html
import json
import os
import time
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..io import atomic_write_text
from ._common import fmt, readable

SCHEMA = "ppadrc.report_page/v1"

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2rem auto;
       max-width: 1320px; color: #222; line-height: 1.4; padding: 0 1rem; }
h1 { font-size: 1.6rem; } h2 { margin-top: 2.2rem; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6rem 0 1.2rem; font-size: 0.85rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.5rem; text-align: left; vertical-align: top; }
th { background: #f1f3f5; }
td.num { font-family: ui-monospace, monospace; }
.refuted { color: #b71c1c; font-weight: bold; } .consistent { color: #1b5e20; }
.inapplicable, .inconclusive { color: #8d6e00; }
.missing { color: #8d6e00; font-style: italic; }
figure { margin: 1rem 0 2rem; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85rem; color: #444; }
#load-status { font-size: 0.8rem; color: #555; }
"""

_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img[data-figure]');
  var ok = 0;
  imgs.forEach(function (im) {
    var good = im.complete && im.naturalWidth > 0;
    im.setAttribute('data-loaded', good ? 'yes' : 'no');
    if (good) { ok += 1; }
  });
  var s = document.getElementById('load-status');
  s.textContent = 'figures loaded: ' + ok + '/' + imgs.length;
  s.setAttribute('data-ok', String(ok));
  s.setAttribute('data-total', String(imgs.length));
});
"""


def _read_json(path: str | Path | None, what: str) -> tuple[Any, str | None]:
    """(document, None) or (None, reason it is missing)."""
    if path is None:
        return None, "no file given"
    p = Path(path)
    if not p.is_file():
        return None, f"{p} does not exist"
    try:
        return json.loads(p.read_text()), None
    except (OSError, json.JSONDecodeError) as exc:
        raise ParameterError(what, f"{p} is not readable JSON ({exc})") from None


def _rel(target: str | Path, base: Path) -> str:
    try:
        return os.path.relpath(Path(target).resolve(), base.resolve())
    except ValueError:
        return str(Path(target).resolve())


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


# ------------------------------------------------------------------------------- tables
def verdict_rows(doc: Any) -> list[dict[str, Any]]:
    if not isinstance(doc, dict) or doc.get("schema") != "ppadrc.verify/v1":
        raise ParameterError("verdicts", "not a ppadrc.verify/v1 document (ppadrc verify)")
    return list(doc.get("rows", []))


def proof_rows(doc: Any) -> tuple[list[str], list[dict[str, Any]]]:
    """(columns, rows) of a ``ppadrc proofs --json`` document: its ``rows`` (or the document
    itself when it is a list of objects); columns are the keys in first-seen order."""
    rows = doc.get("rows") if isinstance(doc, dict) else doc
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise ParameterError("proofs", "expected a JSON object with 'rows' (a list of objects)")
    cols: list[str] = []
    if isinstance(doc, dict) and doc.get("schema") == "ppadrc.proofs/v1":
        cols = [c for c in PROOF_COLUMNS if any(c in r for r in rows)]
    else:
        for r in rows:
            for k in r:
                if k not in cols:
                    cols.append(k)
    return cols, rows


#: the columns of a ``ppadrc.proofs/v1`` table shown on the page (its ``report`` is linked)
PROOF_COLUMNS = ("id", "number", "label", "verdict", "margin", "hypotheses", "why", "report")


def counterexample_files(directory: str | Path | None) -> list[Path]:
    """The stored counterexample reports (``*.json`` with a ``ppadrc.report/v1`` schema)."""
    if directory is None or not Path(directory).is_dir():
        return []
    out = []
    for p in sorted(Path(directory).glob("*.json")):
        try:
            doc = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        if isinstance(doc, dict) and str(doc.get("schema", "")).startswith("ppadrc.report/"):
            out.append(p)
    return out


def _is_report(c: str, v: Any) -> bool:
    return c == "report" and isinstance(v, str) and v.endswith(".json")


def _cell(r: dict[str, Any], c: str, base: Path) -> str:
    v = r.get(c)
    if _is_report(c, v):
        return f"<td><a href='{_e(_rel(v, base))}'>{_e(Path(v).name)}</a></td>"
    cls = f" class='{_e(r.get('status'))}'" if c == "verdict" and r.get("status") else ""
    return f"<td{cls}>{_e(fmt(v, 4))}</td>"


def _md_cell(r: dict[str, Any], c: str, base: Path) -> str:
    v = r.get(c)
    if _is_report(c, v):
        return f"[{Path(v).name}]({_rel(v, base)})"
    return fmt(v, 4).replace("|", "\\|").replace("\n", " ")


# ------------------------------------------------------------------------------- page
def build_report(
    out: str | Path,
    figures: dict[str, Any] | None,
    *,
    figures_dir: str | Path | None = None,
    verdicts: str | Path | None = "out/verify/verdicts.json",
    proofs: str | Path | None = "out/proofs/proofs.json",
    counterexamples: str | Path | None = "counterexamples",
) -> dict[str, Any]:
    """Write ``OUT/report.html`` and ``OUT/report.md``; returns a ``ppadrc.report_page/v1``
    summary (paths, what was found, what is missing). ``figures``: a ``ppadrc.reproduce/v1``
    document (its ``figures`` records name their PNG files)."""
    outp = Path(out)
    outp.mkdir(parents=True, exist_ok=True)
    vdoc, v_missing = _read_json(verdicts, "verdicts")
    vrows = verdict_rows(vdoc) if vdoc is not None else None
    pdoc, p_missing = _read_json(proofs, "proofs")
    pcols, prows = proof_rows(pdoc) if pdoc is not None else ([], None)
    cx = counterexample_files(counterexamples)
    refuted_reports = [
        Path(r["report"])
        for r in (vrows or [])
        if r.get("verdict") == "refuted" and r.get("report")
    ] + [
        Path(r["report"])
        for r in (prows or [])
        if r.get("status") == "refuted" and isinstance(r.get("report"), str)
    ]
    figs = list((figures or {}).get("figures", []))
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")

    h: list[str] = []
    md: list[str] = []
    h.append("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>")
    h.append("<meta name='viewport' content='width=device-width, initial-scale=1'>")
    h.append(f"<title>ppadrc verification report</title><style>{_CSS}</style></head><body>")
    h.append("<h1>ppadrc — verification report for PP-ADRC</h1>")
    h.append(f"<p>Generated {stamp}. <span id='load-status'>figures loaded: not yet</span></p>")
    md += ["# ppadrc — verification report for PP-ADRC", "", f"Generated {stamp}.", ""]

    # verdicts -----------------------------------------------------------------------
    h.append("<h2 id='verdicts'>Verdicts (<code>ppadrc verify</code>)</h2>")
    md += ["## Verdicts (`ppadrc verify`)", ""]
    if vrows is None:
        msg = (
            f"not run ({v_missing}): run <code>ppadrc verify</code> "
            "(writes out/verify/verdicts.json)"
        )
        h.append(f"<p class='missing' id='verdicts-missing'>{msg}</p>")
        md += [f"*not run ({v_missing}): run `ppadrc verify`*", ""]
    else:
        h.append(
            f"<p>profile <code>{_e(vdoc.get('profile'))}</code>, seed {_e(vdoc.get('seed'))}, "
            f"α over the run = {_e(vdoc.get('alpha_run'))}.</p>"
        )
        cols = ["claim", "paper", "verdict", "margin", "α", "examples", "time (s)", "report"]
        h.append(
            "<table id='verdict-table'><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>"
        )
        md += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
        for r in vrows:
            link = ""
            mlink = "—"
            if r.get("report"):
                rel = _rel(r["report"], outp)
                twin = str(Path(r["report"]).with_suffix(".md"))
                link = f"<a href='{_e(rel)}'>{_e(Path(r['report']).name)}</a>"
                if Path(twin).exists():
                    link += f" (<a href='{_e(_rel(twin, outp))}'>md</a>)"
                mlink = f"[{Path(r['report']).name}]({rel})"
            v = str(r.get("verdict"))
            h.append(
                f"<tr><td><code>{_e(r.get('claim'))}</code></td>"
                f"<td>{_e(r.get('number'))} <code>{_e(r.get('label'))}</code></td>"
                f"<td class='{_e(v)}'>{_e(v)}</td>"
                f"<td class='num'>{_e(fmt(r.get('margin'), 4))}</td>"
                f"<td class='num'>{_e(fmt(r.get('alpha'), 4))}</td>"
                f"<td class='num'>{_e(r.get('examples_tried'))}</td>"
                f"<td class='num'>{_e(fmt(r.get('time_s'), 1))}</td><td>{link}</td></tr>"
            )
            md.append(
                f"| `{r.get('claim')}` | {r.get('number')} `{r.get('label')}` | **{v}** | "
                f"{fmt(r.get('margin'), 4)} | {fmt(r.get('alpha'), 4)} | {r.get('examples_tried')} "
                f"| {fmt(r.get('time_s'), 1)} | {mlink} |"
            )
        h.append("</table>")
        md.append("")

    # proofs -------------------------------------------------------------------------
    h.append(
        "<h2 id='proofs'>Proof steps and the paper's numbers (<code>ppadrc proofs</code>)</h2>"
    )
    md += ["## Proof steps and the paper's numbers (`ppadrc proofs`)", ""]
    if prows is None:
        h.append(
            f"<p class='missing' id='proofs-missing'>not run ({_e(p_missing)}): run "
            "<code>ppadrc proofs --json &gt; out/proofs/proofs.json</code></p>"
        )
        md += [f"*not run ({p_missing}): run `ppadrc proofs --json > out/proofs/proofs.json`*", ""]
    else:
        h.append(
            "<table id='proofs-table'><tr>" + "".join(f"<th>{_e(c)}</th>" for c in pcols) + "</tr>"
        )
        md += ["| " + " | ".join(pcols) + " |", "|" + "---|" * len(pcols)]
        for r in prows:
            h.append("<tr>" + "".join(_cell(r, c, outp) for c in pcols) + "</tr>")
            md.append("| " + " | ".join(_md_cell(r, c, outp) for c in pcols) + " |")
        h.append("</table>")
        md.append("")

    # counterexamples ----------------------------------------------------------------
    h.append("<h2 id='counterexamples'>Counterexample reports</h2>")
    md += ["## Counterexample reports", ""]
    allcx = list(dict.fromkeys([*cx, *refuted_reports]))
    if not allcx:
        h.append(
            "<p class='missing' id='counterexamples-missing'>none found (stored reports live "
            "in counterexamples/; <code>ppadrc verify --store</code> copies refuted ones)</p>"
        )
        md += ["*none found*", ""]
    else:
        h.append("<ul id='counterexample-list'>")
        for p in allcx:
            twin = p.with_suffix(".md")
            extra = f" (<a href='{_e(_rel(twin, outp))}'>Markdown</a>)" if twin.exists() else ""
            h.append(f"<li><a href='{_e(_rel(p, outp))}'>{_e(p)}</a>{extra}</li>")
            md.append(f"- [{p}]({_rel(p, outp)})")
        h.append("</ul>")
        md.append("")

    # numbers ------------------------------------------------------------------------
    h.append("<h2 id='numbers'>The paper's numbers beside ours</h2>")
    md += ["## The paper's numbers beside ours", ""]
    if not figs:
        h.append(
            "<p class='missing' id='numbers-missing'>no figures reproduced: run "
            "<code>ppadrc reproduce</code></p>"
        )
        md += ["*no figures reproduced*", ""]
    else:
        h.append(
            "<p>Rows where the paper reports a value (a yes/no is its qualitative "
            "statement); every number we computed is listed under its figure.</p>"
        )
        h.append(
            "<table id='numbers-table'><tr><th>figure</th><th>quantity</th><th>paper</th>"
            "<th>ours</th><th>note</th></tr>"
        )
        md += ["| figure | quantity | paper | ours | note |", "|---|---|---|---|---|"]
        for f in figs:
            for n in f["numbers"]:
                if n["paper"] is None:
                    continue  # ours only: listed with the figure below
                h.append(
                    f"<tr><td><a href='#fig-{_e(f['name'])}'>{_e(f['name'])}</a></td>"
                    f"<td>{_e(n['quantity'])}</td><td class='num'>{_e(fmt(n['paper']))}</td>"
                    f"<td class='num'>{_e(fmt(n['ours']))}</td><td>{_e(n['note'])}</td></tr>"
                )
                md.append(
                    f"| {f['name']} | {n['quantity']} | {fmt(n['paper'])} | {fmt(n['ours'])} | "
                    f"{n['note']} |"
                )
        h.append("</table>")
        md.append("")

    # figures ------------------------------------------------------------------------
    h.append("<h2 id='figures'>Figures</h2>")
    md += ["## Figures", ""]
    embedded = 0
    for f in figs:
        png = Path(f["files"].get("png", ""))
        if figures_dir is not None and not png.is_file():
            png = Path(figures_dir) / png.name
        h.append(f"<figure id='fig-{_e(f['name'])}'>")
        h.append(f"<h3>{_e(f['name'])} — {_e(f['title'])}</h3>")
        if png.is_file():
            data = base64.b64encode(png.read_bytes()).decode("ascii")
            h.append(
                f"<img data-figure='{_e(f['name'])}' alt='{_e(f['title'])}' "
                f"src='data:image/png;base64,{data}'>"
            )
            embedded += 1
            md.append(f"### {f['name']} — {f['title']}\n\n![{f['name']}]({_rel(png, outp)})\n")
        else:
            h.append(f"<p class='missing'>image missing: {_e(png)}</p>")
            md.append(f"### {f['name']}\n\n*image missing: {png}*\n")
        runs = (
            f"{f['runs']} runs × {f['iterations']} iterations, seed {f['seed']}"
            if f["runs"] is not None
            else "no simulation"
        )
        scen = ", ".join(s["name"] for s in f["scenarios"])
        h.append(
            f"<figcaption>{_e(f['paper_figure'])}; scenario {_e(scen)}; {_e(runs)}; "
            f"status {_e(f['status'])}.<ul>"
            + "".join(f"<li>{_e(d)}</li>" for d in f["differences"])
            + "</ul>"
        )
        h.append(
            "<table class='figure-numbers'><tr><th>quantity</th><th>paper</th><th>ours</th>"
            "<th>note</th></tr>"
            + "".join(
                f"<tr><td>{_e(n['quantity'])}</td><td class='num'>{_e(fmt(n['paper']))}"
                f"</td><td class='num'>{_e(fmt(n['ours']))}</td><td>{_e(n['note'])}"
                "</td></tr>"
                for n in f["numbers"]
            )
            + "</table></figcaption>"
        )
        h.append("</figure>")
        md.append(f"{f['paper_figure']}; scenario {scen}; {runs}; status {f['status']}.\n")
        md += [f"- {d}" for d in f["differences"]] + [""]
        if f["numbers"]:
            md += ["| quantity | paper | ours | note |", "|---|---|---|---|"]
            md += [
                f"| {n['quantity']} | {fmt(n['paper'])} | {fmt(n['ours'])} | {n['note']} |"
                for n in f["numbers"]
            ] + [""]
    h.append(f"<script>{_SCRIPT}</script></body></html>")
    for name, text in (("report.html", h), ("report.md", md)):
        atomic_write_text(outp / name, "\n".join(text) + "\n")
        readable(outp / name)
    return {
        "schema": SCHEMA,
        "html": str(outp / "report.html"),
        "markdown": str(outp / "report.md"),
        "figures": len(figs),
        "figures_embedded": embedded,
        "verdicts": None if vrows is None else len(vrows),
        "verdicts_missing": v_missing,
        "proofs": None if prows is None else len(prows),
        "proofs_missing": p_missing,
        "counterexamples": [str(p) for p in allcx],
    }
