"""Costs behind the large-n cells of ``ppadrc bench`` (issue 11): prints one line per figure.

* ``--depth4``: one exact 4-D Tukey depth query (``halfspace_depth``) at growing n (Gaussian,
  the coordinate-wise median as query) and the fitted exponent, extrapolated to n = 10^4;
* ``--exact``: the registry's ``exact`` (verify=False) on the bench's own sets (``make_points``,
  seed 0, repeats -1..2) in 3-D / 4-D at n = 10^3 / 10^4, with the certificate kind
  (exact depth or group-depth lower bound) and its value beside g = ceil(n/(d+1));
* ``--tverberg``: the Tverberg point (``tverberg._compute``, no registry n limit) at n = 2000,
  4000 per d, the fitted exponent and the extrapolation to n = 10^4.

Timings depend on the machine's load (2 shared cores here: +-30 %); nothing is asserted.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _fit(ns: list[int], ts: list[float]) -> tuple[float, float]:
    """(log-log exponent k of the times, the time extrapolated to n = 10^4 from the last n)."""
    k = float(np.polyfit(np.log(ns), np.log(ts), 1)[0])
    return k, ts[-1] * (10_000 / ns[-1]) ** k


def depth4(ns: list[int]) -> None:
    from ppadrc.geometry.depth import halfspace_depth

    halfspace_depth(np.random.default_rng(0).normal(size=(20, 4)), np.zeros((1, 4)))  # compile
    ts = []
    for n in ns:
        pts = np.random.default_rng(n).normal(size=(n, 4))
        q = np.median(pts, axis=0)[None]
        t = time.perf_counter()
        dep = int(halfspace_depth(pts, q)[0])
        ts.append(time.perf_counter() - t)
        print(f"depth4 n={n} depth={dep} seconds={ts[-1]:.3f}", flush=True)
    if len(ns) >= 2:
        k, est = _fit(ns, ts)
        print(f"depth4 exponent={k:.2f} extrapolated n=10000: {est:.3g} s ({est / 3600:.3g} h)")


def exact(dists: list[str]) -> None:
    from ppadrc.bench.cases import make_points
    from ppadrc.errors import DegenerateInputError
    from ppadrc.geometry.registry import centerpoint

    for d, n in ((3, 1000), (3, 10_000), (4, 1000), (4, 10_000)):
        g = -(-n // (d + 1))
        for dist in dists:
            for rep in (-1, 0, 1, 2):
                pts = make_points(dist, n, d, 0, rep)
                t = time.perf_counter()
                try:
                    c = centerpoint(pts, "exact", verify=False).certificate
                    what = (
                        f"depth={c['depth']}"
                        if "depth" in c
                        else f"depth_lower_bound={c['depth_lower_bound']} (group depths)"
                    )
                except DegenerateInputError as exc:
                    what = f"DegenerateInputError: {str(exc)[:60]}"
                dt = time.perf_counter() - t
                print(f"exact d={d} n={n} {dist} rep={rep} g={g} {what} seconds={dt:.3f}")


def tverberg(dims: list[int], ns: list[int]) -> None:
    from ppadrc.bench.cases import make_points
    from ppadrc.geometry.tverberg import _compute

    _compute(make_points("gaussian", 50, 2, 0, 0), np.random.default_rng(1))
    for d in dims:
        ts = []
        for n in ns:
            pts = make_points("gaussian", n, d, 0, 0)
            t = time.perf_counter()
            _compute(pts, np.random.default_rng(1))
            ts.append(time.perf_counter() - t)
            print(f"tverberg d={d} n={n} seconds={ts[-1]:.2f}", flush=True)
        if len(ns) >= 2:
            k, est = _fit(ns, ts)
            print(f"tverberg d={d} exponent={k:.2f} extrapolated n=10000: {est:.3g} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depth4", type=int, nargs="*", help="n values (default 125 250 500)")
    ap.add_argument("--exact", nargs="*", help="distributions (default: all six)")
    ap.add_argument("--tverberg", type=int, nargs="*", help="dimensions (default 2 3 4 6)")
    ap.add_argument("--tverberg-n", type=int, nargs="+", default=[2000, 4000])
    a = ap.parse_args()
    if a.depth4 is not None:
        depth4(a.depth4 or [125, 250, 500])
    if a.exact is not None:
        from ppadrc.bench.spec import DISTRIBUTIONS

        exact(a.exact or list(DISTRIBUTIONS))
    if a.tverberg is not None:
        tverberg(a.tverberg or [2, 3, 4, 6], a.tverberg_n)
    if a.depth4 is None and a.exact is None and a.tverberg is None:
        ap.print_help()


if __name__ == "__main__":
    main()
