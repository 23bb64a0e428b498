"""Cold start of the README's first simulation: ``ppadrc simulate --scenario paper-2d``.

Copies the ``ppadrc`` package (sources and preset data only, no ``__pycache__``, so numba has no
cached kernel) into a fresh temporary directory, puts it first on ``PYTHONPATH`` and times the
command there twice: cold (empty numba cache: everything compiles) and warm (the cache the cold
run wrote). Prints one JSON object with both wall times, the command and the machine's load.

With ``--prime "ARGS"`` the copy first runs ``ppadrc ARGS`` (timed separately, e.g.
``--prime "verify"``, the README's first command after ``pip install``, or its paper-2d part
``--prime "verify --claims T1-safety --profile tiny"``) and the "cold" figure is then the first
simulate after it: it shows whether that command left the kernels compiled in the cache.

Both runs must give bit-identical final values (``cold_equals_warm``; compiling in parallel
changes no result). ``--repeat K`` measures K fresh copies one after the other and adds the
median / min / max of the wall times.

Usage: ``python benchmarks/cold_start.py [--scenario paper-2d] [--runs N] [--workers W]
[--prime ARGS] [--repeat K]`` (defaults: the scenario's own runs, the CLI's default workers, no
priming, one copy).
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper-2d")
    ap.add_argument("--runs", type=int, default=None)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--prime", default=None, help="ppadrc arguments run in the copy first")
    ap.add_argument("--repeat", type=int, default=1, help="fresh copies measured in turn")
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    results = [measure(args) for _ in range(args.repeat)]
    if args.repeat == 1:
        print(json.dumps(results[0], indent=1))
        return
    summary = {}
    for label in ("cold", "warm"):
        walls = [r[label]["wall_s"] for r in results]
        summary[label] = {
            "wall_s": walls,
            "median_s": round(statistics.median(walls), 2),
            "min_s": min(walls),
            "max_s": max(walls),
        }
    summary["cold_equals_warm"] = all(r["cold_equals_warm"] for r in results)
    print(json.dumps({"runs": results, "summary": summary}, indent=1))


def measure(args) -> dict:
    """One fresh package copy: the cold and the warm run (module docstring)."""
    with tempfile.TemporaryDirectory(prefix="ppadrc-cold-") as tmp:
        tmp = Path(tmp)
        shutil.copytree(
            ROOT / "ppadrc",
            tmp / "ppadrc",
            ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.pyc"),
        )
        assert not list((tmp / "ppadrc").rglob("*.nbi")), "copy holds numba caches"
        env = dict(os.environ, PYTHONPATH=str(tmp), NUMBA_CACHE_DIR="")
        env.pop("NUMBA_CACHE_DIR")
        check = subprocess.run(
            [sys.executable, "-c", "import ppadrc; print(ppadrc.__file__)"],
            env=env,
            capture_output=True,
            text=True,
            check=True,
            cwd=tmp,
        ).stdout.strip()
        if not check.startswith(str(tmp)):
            raise SystemExit(f"the copy is not the package imported: {check}")
        cmd = [sys.executable, "-m", "ppadrc.cli", "simulate", "--scenario", args.scenario]
        if args.runs is not None:
            cmd += ["--runs", str(args.runs)]
        if args.workers is not None:
            cmd += ["--workers", str(args.workers)]
        result = {"command": " ".join(["ppadrc"] + cmd[3:]), "package_copy": str(tmp)}
        if args.prime:
            pcmd = [sys.executable, "-m", "ppadrc.cli"] + shlex.split(args.prime)
            pcmd += ["--out", str(tmp / "out-prime")] if "--out" not in pcmd else []
            t0 = time.perf_counter()
            cpu0 = os.times()
            proc = subprocess.run(pcmd, env=env, capture_output=True, text=True, cwd=tmp)
            cpu1 = os.times()
            result["prime"] = {
                "command": " ".join(["ppadrc"] + pcmd[3:]),
                "returncode": proc.returncode,
                "wall_s": round(time.perf_counter() - t0, 2),
                "cpu_children_s": round(
                    (cpu1.children_user - cpu0.children_user)
                    + (cpu1.children_system - cpu0.children_system),
                    2,
                ),
                "cache_files_written": len(list((tmp / "ppadrc").rglob("*.nbi"))),
            }
        for label in ("cold", "warm"):
            out = tmp / f"out-{label}"
            load = os.getloadavg()[0]
            t0 = time.perf_counter()
            cpu0 = os.times()
            proc = subprocess.run(
                cmd + ["--out", str(out), "--no-progress"],
                env=env,
                capture_output=True,
                text=True,
                cwd=tmp,
            )
            wall = time.perf_counter() - t0
            cpu1 = os.times()
            if proc.returncode != 0:
                raise SystemExit(f"{label} run failed ({proc.returncode}): {proc.stderr[-2000:]}")
            result[label] = {
                "wall_s": round(wall, 2),
                "cpu_children_s": round(
                    (cpu1.children_user - cpu0.children_user)
                    + (cpu1.children_system - cpu0.children_system),
                    2,
                ),
                "load_average_before": load,
            }
            if label == "cold":
                result["cache_files_written"] = len(list((tmp / "ppadrc").rglob("*.nbi")))
        finals = [np.load(tmp / f"out-{label}" / "final_values.npz") for label in ("cold", "warm")]
        result["cold_equals_warm"] = set(finals[0].files) == set(finals[1].files) and all(
            np.array_equal(finals[0][k], finals[1][k], equal_nan=True) for k in finals[0].files
        )
    return result


if __name__ == "__main__":
    main()
