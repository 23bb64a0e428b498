"""Exact halfspace depth: ppadrc against data-depth's exact method, side by side.

    python benchmarks/depth_vs_datadepth.py [--repeat R] [--seed S] [--queries interior|gaussian]
                                            [--threads T]

Cases (the issue's): d = 2, n = 1000, 1000 queries; d = 3, n = 1000, 20 queries; d = 4, n = 200,
5 queries; Gaussian data; queries = Gaussian * 0.3 (``interior``, default) or standard Gaussian
(``gaussian``: the points and queries of ``ppadrc bench``'s side-by-side section, drawn the same
way, so many queries are outlying and of small depth). Each side is warmed up once (numba
compilation / torch import excluded), then timed R times alternately; the medians of wall time
and of process CPU time are printed with both ratios ours / data-depth (CPU time is the fairer
figure on a loaded machine), and the two depth vectors are compared (data-depth returns depth / n
as floats; rounded counts). ``--threads T`` calls ``torch.set_num_threads(T)`` first (data-depth
imports torch; its exact method runs on one core here either way: its CPU time is about its wall
time on an idle machine). Needs the ``crosscheck`` extra (data-depth).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ppadrc.geometry.depth import halfspace_depth

CASES = [(2, 1000, 1000), (3, 1000, 20), (4, 200, 5)]


def _timed(fn, *args, **kw):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--queries", choices=("interior", "gaussian"), default="interior")
    ap.add_argument("--threads", type=int, default=None)
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    from depth.model.multivariate import halfspace  # data-depth

    if args.threads is not None:
        import torch

        torch.set_num_threads(args.threads)
    rng = np.random.default_rng(args.seed)
    head = ("d", "n", "queries", "ppadrc s", "data-depth s", "ratio", "cpu ratio", "same")
    print(" ".join(f"{h:>{w}}" for h, w in zip(head, (2, 5, 7, 9, 12, 6, 9, 4))))
    for d, n, nq in CASES:
        if args.queries == "gaussian":  # the draw of ppadrc.bench.crosscheck.depth_vs_datadepth
            r = np.random.default_rng(np.random.SeedSequence(args.seed, spawn_key=(7, d, n, nq)))
            P, Q = r.normal(size=(n, d)), r.normal(size=(nq, d))
        else:
            P = rng.normal(size=(n, d))
            Q = rng.normal(size=(nq, d)) * 0.3
        ours = halfspace_depth(P[:50], Q[:1])  # compile
        halfspace(Q[:1], P[:50], exact=True, method="recursive")
        w_ours, w_dd, c_ours, c_dd = [], [], [], []
        for _ in range(args.repeat):
            ours, w, c = _timed(halfspace_depth, P, Q)
            w_ours.append(w)
            c_ours.append(c)
            ref, w, c = _timed(halfspace, Q, P, exact=True, method="recursive")
            w_dd.append(w)
            c_dd.append(c)
        a, b = float(np.median(w_ours)), float(np.median(w_dd))
        ca, cb = float(np.median(c_ours)), float(np.median(c_dd))
        same = bool(np.array_equal(np.rint(np.asarray(ref) * n).astype(int), ours))
        print(f"{d:>2} {n:>5} {nq:>7} {a:>9.3f} {b:>12.3f} {a / b:>6.2f} {ca / cb:>9.2f} {same}")


if __name__ == "__main__":
    main()
