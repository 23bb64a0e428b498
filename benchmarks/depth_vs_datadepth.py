"""Exact halfspace depth: ppadrc against data-depth's exact method, side by side.

    python benchmarks/depth_vs_datadepth.py [--repeat R] [--seed S]

Cases (the issue's): d = 2, n = 1000, 1000 queries; d = 3, n = 1000, 20 queries; d = 4, n = 200,
5 queries; Gaussian data, queries = Gaussian * 0.3 (interior). Each side is warmed up once
(numba compilation / torch import excluded), then timed R times alternately; the median
is printed with the ratio ours / data-depth, and the two depth vectors are compared (data-depth
returns depth / n as floats; rounded counts). Needs the ``crosscheck`` extra (data-depth).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ppadrc.geometry.depth import halfspace_depth

CASES = [(2, 1000, 1000), (3, 1000, 20), (4, 200, 5)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    from depth.model.multivariate import halfspace  # data-depth

    rng = np.random.default_rng(args.seed)
    head = ("d", "n", "queries", "ppadrc s", "data-depth s", "ratio", "same")
    print(" ".join(f"{h:>{w}}" for h, w in zip(head, (2, 5, 7, 9, 12, 6, 4))))
    for d, n, nq in CASES:
        P = rng.normal(size=(n, d))
        Q = rng.normal(size=(nq, d)) * 0.3
        ours = halfspace_depth(P[:50], Q[:1])  # compile
        halfspace(Q[:1], P[:50], exact=True, method="recursive")
        t_ours, t_dd = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            ours = halfspace_depth(P, Q)
            t_ours.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            ref = np.asarray(halfspace(Q, P, exact=True, method="recursive"))
            t_dd.append(time.perf_counter() - t0)
        a, b = float(np.median(t_ours)), float(np.median(t_dd))
        same = bool(np.array_equal(np.rint(ref * n).astype(int), ours))
        print(f"{d:>2} {n:>5} {nq:>7} {a:>9.3f} {b:>12.3f} {a / b:>6.2f} {same}")


if __name__ == "__main__":
    main()
