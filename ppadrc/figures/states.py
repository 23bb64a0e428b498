"""Initial states with the normal hull, and final values with their sample mean (Section VI-A,
VI-B: Figs. ``fig:initial``, ``fig:converge_gau``, ``fig:3dinitial``, ``fig:convergence_3d``).

The paper draws the normal agents' initial states (blue), the faulty agents' states (red) and
the convex hull of the normal initial states (green); then the final values ξ of 1,000 runs
(blue) with their sample mean (green) and reports that mean. In the model the faulty agents
have no state: they send points drawn from a box, which is what is drawn in red. Our initial
states are the presets' documented choice (the paper gives none), so the hull differs from the
paper's and so does the position of the mean.
"""

from __future__ import annotations

import numpy as np

from ._common import (
    BLUE,
    GREEN,
    Context,
    FigureResult,
    Timer,
    caption_lines,
    draw_box,
    draw_hull_2d,
    draw_hull_3d,
    fmt,
    new_figure,
    number,
    save_figure,
    set_equal_3d,
)

PAPER_MEAN = {"paper-2d": [-0.160, 0.239], "paper-3d": [0.051, 0.250, -0.312]}
PAPER_FIG = {
    ("paper-2d", "initial"): "Fig. 4(a) (fig:initial)",
    ("paper-2d", "final"): "Fig. 4(b) (fig:converge_gau)",
    ("paper-3d", "initial"): "Fig. 7(a) (fig:3dinitial)",
    ("paper-3d", "final"): "Fig. 7(b) (fig:convergence_3d)",
}
INITIAL_NOTE = (
    "initial states: the paper gives none; ours are the preset's documented choice "
    "(uniform in [-1, 1]^d, see the preset's notes), so the hull and the mean's position differ"
)
FAULTY_NOTE = (
    "faulty robots: the paper draws their states in red; in the model they have no state and "
    "send points drawn uniformly from the red box to each normal robot"
)


def _box(sc):
    strat = sc.faulty.get("strategy", {})
    if strat.get("kind") == "uniform_box":
        return np.asarray(strat["low"], float), np.asarray(strat["high"], float)
    return None


def _draw_scene(ax, sc, d: int) -> None:
    x0 = sc.initial_states
    box = _box(sc)
    if d == 2:
        draw_hull_2d(ax, x0, colour=GREEN, label="conv(x̄₀) (normal hull)")
        if box is not None:
            draw_box(ax, *box, label="faulty messages (box)")
        ax.scatter(x0[:, 0], x0[:, 1], s=28, color=BLUE, label="normal x_i(0)", zorder=3)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x₁")
        ax.set_ylabel("x₂")
    else:
        draw_hull_3d(ax, x0, colour=GREEN, alpha=0.15)
        if box is not None:
            draw_box(ax, *box, label="faulty messages (box)")
        ax.scatter(*x0.T, s=22, color=BLUE, label="normal x_i(0)", depthshade=False)
        ax.set_xlabel("x₁")
        ax.set_ylabel("x₂")
        ax.set_zlabel("x₃")


def _states(ctx: Context, preset: str, which: str) -> FigureResult:
    from ..geometry.hull import diameter, distance_to_hull, hull_membership

    tm = Timer()
    sc, rec = ctx.scenario(preset)
    d = sc.dimension
    name = f"{which}-{d}d"
    simulated = which == "final"
    res = FigureResult(
        name=name,
        title=(
            f"{d}-D case: initial states and the normal hull"
            if not simulated
            else f"{d}-D case: final values ξ and their sample mean"
        ),
        paper_figure=PAPER_FIG[(preset, which)],
        scenarios=[rec],
        seed=ctx.seed if simulated else None,
        runs=ctx.n_runs(sc) if simulated else None,
        iterations=sc.iterations if simulated else None,
    )
    res.differences += [INITIAL_NOTE, FAULTY_NOTE]
    res.numbers += [
        number("normal robots n̄", sc.n_normal, sc.n_normal),
        number("faulty robots |F|", sc.n_faulty, sc.n_faulty),
        number("μ(A), diameter of the normal hull", diameter(sc.initial_states)),
    ]
    extra = [
        f"n̄ = {sc.n_normal}, |F| = {sc.n_faulty}, λ = {sc.noise_scale}, "
        f"υ = {sc.noise_decay}, γ = {sc.step_size.get('value', 'uniform')}"
    ]
    xi = mean = None
    if simulated:
        sim = ctx.simulate(sc)
        xi = sim["finals"].mean(axis=1)
        mean = xi.mean(axis=0)
        inside = hull_membership(sc.initial_states, mean).inside
        dist = distance_to_hull(sc.initial_states, mean)
        var = xi.var(axis=0, ddof=1)
        se = np.sqrt(var / xi.shape[0])
        paper = PAPER_MEAN[preset]
        res.numbers += [
            number("sample mean of ξ", mean, paper),
            number("standard error of the sample mean", se),
            number(
                "sample mean inside conv(x̄₀)",
                bool(inside),
                "yes",
                "the paper: 'the expectation falls in the convex hull'",
            ),
            number(
                "distance of the sample mean to conv(x̄₀)",
                dist,
                0.0,
                "implied by the paper's 'falls in the convex hull'",
            ),
            number("per-dimension variance of ξ", var),
            number(
                "rounding-level centerpoints (README F2)",
                int(sim["n_approx"].sum()),
                note="count over all runs, agents and rounds",
            ),
        ]
        if not inside:
            res.differences.append(
                f"our sample mean {fmt(mean)} lies OUTSIDE the normal hull (distance {fmt(dist)}, "
                f"≈ {dist / max(float(se.max()), 1e-300):.0f} standard errors): the proof of "
                "Theorem 1 takes E[H(t)v(t)] = 0, but the centerpoint weights depend on the noise "
                "(README F3)"
            )
        extra.append(
            f"sample mean ours {fmt(mean)} (inside hull: {fmt(bool(inside))}), paper {fmt(paper)}"
        )
    cap = caption_lines(res, extra)
    if d == 2:
        fig, bottom = new_figure(6.4, 5.6, cap)
        ax = fig.add_axes((0.11, bottom + 0.06, 0.85, 0.86 - bottom))
    else:
        fig, bottom = new_figure(6.4, 6.0, cap)
        ax = fig.add_axes((0.02, bottom + 0.02, 0.96, 0.93 - bottom), projection="3d")
    _draw_scene(ax, sc, d)
    if simulated:
        if d == 2:
            ax.scatter(xi[:, 0], xi[:, 1], s=5, color=BLUE, alpha=0.35, label="final values ξ")
            ax.scatter(
                *mean, s=90, color=GREEN, edgecolor="k", zorder=5, label="sample mean (ours)"
            )
            ax.scatter(
                *PAPER_MEAN[preset],
                s=90,
                marker="*",
                color="orange",
                edgecolor="k",
                zorder=5,
                label="paper's sample mean",
            )
        else:
            ax.scatter(*xi.T, s=3, color=BLUE, alpha=0.3, label="final values ξ")
            ax.scatter(
                *mean,
                s=80,
                color=GREEN,
                edgecolor="k",
                label="sample mean (ours)",
                depthshade=False,
            )
            ax.scatter(
                *PAPER_MEAN[preset],
                s=110,
                marker="*",
                color="orange",
                edgecolor="k",
                label="paper's sample mean",
                depthshade=False,
            )
    if d == 3:
        pts = [sc.initial_states]
        box = _box(sc)
        if box is not None:
            pts += [box[0][None], box[1][None]]
        if xi is not None:
            pts.append(np.quantile(xi, [0.01, 0.99], axis=0))
        set_equal_3d(ax, np.vstack(pts))
    ax.set_title(res.title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    res.files = save_figure(fig, ctx.out, name)
    res.wall_time_s = tm.elapsed()
    return res


def initial_2d(ctx: Context) -> FigureResult:
    return _states(ctx, "paper-2d", "initial")


def final_2d(ctx: Context) -> FigureResult:
    return _states(ctx, "paper-2d", "final")


def initial_3d(ctx: Context) -> FigureResult:
    return _states(ctx, "paper-3d", "initial")


def final_3d(ctx: Context) -> FigureResult:
    return _states(ctx, "paper-3d", "final")
