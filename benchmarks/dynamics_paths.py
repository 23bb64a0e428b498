"""Cost per centerpoint of the dynamics' two engines: the numba kernels against the generic path.

For each (scenario, algorithm) cell, runs ``ppadrc.dynamics.run_batch`` on R runs x T rounds
without faulty agents (radon's g = 1 is met too; 3-D sets have >= 6 points) and with
``allow_violations`` on (which only disables the kernels' settled-state early exit, so every
round computes every centerpoint), after one warm-up run (numba compilation and caches apart),
and prints the wall time per centerpoint (= per (run, t, i)), median of the repeats. Output:
one JSON object per line, then the generic / kernel ratios.

Usage: ``python benchmarks/dynamics_paths.py [--runs R] [--iterations T] [--repeats K]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

from ppadrc import dynamics
from ppadrc.scenario import load_scenario

#: (preset, centerpoint): the kernels' own pairs first, then the generic path on the same set-up
CELLS = (
    ("paper-2d", "exact2d"),
    ("paper-2d", "exact"),
    ("paper-2d", "radon"),
    ("paper-2d", "tverberg"),
    ("paper-3d", "exact"),
    ("paper-3d", "radon"),
    ("paper-3d", "tverberg"),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("--iterations", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    per = {}
    for preset, alg in CELLS:
        sc = load_scenario(preset).replace(
            iterations=args.iterations,
            centerpoint=alg,
            allow_violations=True,
            faulty={"count": 0, "strategy": {"kind": "silent"}},
        )
        if sc.dimension == 3:  # m >= d + 3 = 6: tverberg cannot certify m = d + 2 (F5)
            sc = sc.replace(graph=dict(sc.graph, min_normal_in=6))
        dynamics.run_batch(sc.replace(iterations=2), 0, [0])  # compile / load caches
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            dynamics.run_batch(sc, 0, range(args.runs))
            times.append(time.perf_counter() - t0)
        n_cp = args.runs * args.iterations * sc.n_normal
        cost = statistics.median(times) / n_cp
        per[(preset, alg)] = cost
        row = {
            "scenario": preset,
            "centerpoint": alg,
            "engine": dynamics.engine(sc),
            "centerpoints": n_cp,
            "seconds_per_centerpoint": cost,
            "load_average": os.getloadavg()[0],
        }
        print(json.dumps(row), flush=True)
    kernel_alg = {p: dynamics.KERNEL_ALGORITHM[load_scenario(p).dimension] for p, _ in CELLS}
    ratios = {
        f"{p}/{a}": per[(p, a)] / per[(p, kernel_alg[p])] for p, a in CELLS if a != kernel_alg[p]
    }
    print(json.dumps({"generic_over_kernel": ratios}))


if __name__ == "__main__":
    main()
