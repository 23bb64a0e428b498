"""The hulls A, B, C, D of Definition 10 / Theorem 3 and P{ξ ∈ C} against r (Section IV-C and
Section VI: Figs. ``fig:conv_compare``, ``fig:axis-para``, ``fig:pr``, ``fig:three_hausdorff``).

* ``hulls-abc`` / ``hulls-abd``: the paper's own 3-D example (six points, noise on z) with
  A, B, C and the box D, and D_H(B, C) against r beside the proof's D_H(B, C) = √(Σ r_k²).
* ``hausdorff-2d`` / ``hausdorff-3d``: the partial-noise experiments. For each noise case the
  final values ξ with A (green) and C (yellow, r = 0.3); then P{ξ ∈ C} against r, simulation
  (P^Si) against Theorem 3's bound P^Th = Π_k [1 − (λ²/(1 − υ²))/(l_k + r_k)²]⁺.

P^Si is exact given the samples: C = π_free(A) × Π_k [min_k − r, max_k + r], so ξ ∈ C iff its
noise-free part lies in π_free(A) (:func:`ppadrc.geometry.hull.hull_contains`, once) and every
noisy coordinate is within r of [min_k, max_k]; at r = 0.3 the result is checked against
``hull_contains(hull_C(...), ξ)``. l_k needs ψx̄₀ = E[ξ_k], unknown: we use the sample mean
(the paper does not say what it used); where no samples exist, l_k = 0, which gives a bound
valid for every ψ (l_k ≥ 0 because ψ is stochastic). The dotted curves are Lemma 5's first
inequality with the sample variance in place of λ²/(1 − υ²).
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..errors import DegenerateInputError
from ._common import (
    BLUE,
    CASE_COLOURS,
    GREEN,
    GREY,
    YELLOW,
    Context,
    FigureResult,
    Timer,
    caption_lines,
    draw_hull_2d,
    draw_hull_3d,
    fmt,
    new_figure,
    number,
    save_figure,
    set_equal_3d,
)
from .states import INITIAL_NOTE

#: the paper's 3-D example of Definition 10 (Section IV-C), noise on the z-axis
EXAMPLE_POINTS = np.array(
    [[1, 0, 0], [0, 2, 0], [-0.25, -0.25, 0], [0, 0, 2], [0, 1, 0], [0.25, 0.5, 0]], dtype=float
)
EXAMPLE_DIMS = [2]
EXAMPLE_R = 0.8

R0 = 0.3  # the paper's r_2 (2-D) and r_1 (3-D)
CASES_2D = ((2.0, 0.75), (2.5, 0.75), (2.5, 0.85))
PAPER_VAR_2D = (0.066, 0.117, 0.219)
CASES_3D = ((3.0, 0.80), (3.0, 0.85), (3.5, 0.85))
PAPER_VAR_3D = (0.307, 0.520, 0.737)
R_GRID = np.concatenate([[0.0], np.logspace(-3, math.log10(30.0), 240)])


# ----------------------------------------------------------------------------- membership
def _split(d: int, dims) -> tuple[np.ndarray, np.ndarray]:
    noisy = np.asarray(dims, dtype=int)
    return noisy, np.setdiff1d(np.arange(d), noisy)


def membership_curve(x0: np.ndarray, dims, xi: np.ndarray, r: np.ndarray) -> np.ndarray:
    """P^Si(r): the fraction of the rows of ξ inside C(r) (one r for every noisy dimension),
    exact given the samples (see the module docstring)."""
    from ..geometry.hull import hull_contains

    noisy, free = _split(x0.shape[1], dims)
    if free.size:
        free_in = hull_contains(x0[:, free], xi[:, free])
    else:
        free_in = np.ones(len(xi), dtype=bool)
    lo, hi = x0[:, noisy].min(axis=0), x0[:, noisy].max(axis=0)
    excess = np.max(np.maximum(np.maximum(lo - xi[:, noisy], xi[:, noisy] - hi), 0.0), axis=1)
    r = np.asarray(r, dtype=float)
    return np.mean(free_in[None, :] & (excess[None, :] <= r[:, None]), axis=1)


def theorem3_bound(sigma2, l, r) -> np.ndarray:
    """Π_k [1 − σ_k²/(l_k + r)²]⁺ for each r (0 where l_k + r <= 0)."""
    r = np.asarray(r, dtype=float)[:, None]
    s2 = np.asarray(sigma2, dtype=float)[None, :]
    ll = np.asarray(l, dtype=float)[None, :]
    den = ll + r
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(den > 0, 1.0 - s2 / den**2, 0.0)
    return np.prod(np.clip(f, 0.0, 1.0), axis=1)


def l_k(x0: np.ndarray, dims, mean: np.ndarray) -> np.ndarray:
    """l_k = min(ψx̄₀ − min_k, max_k − ψx̄₀) with ψx̄₀ estimated by ``mean`` (Lemma 5)."""
    noisy, _ = _split(x0.shape[1], dims)
    lo, hi = x0[:, noisy].min(axis=0), x0[:, noisy].max(axis=0)
    m = np.asarray(mean, dtype=float)[noisy]
    return np.minimum(m - lo, hi - m)


# ----------------------------------------------------------------------------- the example
def _example_numbers(r: float):
    from ..geometry.hull import boundary_hausdorff_distance, diameter, hull_B, hull_C

    A = EXAMPLE_POINTS
    B = hull_B(A, EXAMPLE_DIMS)
    C = hull_C(A, EXAMPLE_DIMS, r)
    mu = diameter(A)
    d = A.shape[1]
    return {
        "A": A,
        "B": B,
        "C": C,
        "mu": mu,
        "AB": boundary_hausdorff_distance(A, B),
        "BC": boundary_hausdorff_distance(B, C),
        "AC": boundary_hausdorff_distance(A, C),
        "bound": math.sqrt(d / 2) * mu + r,
    }


def _box_vertices(lo, hi) -> np.ndarray:
    import itertools

    return np.array(list(itertools.product(*zip(lo, hi))), dtype=float)


def hulls_abc(ctx: Context) -> FigureResult:
    from ..geometry.hull import boundary_hausdorff_distance, hull_B, hull_C

    tm = Timer()
    r = EXAMPLE_R
    res = FigureResult(
        name="hulls-abc",
        title="Definition 10: hulls A, B, C of the paper's 3-D example (noise on z)",
        paper_figure="Fig. 1 (fig:conv_compare)",
        scenarios=[
            {
                "name": "the paper's six points (Section IV-C)",
                "digest": None,
                "changes": {"noise dims": "z", "r_3": r},
            }
        ],
        seed=None,
        runs=None,
        iterations=None,
    )
    ex = _example_numbers(r)
    rs = np.linspace(0.0, 1.5, 16)
    B = hull_B(EXAMPLE_POINTS, EXAMPLE_DIMS)
    bc = np.array(
        [boundary_hausdorff_distance(B, hull_C(EXAMPLE_POINTS, EXAMPLE_DIMS, v)) for v in rs]
    )
    res.numbers += [
        number("μ(A)", ex["mu"]),
        number("D_H(A, B)", ex["AB"]),
        number(
            f"D_H(B, C) at r_3 = {r}",
            ex["BC"],
            r,
            "the proof of Theorem 3 states D_H(B, C) = √(Σ r_k²) (README F4)",
        ),
        number(f"D_H(A, C) at r_3 = {r}", ex["AC"]),
        number("Theorem 3's bound √(d/2)·μ(A) + r_3", ex["bound"]),
        number("D_H(A, C) <= bound", bool(ex["AC"] <= ex["bound"]), "yes", "Theorem 3"),
        number(
            "max over r of D_H(B, C)",
            float(bc.max()),
            None,
            "D_H(B, C) = min(r, inradius of A's xy-shadow)",
        ),
    ]
    res.differences.append(
        "the paper does not give r_3 for this figure; we use r_3 = 0.8, past the inradius 0.476 "
        "of A's xy-shadow, where D_H(B, C) (boundary form) stops growing with r: the proof's "
        "equality D_H(B, C) = √(Σ r_k²) is false there, Theorem 3's bound still holds (F4)"
    )
    cap = caption_lines(
        res,
        [
            f"D_H(B, C) = {fmt(ex['BC'])} at r_3 = {r} (proof: {r}); "
            f"D_H(A, C) = {fmt(ex['AC'])} <= bound {fmt(ex['bound'])}"
        ],
    )
    fig, bottom = new_figure(13.0, 3.8, cap)
    w = 0.235
    pts_all = np.vstack([ex["C"], EXAMPLE_POINTS])
    for j, (label, hulls) in enumerate(
        (
            ("A", [("A", EXAMPLE_POINTS, GREEN)]),
            ("A and B", [("A", EXAMPLE_POINTS, GREEN), ("B", ex["B"], BLUE)]),
            (
                "A, B and C",
                [("A", EXAMPLE_POINTS, GREEN), ("B", ex["B"], BLUE), ("C", ex["C"], YELLOW)],
            ),
        )
    ):
        ax = fig.add_axes((0.005 + j * w, bottom + 0.02, w, 0.9 - bottom), projection="3d")
        for nm, P, col in hulls:
            draw_hull_3d(ax, P, colour=col, alpha=0.22 if nm != "C" else 0.15)
            ax.plot([], [], color=col, lw=6, alpha=0.5, label=nm)
        ax.scatter(*EXAMPLE_POINTS.T, color="k", s=10)
        set_equal_3d(ax, pts_all)
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=7, loc="upper left")
    ax = fig.add_axes((0.76, bottom + 0.12, 0.22, 0.78 - bottom))
    ax.plot(rs, rs, "--", color=GREY, label="proof: √(Σ r_k²) = r")
    ax.plot(rs, bc, "o-", color="k", ms=3, label="D_H(B, C), exact")
    ax.axvline(r, color=YELLOW, lw=1)
    ax.set_xlabel("r_3")
    ax.set_ylabel("D_H(B, C)")
    ax.legend(fontsize=7)
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


def hulls_abd(ctx: Context) -> FigureResult:
    from ..geometry.hull import boundary_hausdorff_distance, bounding_box, diameter, hull_B

    tm = Timer()
    A = EXAMPLE_POINTS
    lo, hi = bounding_box(A)
    D = _box_vertices(lo, hi)
    B = hull_B(A, EXAMPLE_DIMS)
    mu = diameter(A)
    ad = boundary_hausdorff_distance(A, D)
    ab = boundary_hausdorff_distance(A, B)
    bound = math.sqrt(A.shape[1] / 2) * mu
    res = FigureResult(
        name="hulls-abd",
        title="Theorem 3's proof: A, B and the box D = A_1 × ... × A_d",
        paper_figure="Fig. 2 (fig:axis-para)",
        scenarios=[
            {
                "name": "the paper's six points (Section IV-C)",
                "digest": None,
                "changes": {"noise dims": "z"},
            }
        ],
        seed=None,
        runs=None,
        iterations=None,
    )
    res.numbers += [
        number("D_H(A, D)", ad),
        number("D_H(A, B)", ab),
        number("D_H(A, B) <= D_H(A, D)", bool(ab <= ad), "yes", "'Apparently' in the proof"),
        number("√(d/2)·μ(A)", bound),
        number("D_H(A, D) <= √(d/2)·μ(A)", bool(ad <= bound), "yes"),
    ]
    cap = caption_lines(
        res, [f"D_H(A, B) = {fmt(ab)}, D_H(A, D) = {fmt(ad)}, √(d/2)·μ(A) = {fmt(bound)}"]
    )
    fig, bottom = new_figure(9.0, 4.2, cap)
    for j, (label, hulls) in enumerate(
        (
            ("A and D", [("A", A, GREEN), ("D", D, GREY)]),
            ("A, B and D", [("A", A, GREEN), ("B", B, BLUE), ("D", D, GREY)]),
        )
    ):
        ax = fig.add_axes((0.01 + j * 0.5, bottom + 0.02, 0.48, 0.9 - bottom), projection="3d")
        for nm, P, col in hulls:
            draw_hull_3d(ax, P, colour=col, alpha=0.2 if nm != "D" else 0.08)
            ax.plot([], [], color=col, lw=6, alpha=0.5, label=nm)
        ax.scatter(*A.T, color="k", s=10)
        set_equal_3d(ax, D)
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=7, loc="upper left")
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


# ----------------------------------------------------------------------------- experiments
_FAIL = re.compile(r"run (\d+): .* at t=(\d+), agent (\d+)")


def _hausdorff(
    ctx: Context,
    *,
    name: str,
    preset: str,
    dims: list[int],
    cases,
    paper_var,
    paper_mu: float,
    paper_delta: float,
    paper_fig: str,
) -> FigureResult:
    from ..geometry.hull import boundary_hausdorff_distance, diameter, hull_B, hull_C, hull_contains

    tm = Timer()
    base, _ = ctx.scenario(preset)
    x0 = base.initial_states
    d = base.dimension
    k_label = ", ".join(f"x_{k + 1}" for k in dims)
    scs, recs = [], []
    for lam, ups in cases:
        sc, rec = ctx.scenario(preset, noise={"scale": lam, "decay": ups, "dims": list(dims)})
        scs.append(sc)
        recs.append(rec)
    res = FigureResult(
        name=name,
        title=f"{d}-D Hausdorff distance results (noise on {k_label} only)",
        paper_figure=paper_fig,
        scenarios=recs,
        seed=ctx.seed,
        runs=ctx.n_runs(base),
        iterations=scs[0].iterations,
    )
    res.differences.append(INITIAL_NOTE)
    C0 = hull_C(x0, dims, R0)
    B = hull_B(x0, dims)
    mu = diameter(x0)
    delta = boundary_hausdorff_distance(x0, C0)
    bound = math.sqrt(d / 2) * mu + R0 * math.sqrt(len(dims))
    res.numbers += [
        number("μ(A)", mu, paper_mu),
        number(f"δ(A, C) = D_H(A, C) at r = {R0}", delta, paper_delta),
        number("D_H(A, B)", boundary_hausdorff_distance(x0, B)),
        number(
            "D_H(B, C)",
            boundary_hausdorff_distance(B, C0),
            R0 * math.sqrt(len(dims)),
            "the proof's √(Σ r_k²) (README F4)",
        ),
        number(
            "bound √(d/2)·μ(A) + √(Σ r_k²)",
            bound,
            round(math.sqrt(d / 2) * paper_mu + R0 * math.sqrt(len(dims)), 4),
            "paper's value computed from its μ(A)",
        ),
        number("δ(A, C) <= bound", bool(delta <= bound), "yes"),
    ]
    curves = []
    for j, ((lam, ups), sc) in enumerate(zip(cases, scs)):
        s2 = lam**2 / (1 - ups**2)
        entry = {"lam": lam, "ups": ups, "sigma2": s2, "xi": None, "error": None}
        try:
            xi = ctx.xi(sc)
        except DegenerateInputError as exc:
            entry["error"] = str(exc)
            m = _FAIL.search(str(exc))
            where = f"run {m.group(1)}, t = {m.group(2)}, agent {m.group(3)}" if m else "a run"
            res.status = "partial"
            res.numbers.append(
                number(
                    f"case {j + 1}: simulation",
                    "stopped",
                    "1000 runs",
                    f"DegenerateInputError at {where}",
                )
            )
            l = np.zeros(len(dims))
            entry.update(l=l, p_th=theorem3_bound([s2] * len(dims), l, R_GRID))
            curves.append(entry)
            continue
        mean = xi.mean(axis=0)
        var = xi.var(axis=0, ddof=1)[dims]
        l = l_k(x0, dims, mean)
        p_si = membership_curve(x0, dims, xi, R_GRID)
        p_th = theorem3_bound([s2] * len(dims), l, R_GRID)
        p_var = theorem3_bound(var, l, R_GRID)
        direct = hull_contains(C0, xi)
        fast = membership_curve(x0, dims, xi, np.array([R0]))[0]
        entry.update(xi=xi, mean=mean, var=var, l=l, p_si=p_si, p_th=p_th, p_var=p_var)
        curves.append(entry)
        res.numbers += [
            number(
                f"case {j + 1} (λ = {lam}, υ = {ups}): var(ξ_{dims[0] + 1})", var[0], paper_var[j]
            ),
            number(f"case {j + 1}: Lemma 4 bound λ²/(1 − υ²)", s2, round(s2, 4)),
            number(f"case {j + 1}: l_{dims[0] + 1} (sample mean for ψx̄₀)", l[0]),
            number(
                f"case {j + 1}: P^Si{{ξ ∈ C}} at r = {R0}",
                float(direct.mean()),
                None,
                f"hull_C membership; the exact split gives {fast:.4f}",
            ),
            number(
                f"case {j + 1}: P^Th at r = {R0}",
                float(theorem3_bound([s2] * len(dims), l, [R0])[0]),
            ),
            number(
                f"case {j + 1}: P^Si >= P^Th on the whole r grid",
                bool(np.all(p_si >= p_th)),
                "yes",
                "the paper: 'in all three cases'",
            ),
        ]
        if abs(direct.mean() - fast) > 0:
            res.differences.append(
                f"case {j + 1}: hull_contains(hull_C) and the exact split disagree on "
                f"{int(round(abs(direct.mean() - fast) * len(xi)))} points (tolerance 1e-9)"
            )
    failed = [c for c in curves if c["error"]]
    if failed:
        res.differences.append(
            f"simulation not available for {len(failed)} of {len(cases)} cases: the exact "
            f"{d}-D centerpoint engine stops with DegenerateInputError (no representable "
            "centerpoint of the guaranteed depth). With noise on one dimension only, the "
            "noise-free coordinates of the normal agents agree to ~1e-11 after a few rounds, "
            "so the received sets are nearly collinear; P^Th is drawn with l_k = 0 (valid for "
            "every ψ). First error: " + failed[0]["error"][:160] + "..."
        )
    extra = [
        f"μ(A) = {fmt(mu)} (paper {paper_mu}), δ(A, C) = {fmt(delta)} (paper {paper_delta}) at "
        f"r = {R0}; bound √(d/2)μ(A)+r = {fmt(bound)}",
        "variances of ξ_"
        + str(dims[0] + 1)
        + ": ours "
        + ", ".join(fmt(c["var"][0]) if c["xi"] is not None else "—" for c in curves)
        + "; paper "
        + ", ".join(str(v) for v in paper_var),
    ]
    cap = caption_lines(res, extra)
    fig, bottom = new_figure(13.0, 4.0, cap)
    w = 0.235
    for j, c in enumerate(curves):
        rect = (0.04 + j * w, bottom + 0.1, w - 0.05, 0.8 - bottom)
        title = f"case {j + 1}: λ = {c['lam']}, υ = {c['ups']}"
        if d == 2:
            ax = fig.add_axes(rect)
            draw_hull_2d(ax, C0, colour=YELLOW, fill=True, alpha=0.35, label=f"C (r = {R0})")
            draw_hull_2d(ax, x0, colour=GREEN, label="A")
            if c["xi"] is not None:
                ax.scatter(*c["xi"].T, s=4, color=BLUE, alpha=0.35, label="ξ")
                ax.scatter(*c["mean"], s=50, color=GREEN, edgecolor="k", zorder=5, label="mean")
            ax.set_aspect("equal", adjustable="datalim")
        else:
            ax = fig.add_axes((0.0 + j * w, bottom + 0.02, w, 0.9 - bottom), projection="3d")
            draw_hull_3d(ax, C0, colour=YELLOW, alpha=0.12)
            draw_hull_3d(ax, x0, colour=GREEN, alpha=0.25)
            ax.plot([], [], color=YELLOW, lw=6, label=f"C (r = {R0})")
            ax.plot([], [], color=GREEN, lw=6, label="A")
            pts = [C0]
            if c["xi"] is not None:
                ax.scatter(*c["xi"].T, s=3, color=BLUE, alpha=0.3, label="ξ")
                pts.append(np.quantile(c["xi"], [0.01, 0.99], axis=0))
            else:
                ax.text2D(
                    0.05,
                    0.02,
                    "no simulation:\nDegenerateInputError",
                    fontsize=7,
                    color="firebrick",
                    transform=ax.transAxes,
                )
            set_equal_3d(ax, np.vstack(pts))
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=6, loc="upper right")
    ax = fig.add_axes((0.76, bottom + 0.1, 0.22, 0.8 - bottom))
    for j, c in enumerate(curves):
        col = CASE_COLOURS[j]
        if c["xi"] is not None:
            ax.plot(R_GRID, c["p_si"], "-", color=col, label=f"P^Si case {j + 1}")
            ax.plot(R_GRID, c["p_var"], ":", color=col, lw=1)
        ax.plot(
            R_GRID,
            c["p_th"],
            "--",
            color=col,
            label=f"P^Th case {j + 1}" + (" (l=0)" if c["xi"] is None else ""),
        )
    ax.axvline(R0, color=YELLOW, lw=1)
    ax.set_xscale("log")
    ax.set_xlim(1e-3, R_GRID[-1])
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(f"r_{dims[0] + 1}")
    ax.set_ylabel("P{ξ ∈ C}")
    ax.set_title("simulation (—) vs Theorem 3 (--)", fontsize=9)
    ax.legend(fontsize=6, loc="lower right")
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


def hausdorff_2d(ctx: Context) -> FigureResult:
    return _hausdorff(
        ctx,
        name="hausdorff-2d",
        preset="paper-2d-partial",
        dims=[1],
        cases=CASES_2D,
        paper_var=PAPER_VAR_2D,
        paper_mu=1.77,
        paper_delta=0.919,
        paper_fig="Fig. 5 (fig:pr)",
    )


def hausdorff_3d(ctx: Context) -> FigureResult:
    return _hausdorff(
        ctx,
        name="hausdorff-3d",
        preset="paper-3d",
        dims=[0],
        cases=CASES_3D,
        paper_var=PAPER_VAR_3D,
        paper_mu=2.75,
        paper_delta=1.255,
        paper_fig="Fig. 8 (fig:three_hausdorff)",
    )


__all__ = [
    "hausdorff_2d",
    "hausdorff_3d",
    "hulls_abc",
    "hulls_abd",
    "membership_curve",
    "theorem3_bound",
    "l_k",
]
