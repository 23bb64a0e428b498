"""Mahalanobis distance of the final value (Theorem 2; Figs. ``fig:madis`` and
``fig:three_mahalabinos``).

For three noise cases the final values ξ with the ellipses (2-D: χ = 2, 3, 4, 5) or the
ellipsoid (3-D: χ = 3) {x : (x − E ξ)ᵀ Σ⁻¹ (x − E ξ) = χ}, then P{D_M(ξ)² <= χ} against χ:
the simulation P^Si against Theorem 2's bound P^Th = 1 − d/χ (multivariate Chebyshev). E ξ and
Σ are unknown; we use the sample mean and the sample covariance of the same runs (plug-in;
the paper does not say what it used). Theorem 2 needs Σ non-singular: checked (smallest
eigenvalue over largest > 1e-12), otherwise the case is reported and not plotted (Lemma 3).
"""

from __future__ import annotations

import numpy as np

from ._common import (
    BLUE,
    CASE_COLOURS,
    GREEN,
    GREY,
    RED,
    Context,
    FigureResult,
    Timer,
    caption_lines,
    draw_box,
    draw_hull_2d,
    fmt,
    new_figure,
    number,
    save_figure,
    set_equal_3d,
)
from .states import INITIAL_NOTE

CASES = ((2.0, 0.75), (2.5, 0.75), (2.0, 0.65))
CHI_GRID = np.linspace(0.05, 10.0, 400)
CHI_2D = (2.0, 3.0, 4.0, 5.0)
CHI_3D = (3.0,)


def mahalanobis_sq(xi: np.ndarray, mean: np.ndarray, cov: np.ndarray) -> np.ndarray:
    """D_M² = (ξ − m)ᵀ Σ⁻¹ (ξ − m) for every row of ξ (Cholesky solve)."""
    L = np.linalg.cholesky(cov)
    z = np.linalg.solve(L, (xi - mean).T)
    return np.sum(z**2, axis=0)


def p_sim(d2: np.ndarray, chi: np.ndarray) -> np.ndarray:
    """P^Si(χ) = fraction of runs with D_M² <= χ."""
    return np.mean(d2[None, :] <= np.asarray(chi, float)[:, None], axis=1)


def p_theory(d: int, chi: np.ndarray) -> np.ndarray:
    """Theorem 2: P{D_M² <= χ} >= 1 − d/χ (clipped at 0)."""
    return np.clip(1.0 - d / np.asarray(chi, float), 0.0, 1.0)


def _ellipse(mean, cov, chi, n=200):
    t = np.linspace(0, 2 * np.pi, n)
    L = np.linalg.cholesky(cov)
    return mean[:, None] + np.sqrt(chi) * L @ np.vstack([np.cos(t), np.sin(t)])


def _ellipsoid(mean, cov, chi, n=24):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n))
    sph = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    L = np.linalg.cholesky(cov)
    e = np.einsum("ij,jkl->ikl", L, sph) * np.sqrt(chi)
    return [mean[i] + e[i] for i in range(3)]


def _mahalanobis(ctx: Context, preset: str, name: str, paper_fig: str) -> FigureResult:
    tm = Timer()
    base, _ = ctx.scenario(preset)
    d = base.dimension
    chis = CHI_2D if d == 2 else CHI_3D
    scs, recs = [], []
    for lam, ups in CASES:
        noise = dict(base.noise, scale=lam, decay=ups)
        sc, rec = ctx.scenario(preset, noise=noise)
        scs.append(sc)
        recs.append(rec)
    res = FigureResult(
        name=name,
        title=f"{d}-D Mahalanobis distance results",
        paper_figure=paper_fig,
        scenarios=recs,
        seed=ctx.seed,
        runs=ctx.n_runs(base),
        iterations=scs[0].iterations,
    )
    res.differences += [
        INITIAL_NOTE,
        "E[ξ] and the covariance Σ of ξ are unknown: D_M uses the sample mean and sample "
        "covariance of the same runs (plug-in); the paper does not say what it used",
    ]
    cases = []
    for j, ((lam, ups), sc) in enumerate(zip(CASES, scs)):
        xi = ctx.xi(sc)
        mean = xi.mean(axis=0)
        cov = np.atleast_2d(np.cov(xi, rowvar=False))
        ev = np.linalg.eigvalsh(cov)
        c = {"lam": lam, "ups": ups, "xi": xi, "mean": mean, "cov": cov}
        if not ev[0] > 1e-12 * ev[-1]:
            res.status = "partial"
            res.differences.append(
                f"case {j + 1}: the sample covariance is singular (eigenvalues {fmt(ev)}); "
                "Theorem 2 does not apply (Lemma 3), the case is not plotted"
            )
            c["d2"] = None
            cases.append(c)
            continue
        d2 = mahalanobis_sq(xi, mean, cov)
        ps, pt = p_sim(d2, CHI_GRID), p_theory(d, CHI_GRID)
        c.update(d2=d2, p_si=ps)
        cases.append(c)
        at = np.array([2.0, 3.0, 4.0, 5.0])
        res.numbers += [
            number(f"case {j + 1} (λ = {lam}, υ = {ups}): sample mean of ξ", mean),
            number(f"case {j + 1}: variances of ξ", np.diag(cov)),
            number(f"case {j + 1}: P^Si at χ = 2, 3, 4, 5", p_sim(d2, at)),
            number(f"case {j + 1}: P^Th = 1 − d/χ at χ = 2, 3, 4, 5", p_theory(d, at)),
            number(
                f"case {j + 1}: P^Si >= P^Th for all χ in (0, 10]",
                bool(np.all(ps >= pt)),
                "yes",
                "the paper: 'in all three cases'",
            ),
        ]
    extra = [
        "P^Si at χ = 3: "
        + ", ".join(
            f"case {j + 1} {fmt(float(p_sim(c['d2'], [3.0])[0]))}" if c["d2"] is not None else "—"
            for j, c in enumerate(cases)
        )
        + f"; P^Th = {fmt(float(p_theory(d, [3.0])[0]))}",
    ]
    cap = caption_lines(res, extra)
    fig, bottom = new_figure(13.0, 4.0, cap)
    w = 0.235
    for j, c in enumerate(cases):
        title = f"case {j + 1}: λ = {c['lam']}, υ = {c['ups']}"
        if d == 2:
            ax = fig.add_axes((0.04 + j * w, bottom + 0.1, w - 0.05, 0.8 - bottom))
            draw_hull_2d(ax, base.initial_states, colour=GREEN, label="A")
            strat = base.faulty.get("strategy", {})
            if strat.get("kind") == "uniform_box":
                draw_box(ax, strat["low"], strat["high"], label="faulty messages")
            ax.scatter(*c["xi"].T, s=4, color=BLUE, alpha=0.35, label="ξ")
            if c["d2"] is not None:
                for k, chi in enumerate(chis):
                    e = _ellipse(c["mean"], c["cov"], chi)
                    ax.plot(*e, color=RED, lw=1.0, label="χ = 2, 3, 4, 5" if k == 0 else None)
            ax.scatter(*c["mean"], s=40, color=GREEN, edgecolor="k", zorder=5, label="mean")
            ax.set_aspect("equal", adjustable="datalim")
        else:
            ax = fig.add_axes((0.0 + j * w, bottom + 0.02, w, 0.9 - bottom), projection="3d")
            ax.scatter(*c["xi"].T, s=3, color=BLUE, alpha=0.3, label="ξ")
            pts = [np.quantile(c["xi"], [0.005, 0.995], axis=0)]
            if c["d2"] is not None:
                X, Y, Z = _ellipsoid(c["mean"], c["cov"], 3.0)
                ax.plot_surface(X, Y, Z, color=GREY, alpha=0.25, linewidth=0)
                ax.plot([], [], color=GREY, lw=6, alpha=0.5, label="χ = 3")
                pts.append(np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1))
            set_equal_3d(ax, np.vstack(pts))
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=6, loc="upper right")
    ax = fig.add_axes((0.76, bottom + 0.1, 0.22, 0.8 - bottom))
    for j, c in enumerate(cases):
        if c["d2"] is not None:
            ax.plot(CHI_GRID, c["p_si"], "-", color=CASE_COLOURS[j], label=f"P^Si case {j + 1}")
    ax.plot(CHI_GRID, p_theory(d, CHI_GRID), "--", color="k", label="P^Th = 1 − d/χ")
    ax.set_xlabel("χ")
    ax.set_ylabel("P{D_M(ξ)² <= χ}")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize=6, loc="lower right")
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


def mahalanobis_2d(ctx: Context) -> FigureResult:
    return _mahalanobis(ctx, "paper-2d", "mahalanobis-2d", "Fig. 6 (fig:madis)")


def mahalanobis_3d(ctx: Context) -> FigureResult:
    return _mahalanobis(ctx, "paper-3d", "mahalanobis-3d", "Fig. 9 (fig:three_mahalabinos)")
