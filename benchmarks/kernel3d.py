"""Cost of the 3-D per-set centerpoint kernel by path, on the received sets of paper-3d runs.

    python benchmarks/kernel3d.py [--runs R] [--seed S] [--save FILE.npz | --compare FILE.npz]

Re-assembles every received set of R runs of the ``paper-3d`` preset (transcripts recorded every
round), replays ``kernels.centerpoint_3d`` on each (checking that it returns the recorded s_i(t)
bit for bit) and prints, per path, the number of sets, the total and the mean time: ``lp`` (a
double of depth >= ceil(m/4) found), ``rounding`` (rounding-level centerpoint: depth region
without a double of that depth; certificate), and the share of the rounding-level sets that
needed the exact rational vertex (``_certify``) because the double-double certificate failed.
Times include the Python call overhead (about 1 us per call). ``--save`` stores every output of
``kernels.centerpoint_3d_certified`` (point, depth, k, violation, exponent, certificate);
``--compare`` counts the sets whose outputs differ from a stored file bit for bit (run it after a
change of the kernel to check bit identity against the code that wrote the file).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ppadrc import dynamics
from ppadrc.geometry._scaling import scaled_copy
from ppadrc.geometry.exact3d import exact3d_rounding
from ppadrc.geometry.kernels import centerpoint_3d, centerpoint_3d_certified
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
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--save", help="store the kernel outputs (npz)")
    g.add_argument("--compare", help="compare the kernel outputs with a stored npz")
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
    if args.save or args.compare:
        out = {"point": [], "cert": [], "ints": [], "viol": []}
        for P, _ in sets:
            cert = np.empty((2, 3))
            dep, k, viol, e = centerpoint_3d_certified(P.copy(), len(P), s, cert)
            out["point"].append(s.copy())
            out["cert"].append(cert)
            out["ints"].append((dep, k, e))
            out["viol"].append(viol)
        arrs = {key: np.array(v) for key, v in out.items()}
        if args.save:
            np.savez(args.save, **arrs)
            print(f"saved {len(sets)} outputs to {args.save}")
        else:
            ref = np.load(args.compare)
            if any(ref[key].shape != a.shape for key, a in arrs.items()):
                print(f"{args.compare} holds other sets (shape mismatch)")
                return
            same = np.ones(len(sets), dtype=bool)
            for key, a in arrs.items():
                b = ref[key]
                eq = a.view(np.uint64) == b.view(np.uint64) if a.dtype.kind == "f" else a == b
                same &= eq.reshape(len(sets), -1).all(axis=1)
            print(f"outputs differing from {args.compare} bit for bit: {int((~same).sum())}")


if __name__ == "__main__":
    main()
