"""Regenerate the preset JSON files of the paper's Section VI.

Run: python -m ppadrc.presets._generate

The paper does not give the initial positions; they are drawn here with fixed seeds and stored in
the JSON files (the presets are data: this script only documents how they were chosen).

Every preset uses the paper's reading, stated explicitly (``include_self: false``): G(t) has no
self loops (Lemma 1: [M(t)]_ii = 1 - gamma_i(t), H(t) zero on the diagonal), so s_i(t) is a
centerpoint of the in-neighbours' transmissions only, and the fault condition is the printed
n_f(t) < |N_i^in(t)|/(d+1) with i not in N_i^in(t), i.e. n_f*(d+1) < |N_i^in| (d = 2, 3). The
graphs satisfy it at every round by construction:

* paper-2d(-partial): each normal robot hears both faulty robots and k random normal robots,
  |N_in| = k + 2, and 2 < (k + 2)/3 needs k >= 5 (min_normal_in = 5; k <= 7).
* paper-3d: one random faulty robot, |N_in| = k + 1, and 1 < (k + 1)/4 needs k >= 4; k = 4 would
  give m = 5 = d + 2 points, whose depth-2 region is a single Radon point that floating point
  usually cannot represent (README F5), so min_normal_in = 5 (m >= 6).
* paper-privacy(-prime): complete graph, 5 normal + 1 faulty: |N_in| = 4 + 1 = 5 and 1 < 5/3.

Rounds of the random graphs whose normal subgraph is not rooted are redrawn, so every round is a
jointly reachable window and ``graph.max_window = 1`` (stated explicitly) is the bound checked;
the complete graph has max_window = 1 too.

* paper-2d / paper-2d-partial: 8 normal robots uniform in [-1, 1]^2 (seed searched from 0 upward)
  such that the faulty box [-0.7, -0.3] x [0.3, 0.7] lies outside their hull (the paper: faulty
  messages would drag a non-resilient system "outside the convex hull, at its upper-left corner")
  and the hull diameter is close to the paper's mu(A) = 1.77.
* paper-3d: 10 normal robots uniform in [-1, 1]^3 with hull diameter close to mu(A) = 2.75.
  Faulty messages: uniform in [-0.7, -0.3] x [0.3, 0.7] x [0.3, 0.7] (the paper does not say).
* paper-privacy / paper-privacy-prime: 5 normal robots uniform in [-1, 1]^2 (seed 7); the second
  configuration moves robot 0 by (0.1, 0.2), so dist(x0, x0') = sqrt(0.05) = 0.2236 as in the
  paper. gamma_i(t) = gamma_l = 0.4 for all i, t (the paper gives only gamma_l; the constant
  schedule at gamma_l is the case where Theorem 4's bound on the coupling shift is attained).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull, Delaunay

HERE = Path(__file__).parent

INCLUDE_SELF_NOTE = (
    "the paper's reading: G(t) has no self loops ([M(t)]_ii = 1 - gamma_i(t), H(t) zero on the "
    "diagonal in Lemma 1), so s_i(t) is a centerpoint of the in-neighbours' transmissions only "
    "and m = |N_i^in(t)|; set include_self to true for the variant in which agent i adds its "
    "own y_i(t) (then m = |N_i^in(t)| + 1 is used in the fault condition)"
)


def _diam(x):
    return max(np.linalg.norm(a - b) for a in x for b in x)


def _box_outside(x, low, high):
    tri = Delaunay(x)
    g = np.stack(np.meshgrid(np.linspace(low[0], high[0], 9), np.linspace(low[1], high[1], 9)), -1)
    return bool(np.all(tri.find_simplex(g.reshape(-1, 2)) < 0))


def _search(n, d, target, extra=None):
    for seed in range(10_000):
        x = np.random.default_rng(seed).uniform(-1, 1, size=(n, d))
        ConvexHull(x)
        if abs(_diam(x) - target) < 0.03 and (extra is None or extra(x)):
            return seed, np.round(x, 4)
    raise RuntimeError("no seed found")


def _base(
    name, desc, x0, faulty, graph, noise, step, centerpoint, notes, include_self=False, **extra
):
    out = {
        "schema": "ppadrc.scenario/v1",
        "name": name,
        "description": desc,
        "dimension": int(x0.shape[1]),
        "initial_states": x0.tolist(),
        "faulty": faulty,
        "graph": graph,
        "noise": noise,
        "step_size": step,
        "iterations": 1000,
        "runs": 1000,
        "centerpoint": centerpoint,
        "include_self": include_self,
        "allow_violations": False,
        "notes": notes,
    }
    out.update(extra)
    return out


def main() -> None:
    box2 = {"kind": "uniform_box", "low": [-0.7, 0.3], "high": [-0.3, 0.7]}
    seed2, x2 = _search(8, 2, 1.77, lambda x: _box_outside(x, [-0.7, 0.3], [-0.3, 0.7]))
    g2 = {
        "kind": "random_in_neighbourhoods",
        "min_normal_in": 5,
        "faulty_links": "all",
        "require_rooted_each_round": True,
        "max_window": 1,
    }
    step08 = {"kind": "constant", "value": 0.8, "gamma_l": 0.8, "gamma_m": 0.8}
    common_notes = {
        "initial_states": f"not given by the paper; uniform in [-1,1]^d, seed {seed2} "
        "(see ppadrc/presets/_generate.py)",
        "include_self": INCLUDE_SELF_NOTE,
        "graph": "each round every normal robot hears both faulty robots and a uniformly random "
        "set of k >= 5 of the 7 other normal robots (k uniform on 5..7): |N_i^in(t)| = k + 2, "
        "and the paper's condition n_f = 2 < |N_i^in|/(d+1) = (k+2)/3 needs k >= 5 (k = 4 "
        "gives 2 < 6/3 = 2, false); exact2d's g = ceil((k+2)/3) >= 3 > 2 as well. Rounds whose "
        "normal subgraph is not rooted are redrawn, so every round is a jointly reachable "
        "window (max_window = 1)",
    }
    presets = {
        "paper-2d": _base(
            "paper-2d",
            "Section VI-A: 10 robots (8 normal, 2 faulty sending uniform points from "
            "[-0.7,-0.3]x[0.3,0.7] to each normal robot), random time-varying in-neighbourhoods, "
            "gamma = 0.8, lambda = 2, upsilon = 0.75, 1000 runs x 1000 iterations",
            x2,
            {"count": 2, "strategy": box2},
            g2,
            {"scale": 2.0, "decay": 0.75, "dims": None},
            step08,
            "exact2d",
            dict(common_notes, paper_sample_mean=[-0.160, 0.239]),
        ),
        "paper-2d-partial": _base(
            "paper-2d-partial",
            "Section VI-A, Theorem 3 case 1: as paper-2d with noise on the second dimension only "
            "(lambda = 2, upsilon = 0.75; cases 2-3: lambda = 2.5, upsilon = 0.75 / 0.85)",
            x2,
            {"count": 2, "strategy": box2},
            g2,
            {"scale": 2.0, "decay": 0.75, "dims": [1]},
            step08,
            "exact2d",
            dict(
                common_notes,
                paper_variances_dim2=[0.066, 0.117, 0.219],
                paper_r2=0.3,
                paper_mu_A=1.77,
                paper_D_H_A_C=0.919,
            ),
        ),
    }
    seed3, x3 = _search(10, 3, 2.75)
    presets["paper-3d"] = _base(
        "paper-3d",
        "Section VI-B: 12 robots (10 normal, 2 faulty); each normal robot hears one randomly "
        "chosen faulty robot and >= 5 random normal robots; gamma = 0.8, lambda = 2, "
        "upsilon = 0.75, 1000 runs x 1000 iterations",
        x3,
        {
            "count": 2,
            "strategy": {"kind": "uniform_box", "low": [-0.7, 0.3, 0.3], "high": [-0.3, 0.7, 0.7]},
        },
        {
            "kind": "random_in_neighbourhoods",
            "min_normal_in": 5,
            "faulty_links": "one_random",
            "require_rooted_each_round": True,
            "max_window": 1,
        },
        {"scale": 2.0, "decay": 0.75, "dims": None},
        step08,
        "exact",
        {
            "initial_states": f"not given by the paper; uniform in [-1,1]^3, seed {seed3}",
            "centerpoint": "the paper uses a depth-n/6 algorithm (Har-Peled et al.); ppadrc uses "
            "the exact Tukey median (depth >= ceil(m/4)); the fault condition uses that g",
            "faulty_strategy": "not given by the paper; uniform box chosen",
            "include_self": INCLUDE_SELF_NOTE,
            "graph": "each round every normal robot hears one uniformly chosen faulty robot and "
            "a uniformly random set of k >= 5 of the 9 other normal robots: |N_i^in(t)| = k + 1; "
            "the paper's condition 1 < (k+1)/4 needs k >= 4, but k = 4 gives m = 5 = d + 2 "
            "points whose depth-2 region is a single Radon point, usually not representable in "
            "floating point (README F5), so k >= 5 (m >= 6). Rounds whose normal subgraph is "
            "not rooted are redrawn (max_window = 1)",
            "paper_sample_mean": [0.051, 0.250, -0.312],
            "paper_mu_A": 2.75,
        },
    )
    approx = json.loads(json.dumps(presets["paper-3d"]))
    approx.update(
        name="paper-3d-approx",
        description="Section VI-B with the paper's depth-n/6 centerpoint: as paper-3d, with "
        "g(m, 3) = ceil(m/6) in the fault condition and the kernel's acceptance "
        "(centerpoint_depth n/6), so each normal robot hears one random faulty robot and >= 6 "
        "random normal robots",
        centerpoint_depth="n/6",
    )
    approx["graph"]["min_normal_in"] = 6
    approx["notes"].update(
        centerpoint="the paper's depth-n/6 choice (Har-Peled et al., Section VI-B), which "
        "ppadrc does not implement: the exact Tukey-median kernel runs (depth >= ceil(m/4) when "
        "a double of that depth exists, which satisfies n/6), and when none exists (README F5) "
        "the point it found is accepted if its exact depth is >= ceil(m/6); the fault "
        "condition uses g(m, 3) = ceil(m/6)",
        graph="each round every normal robot hears one uniformly chosen faulty robot and a "
        "uniformly random set of k >= 6 of the 9 other normal robots: |N_i^in(t)| = k + 1 = m; "
        "the n/6 algorithm needs n_f = 1 < ceil(m/6), i.e. m >= 7 (README F14: the paper "
        "prints the /4 condition, which the n/6 algorithm does not meet at m = 5, 6). Rounds "
        "whose normal subgraph is not rooted are redrawn (max_window = 1)",
    )
    presets["paper-3d-approx"] = approx
    xp = np.round(np.random.default_rng(7).uniform(-1, 1, size=(5, 2)), 4)
    xq = xp.copy()
    xq[0] += [0.1, 0.2]
    priv = {
        "faulty": {
            "count": 1,
            "strategy": {"kind": "uniform_box", "low": [-0.7, 0.4], "high": [-0.4, 0.7]},
        },
        "graph": {"kind": "complete", "max_window": 1},
        "noise": {"scale": 2.0, "decay": 0.75, "dims": None},
        "step": {"kind": "constant", "value": 0.4, "gamma_l": 0.4, "gamma_m": 0.4},
    }
    for name, x, other in (("paper-privacy", xp, xq), ("paper-privacy-prime", xq, xp)):
        presets[name] = _base(
            name,
            "Section VI-C: 5 normal robots + 1 faulty (uniform from [-0.7,-0.4]x[0.4,0.7], "
            "different per recipient), complete graph, lambda = 2, upsilon = 0.75, gamma_l = 0.4; "
            "the two initial configurations are at dist = 0.2236",
            x,
            priv["faulty"],
            priv["graph"],
            priv["noise"],
            priv["step"],
            "exact2d",
            {
                "initial_states": "not given by the paper; seed 7, robot 0 moved by (0.1, 0.2) "
                "in the other configuration",
                "other_initial_states": other.tolist(),
                "dist_x0_x0prime": float(np.max(np.linalg.norm(xp - xq, axis=1))),
                "step_size": "gamma_i(t) = gamma_l = 0.4 (paper gives only gamma_l)",
                "include_self": INCLUDE_SELF_NOTE,
                "graph": "complete graph (every round rooted, max_window = 1): each normal robot "
                "hears the 4 other normal robots and the faulty one, |N_i^in| = 5, and the "
                "paper's condition 1 < 5/3 holds (exact2d: g(5, 2) = 2 > 1)",
                "paper_renyi_bound": "0.9374 alpha",
                "paper_renyi_alpha2_estimate": 1.2863,
            },
        )
    for name, data in presets.items():
        (HERE / f"{name}.json").write_text(json.dumps(data, indent=1) + "\n")
        print(name)


if __name__ == "__main__":
    main()
