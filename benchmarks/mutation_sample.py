"""Mutation score of one module from a fixed random sample of its mutants, with a confidence
interval.

mutmut 2.5.1 enumerates the mutants (its operators, its mutant identities); this script draws a
seeded sample of them without replacement, plants each one in the source file in turn, runs a
command, and restores the file. A mutant is *killed* when the command exits non-zero (or times
out), *survived* when it exits 0. Every mutant of the sample is kept in a JSON report
(``ppadrc.mutation/v1``), written after each mutant, so an interrupted run resumes where it
stopped (``--resume``). Survivors are triaged in the report's ``triage`` map (mutant key ->
``{"verdict": "equivalent", "reason": ...}``); a survivor that a new test kills is re-run
(``--rerun-survivors``) and then counts as killed.

Score = killed / (sampled - equivalent). Over the module's N mutants the sample estimates the
score of the whole module: the report states a Clopper-Pearson interval at level ``--alpha``
for it (sampling without replacement from a finite population makes this interval
conservative). The sample runs in a seeded random order, so the mutants of an interrupted run
are a uniform random sample too. With ``--sample`` >= N every mutant runs and the score is exact.

The module is mutated in place: run it in a working tree of its own, and run nothing else there
meanwhile. Usage (repository root, project environment):

    python benchmarks/mutation_sample.py ppadrc/geometry/registry.py --sample 0 \
        --runner "python -m pytest -x -q -p no:cacheprovider tests/test_guarantees.py" \
        --out records/mutation/geometry-registry.json
"""

from __future__ import annotations

import argparse
import difflib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

SCHEMA = "ppadrc.mutation/v1"


def _mutmut():
    try:
        import mutmut
    except ImportError as exc:  # pragma: no cover - the extra is not installed
        raise SystemExit('mutmut is needed: pip install -e ".[mutation]"') from exc
    return mutmut


def enumerate_mutants(path: str) -> list[dict]:
    """Every mutant mutmut generates for ``path``, in mutmut's order: its line text, index on
    that line and line number (mutmut's ``RelativeMutationID``)."""
    mutmut = _mutmut()
    source = Path(path).read_text()
    ids = mutmut.list_mutations(mutmut.Context(source=source, filename=path))
    return [{"line": m.line, "index": m.index, "line_number": m.line_number} for m in ids]


def mutate_source(path: str, source: str, mutant: dict) -> str:
    """``source`` with the one mutant applied (raises if mutmut no longer finds it)."""
    mutmut = _mutmut()
    mid = mutmut.RelativeMutationID(mutant["line"], mutant["index"], mutant["line_number"])
    ctx = mutmut.Context(source=source, mutation_id=mid, filename=path)
    mutated, count = mutmut.mutate(ctx)
    if count != 1 or mutated == source:
        raise RuntimeError(f"mutant {mutant} not found in {path}")
    return mutated


def mutant_key(m: dict) -> str:
    return f"{m['line_number']}:{m['index']}"


def draw_sample(n: int, k: int, seed: int) -> list[int]:
    """Indices of the sampled mutants (all when ``k <= 0`` or ``k >= n``), sorted."""
    if k <= 0 or k >= n:
        return list(range(n))
    return sorted(int(i) for i in np.random.default_rng(seed).choice(n, size=k, replace=False))


def _diff(before: str, after: str) -> str:
    lines = difflib.unified_diff(
        before.splitlines(), after.splitlines(), lineterm="", n=0, fromfile="a", tofile="b"
    )
    return "\n".join(line for line in lines if not line.startswith(("---", "+++", "@@")))


def score(report: dict, alpha: float) -> dict:
    """Killed / (sampled − equivalent) with a Clopper–Pearson interval for the module's score."""
    from ppadrc.claims.stats import clopper_pearson_lower, clopper_pearson_upper

    triage = {**report.get("inherited_triage", {}), **report.get("triage", {})}
    res = report["results"]
    equivalent = [r["key"] for r in res if triage.get(r["key"], {}).get("verdict") == "equivalent"]
    killed = sum(r["status"] in ("killed", "timeout") for r in res)
    # a survivor is settled only as equivalent; one a new test kills must be run again
    survived = [r["key"] for r in res if r["status"] == "survived" and r["key"] not in equivalent]
    m = len(res) - len(equivalent)
    exhaustive = len(res) == report["n_mutants"]
    if m and not exhaustive:  # two-sided: alpha/2 on each side
        lo = clopper_pearson_lower(killed, m, alpha / 2)
        hi = clopper_pearson_upper(killed, m, alpha / 2)
    return {
        "sampled": len(res),
        "killed": killed,
        "equivalent": len(equivalent),
        "survived": len(survived),
        "untriaged_survivors": survived,
        "score": killed / m if m else None,
        "interval": None if exhaustive or not m else [lo, hi],
        "interval_level": None if exhaustive or not m else 1 - alpha,
        "exhaustive": exhaustive,
    }


def _write(path: Path, report: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(report, indent=1, ensure_ascii=False) + "\n")
    os.replace(tmp, path)


def run(args: argparse.Namespace) -> dict:
    out = Path(args.out)
    module = args.module
    source = Path(module).read_text()
    mutants = enumerate_mutants(module)
    if args.resume and out.exists():
        report = json.loads(out.read_text())
        if report.get("schema") != SCHEMA or report["module"] != module:
            raise SystemExit(f"{out} is not a mutation report of {module}")
        if report["n_mutants"] != len(mutants):
            raise SystemExit(
                f"{module} now has {len(mutants)} mutants, the report {report['n_mutants']}: "
                "the module changed; start a new report"
            )
    else:
        report = {
            "schema": SCHEMA,
            "module": module,
            "runner": args.runner,
            "tool": "mutmut " + getattr(_mutmut(), "__version__", "2.5.1"),
            "n_mutants": len(mutants),
            "seed": args.seed,
            "sample_indices": draw_sample(len(mutants), args.sample, args.seed),
            "results": [],
            "triage": {},
        }
    if args.triage_from:
        # reuse the triage of an earlier report for the same mutants (same key and diff)
        old = json.loads(Path(args.triage_from).read_text())
        diffs = {r["key"]: r["diff"] for r in old["results"]}
        report["triage_from"] = str(args.triage_from)
        cur = {mutant_key(m): m for m in mutants}
        report["inherited_triage"] = {
            k: v
            for k, v in old.get("triage", {}).items()
            if k in cur
            and k in diffs
            and diffs[k] == _diff(source, mutate_source(module, source, cur[k]))
        }
    done = {r["index"]: r for r in report["results"]}
    # processed in a seeded random order: the mutants done so far (an interrupted run) are
    # themselves a uniform random sample of the module's mutants
    order = np.random.default_rng([args.seed, 1]).permutation(report["sample_indices"])
    todo = [
        int(i)
        for i in order
        if i not in done
        or (
            args.rerun_survivors
            and done[i]["status"] == "survived"
            and report["triage"].get(done[i]["key"], {}).get("verdict") != "equivalent"
        )
    ]

    def _terminate(signum, frame):  # SIGTERM: leave through ``finally`` (restores the file)
        raise KeyboardInterrupt(f"signal {signum}")

    signal.signal(signal.SIGTERM, _terminate)
    for n, i in enumerate(todo, 1):
        m = mutants[i]
        mutated = mutate_source(module, source, m)
        t0 = time.perf_counter()
        try:
            Path(module).write_text(mutated)
            try:
                rerun = args.rerun_survivors and i in done
                cmd = args.rerun_runner if rerun and args.rerun_runner else report["runner"]
                proc = subprocess.run(
                    cmd,
                    shell=True,
                    timeout=args.timeout,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
                status = "survived" if proc.returncode == 0 else "killed"
            except subprocess.TimeoutExpired:
                status = "timeout"
        finally:
            Path(module).write_text(source)
        row = {
            "index": i,
            "key": mutant_key(m),
            "line_number": m["line_number"],
            "diff": _diff(source, mutated),
            "status": status,
            "seconds": round(time.perf_counter() - t0, 1),
        }
        if i in done and args.rerun_survivors and args.rerun_runner:
            row["rerun_runner"] = args.rerun_runner
        done[i] = row
        report["results"] = [done[j] for j in sorted(done)]
        report["summary"] = score(report, args.alpha)
        _write(out, report)
        print(f"[{n}/{len(todo)}] {row['key']} {status} {row['seconds']} s", flush=True)
    report["summary"] = score(report, args.alpha)
    _write(out, report)
    return report


#: modules scored exhaustively with ``mutmut run`` itself (docs/mutation.md, tables there):
#: (mutants, killed, equivalent, survived)
MUTMUT_RUNS = {
    "ppadrc/claims/stats.py": (108, 102, 6, 0),
    "ppadrc/network/fault_condition.py": (205, 181, 24, 0),
    "ppadrc/privacy/exact.py": (261, 238, 23, 0),
}
README_MARKERS = ("<!-- mutation-scores:start -->", "<!-- mutation-scores:end -->")
DOCS_MARKERS = ("<!-- mutation-sampled:start -->", "<!-- mutation-sampled:end -->")


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %".replace(".0 %", " %")


def _cell(text: str) -> str:
    return "`" + text.replace("`", "'").replace("|", "\\|") + "`"


def render_tables(reports: list[dict]) -> tuple[str, str]:
    """(README table of every core module's score, docs body: per sampled module its command,
    sample and every surviving mutant with its triage), from the reports."""
    rows = ["| module | mutants | run | killed | equivalent | survived | score [95 % interval] |"]
    rows.append("|---|---|---|---|---|---|---|")
    for mod, (n, k, e, sv) in MUTMUT_RUNS.items():
        rows.append(f"| `{mod}` | {n} | all | {k} | {e} | {sv} | {_pct(k / (n - e))} |")
    docs = []
    for rep in sorted(reports, key=lambda r: r["module"]):
        s = score(rep, 0.05)
        run = "all" if s["exhaustive"] else f"{s['sampled']} sampled (seed {rep['seed']})"
        sc = _pct(s["score"])
        if s["interval"]:
            lo, hi = s["interval"]
            sc += f" [{lo:.2f}, {hi:.2f}]"
        rows.append(
            f"| `{rep['module']}` | {rep['n_mutants']} | {run} | {s['killed']} | "
            f"{s['equivalent']} | {s['survived']} | {sc} |"
        )
        triage = {**rep.get("inherited_triage", {}), **rep.get("triage", {})}
        docs.append(f"### `{rep['module']}`\n")
        docs.append(f"Command (`--runner`): `{rep['runner']}`\n")
        docs.append(
            f"{rep['n_mutants']} mutants; {run}: {s['killed']} killed, {s['equivalent']} "
            f"equivalent, {s['survived']} survived; score {sc}"
            + (" (95 % Clopper–Pearson interval for the module)." if s["interval"] else ".")
            + "\n"
        )
        reruns = sorted({r["rerun_runner"] for r in rep["results"] if r.get("rerun_runner")})
        for cmd in reruns:
            docs.append(
                f"The survivors killed by a new test were run again (`--rerun-survivors`) with "
                f"`{cmd}`.\n"
            )
        listed = [r for r in rep["results"] if r["key"] in triage]
        if listed:
            docs.append("| mutant | diff | triage |")
            docs.append("|---|---|---|")
            for r in listed:
                t = triage[r["key"]]
                what = (f"killed by `{t['by']}`" if t["verdict"] == "killed" else t["verdict"]) + (
                    f": {t['reason']}" if t.get("reason") else ""
                )
                what = what.replace("|", "\\|")
                docs.append(
                    f"| {r['key']} | {_cell(' / '.join(r['diff'].splitlines()))} | {what} |"
                )
            docs.append("")
    return "\n".join(rows), "\n".join(docs).rstrip()


def render(paths: list[str], check: bool) -> int:
    """Write (or with ``check``, verify) the tables in README.md and docs/mutation.md."""
    sys.path.insert(0, str(Path(__file__).parent))
    from _pages import splice, write_or_check

    root = Path(__file__).resolve().parents[1]
    reports = [json.loads(Path(p).read_text()) for p in paths]
    table, body = render_tables(reports)
    hint = "python benchmarks/mutation_sample.py --render records/mutation/*.json"
    rc = 0
    for page, (a, b), text in (
        (root / "README.md", README_MARKERS, table),
        (root / "docs" / "mutation.md", DOCS_MARKERS, body),
    ):
        new = splice(page.read_text(), a, b, text, page)
        rc |= write_or_check(page, new, check, hint)
    return rc


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("module", nargs="?", help="the source file to mutate (repository-relative)")
    p.add_argument("--runner", help="command; exit 0 = the mutant survived")
    p.add_argument("--sample", type=int, default=60, help="mutants to draw (0: all)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sample")
    p.add_argument("--alpha", type=float, default=0.05, help="1 - level of the interval")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per mutant")
    p.add_argument("--out", help="JSON report (also the checkpoint)")
    p.add_argument("--resume", action="store_true", help="continue the report in --out")
    p.add_argument(
        "--rerun-survivors",
        action="store_true",
        help="run the survivors not triaged equivalent again",
    )
    p.add_argument(
        "--rerun-runner",
        metavar="CMD",
        help="with --rerun-survivors: the command for the reruns (e.g. the new tests only; "
        "stored per mutant)",
    )
    p.add_argument(
        "--triage", metavar="FILE", help="set the report's triage map from FILE (JSON) and exit"
    )
    p.add_argument(
        "--triage-from",
        metavar="REPORT",
        help="reuse REPORT's triage for the same mutants (same key and diff)",
    )
    p.add_argument("--check", action="store_true", help="exit 1 if a survivor is left untriaged")
    p.add_argument(
        "--summary", nargs="+", metavar="REPORT", help="print the reports' summaries and exit"
    )
    p.add_argument("--render", nargs="+", metavar="REPORT", help="write the README and docs tables")
    p.add_argument("--render-check", action="store_true", help="with --render: check, do not write")
    args = p.parse_args(argv)
    if args.render:
        return render(args.render, args.render_check)
    if args.summary:
        out = {}
        for path in args.summary:
            report = json.loads(Path(path).read_text())
            if report.get("schema") != SCHEMA:
                raise SystemExit(f"{path} is not a {SCHEMA} report")
            out[report["module"]] = {
                **score(report, args.alpha),
                "n_mutants": report["n_mutants"],
                "runner": report["runner"],
                "seed": report["seed"],
                "report": str(path),
            }
        print(json.dumps(out, indent=1))
        return 0
    if args.triage:
        if not args.out:
            p.error("--triage needs --out (the report)")
        report = json.loads(Path(args.out).read_text())
        triage = json.loads(Path(args.triage).read_text())
        keys = {r["key"] for r in report["results"]}
        unknown = sorted(set(triage) - keys)
        if unknown:
            raise SystemExit(f"{args.triage}: not mutants of the report: {unknown}")
        report["triage"] = triage
        report["summary"] = score(report, args.alpha)
        _write(Path(args.out), report)
        print(json.dumps(report["summary"], indent=1))
        return 0
    if not args.module or not args.out:
        p.error("a module and --out are needed")
    if not args.runner and not args.resume:
        p.error("--runner is needed for a new report")
    report = run(args)
    print(json.dumps(report["summary"], indent=1))
    if args.check and report["summary"]["untriaged_survivors"]:
        print(f"untriaged survivors: {report['summary']['untriaged_survivors']}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
