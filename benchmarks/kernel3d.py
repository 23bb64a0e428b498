"""Cost of the 3-D per-set centerpoint kernel by path, on the received sets of paper-3d runs.

    python benchmarks/kernel3d.py [--runs R] [--seed S]

Re-assembles every received set of R runs of the ``paper-3d`` preset (transcripts recorded every
round), replays ``kernels.centerpoint_3d`` on each (checking that it returns the recorded s_i(t)
bit for bit) and prints, per path, the number of sets, the total and the mean time: ``lp`` (a
double of depth >= ceil(m/4) found), ``rounding`` (rounding-level centerpoint: depth region
without a double of that depth; certificate), and the share of the rounding-level sets that
needed the exact rational vertex (``_certify``) because the double-double certificate failed.
Times include the Python call overhead (about 1 us per call).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ppadrc import dynamics
from ppadrc.geometry._scaling import scaled_copy
from ppadrc.geometry.exact3d import exact3d_rounding
from ppadrc.geometry.kernels import centerpoint_3d
from ppadrc.scenario import load_scenario


def received_sets(runs: int, seed: int):
    sc = load_scenario("paper-3d")
    for r in range(runs):
        tr = dynamics.run(sc, seed=seed, run_index=r, record_every=1)
        nb = tr.X.shape[1]
        for t in range(tr.Y.shape[0]):
            for i in range(nb):
                own = getattr(sc, "include_self", False)
                pts = [tr.Y[t, j] for j in range(nb) if tr.adj[t, i, j] or (own and j == i)]
                pts += [
                    tr.F[t, f, i] for f in range(tr.F.shape[1]) if not np.isnan(tr.F[t, f, i, 0])
                ]
                yield np.array(pts), tr.S[t, i]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    sets = list(received_sets(args.runs, args.seed))
    s = np.empty(3)
    centerpoint_3d(sets[0][0].copy(), len(sets[0][0]), s)  # compile / load
    stats: dict[str, list[float]] = {"lp": [], "rounding": []}
    rational = 0
    mismatch = 0
    for P, S in sets:
        m = len(P)
        t0 = time.perf_counter()
        dep, k, _ = centerpoint_3d(P.copy(), m, s)
        dt = time.perf_counter() - t0
        mismatch += not np.array_equal(s, S)
        if dep >= k:
            stats["lp"].append(dt)
        else:
            stats["rounding"].append(dt)
            Ps, _, _ = scaled_copy(P.copy(), m)
            _, _, cert = exact3d_rounding(Ps, k, np.empty((2, 3)), np.empty(3))
            rational += not cert
    print(f"{len(sets)} sets from {args.runs} runs; s_i(t) differs from the transcript: {mismatch}")
    for name, ts in stats.items():
        if ts:
            mean = np.mean(ts) * 1e6
            print(f"{name:>9}: {len(ts):>6} sets  total {sum(ts):8.3f} s  mean {mean:9.1f} us")
    print(f"rounding-level sets needing the rational vertex: {rational}")


if __name__ == "__main__":
    main()
