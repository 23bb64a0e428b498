"""Certified exact centerpoints at large n: time and exact depth (issue 11 acceptance).

    python benchmarks/centerpoint_large_n.py [--repeat R] [--cases 2:10000,3:1000]

For each (d, n) and distribution (Gaussian; moment curve; d + 1 clusters far apart, the
configuration where ceil(n/(d+1)) is nearly the maximum depth) the registry's ``exact`` is run
(n above MAX_N[d]: the cutting-plane centerpoint). Prints one JSON object per case: wall time
of the call (median over R repeats, after one warm-up call that compiles the numba kernels),
the time of one exact depth evaluation of the returned point (the verification share), the
certified exact depth, the guarantee ceil(n/(d+1)) and the certificate's counters.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from ppadrc.geometry import centerpoint
from ppadrc.geometry.depth import halfspace_depth


def distributions(n: int, d: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    t = rng.uniform(-1, 1, n)
    verts = np.vstack([np.zeros(d), np.eye(d)]) * 1e3
    return {
        "gaussian": rng.normal(size=(n, d)),
        "moment-curve": np.stack([t ** (j + 1) for j in range(d)], axis=1),
        "clusters-far-apart": verts[rng.integers(0, d + 1, n)] + 1e-3 * rng.normal(size=(n, d)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cases", default="2:10000,3:1000")
    args = ap.parse_args()
    cases = [tuple(int(v) for v in c.split(":")) for c in args.cases.split(",")]
    warm = np.random.default_rng(0).normal(size=(50, 3))
    centerpoint(warm[:, :2], "exact")
    centerpoint(warm, "exact")
    for d, n in cases:
        for name, pts in distributions(n, d, np.random.default_rng(1000 * d + n)).items():
            times = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                res = centerpoint(pts, "exact")
                times.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            dep = int(halfspace_depth(pts, res.point[None])[0])
            t_depth = time.perf_counter() - t0
            cert = res.certificate
            print(
                json.dumps(
                    {
                        "d": d,
                        "n": n,
                        "distribution": name,
                        "method": cert.get("method"),
                        "time_s": round(statistics.median(times), 4),
                        "times_s": [round(t, 4) for t in times],
                        "exact_depth_time_s": round(t_depth, 4),
                        "depth": res.depth,
                        "depth_recomputed": dep,
                        "guarantee": res.guarantee,
                        "depth_fraction": round(res.depth / n, 4),
                        "meets_guarantee": res.depth >= res.guarantee,
                        "candidate": cert.get("candidate"),
                        "n_lp": cert.get("n_lp"),
                        "n_cuts": cert.get("n_cuts"),
                        "n_reframe": cert.get("n_reframe"),
                        "n_exact_depths": cert.get("n_exact_depths"),
                    }
                ),
                flush=True,
            )


if __name__ == "__main__":
    main()
