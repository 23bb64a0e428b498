"""Privacy: the ρ surface over (λ, υ) (Remark after Theorem 4, Fig. ``fig:cgp``) and the
Section VI-C experiment (Figs. ``fig:initial_states_compare``, ``fig:final_states_compare``,
and the Rényi divergence estimate against the bound).

* ``rho-surface``: ρ = nυ²/(2λ²[υ² − (1 − γ_l)²]) (Theorem 4) over λ ∈ [0.5, 4] and
  υ ∈ (1 − γ_l, 1), with n and γ_l of ``paper-privacy`` (the paper does not say which it used);
  checked against :meth:`Scenario.rho` on a few points and for monotonicity on the grid.
* ``privacy``: the two configurations x̄₀ and x̄₀′ (``paper-privacy`` and its
  ``notes.other_initial_states``), the final values of the two groups (group 2 on seed S + 1,
  independent of group 1) with their sample means, and D_α against α: Theorem 4's bound
  αρ·dist², the paper's printed 0.9374α, the exact D_α of the real-arithmetic mechanism where
  the proof's coupling is verified (:func:`ppadrc.privacy.exact_divergence`) and the white-box
  estimate with its 95 % lower confidence bound (:func:`ppadrc.privacy.auditors.white_box`, R
  runs, the paper's "collect all the data transmitted ... to fit the distribution"). Without
  :mod:`ppadrc.privacy` only the bound is drawn and the estimate is reported missing.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import PPADRCError
from ._common import (
    BLUE,
    GREEN,
    RED,
    Context,
    FigureResult,
    Timer,
    caption_lines,
    fmt,
    new_figure,
    number,
    save_figure,
)
from .states import INITIAL_NOTE

PAPER_BOUND_COEF = 0.9374
PAPER_ESTIMATE_ALPHA2 = 1.2863
PAPER_DIST = 0.2236
ALPHAS = np.linspace(1.01, 4.0, 120)


def rho_formula(n: int, lam, ups, gamma_l: float) -> np.ndarray:
    """Theorem 4's ρ (inf where υ² <= (1 − γ_l)²)."""
    lam, ups = np.asarray(lam, float), np.asarray(ups, float)
    den = ups**2 - (1.0 - gamma_l) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0, n * ups**2 / (2 * lam**2 * den), np.inf)


def rho_surface(ctx: Context) -> FigureResult:
    tm = Timer()
    sc, rec = ctx.scenario("paper-privacy")
    n, gl = sc.n_agents, sc.gamma_l
    lam = np.linspace(0.5, 4.0, 50)
    ups = np.linspace(1.0 - gl + 0.03, 0.99, 50)
    L, U = np.meshgrid(lam, ups)
    rho = rho_formula(n, L, U, gl)
    # the formula here is the one the library uses (Scenario.rho) -- checked on a few points
    checks = []
    for a, b in ((0.5, ups[0]), (2.0, 0.75), (4.0, 0.99)):
        s2 = sc.replace(noise=dict(sc.noise, scale=float(a), decay=float(b)))
        checks.append(abs(s2.rho() - float(rho_formula(n, a, b, gl))) <= 1e-12 * s2.rho())
    dec_lam = bool(np.all(np.diff(rho, axis=1) < 0))
    dec_ups = bool(np.all(np.diff(rho, axis=0) < 0))
    res = FigureResult(
        name="rho-surface",
        title="Influence of λ and υ on ρ (Theorem 4)",
        paper_figure="Fig. 3 (fig:cgp)",
        scenarios=[rec],
        seed=None,
        runs=None,
        iterations=None,
    )
    res.numbers += [
        number("ρ at λ = 2, υ = 0.75 (paper-privacy: n = 6, γ_l = 0.4)", sc.rho()),
        number("ρ decreases as λ increases (on the grid)", dec_lam, "yes"),
        number("ρ decreases as υ increases (on the grid)", dec_ups, "yes"),
        number("formula agrees with Scenario.rho()", all(checks)),
    ]
    res.differences.append(
        f"the paper does not state n and γ_l for this figure; we use paper-privacy's n = {n}, "
        f"γ_l = {gl} (υ must exceed 1 − γ_l = {1 - gl:g}); z is log10 ρ because ρ → ∞ as "
        "υ → 1 − γ_l"
    )
    cap = caption_lines(
        res,
        [f"ρ = nυ²/(2λ²[υ² − (1 − γ_l)²]), n = {n}, γ_l = {gl}; ρ(2, 0.75) = {fmt(sc.rho(), 4)}"],
    )
    fig, bottom = new_figure(6.6, 5.4, cap)
    ax = fig.add_axes((0.02, bottom + 0.02, 0.9, 0.93 - bottom), projection="3d")
    ax.plot_surface(L, U, np.log10(rho), cmap="viridis", linewidth=0, alpha=0.9)
    ax.scatter(
        [2.0],
        [0.75],
        [math.log10(sc.rho())],
        color=RED,
        s=30,
        depthshade=False,
        label="paper-privacy (λ = 2, υ = 0.75)",
    )
    ax.set_xlabel("λ")
    ax.set_ylabel("υ")
    ax.set_zlabel("log10 ρ")
    ax.view_init(elev=28, azim=40)
    ax.legend(fontsize=7)
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


def _pair(sc):
    """(ConfigPair or None, x0, x0′): ppadrc.privacy when importable, else the preset's notes."""
    try:
        from ..privacy import ConfigPair
    except ImportError:
        xp = np.asarray(sc.notes["other_initial_states"], dtype=float)
        return None, sc.initial_states, xp
    pair = ConfigPair.from_scenario(sc)
    return pair, pair.x0, pair.x0_prime


def privacy(ctx: Context) -> FigureResult:
    tm = Timer()
    sc, rec = ctx.scenario("paper-privacy")
    pair, x0, xp = _pair(sc)
    sc2 = sc.replace(initial_states=xp.tolist())
    R = ctx.n_runs(sc)
    res = FigureResult(
        name="privacy",
        title="Privacy experiment: two initial configurations, their final values, D_α",
        paper_figure="Fig. 10 (fig:initial_states_compare, fig:final_states_compare), Section VI-C",
        scenarios=[
            rec,
            {
                "name": sc.name + " (x̄₀′)",
                "digest": sc2.digest(),
                "changes": {"initial_states": "notes.other_initial_states", "seed": ctx.seed + 1},
            },
        ],
        seed=ctx.seed,
        runs=R,
        iterations=sc.iterations,
    )
    res.differences.append(INITIAL_NOTE)
    dist = float(np.max(np.linalg.norm(xp - x0, axis=1)))
    rho = sc.rho()
    coef = rho * dist**2
    n, lam, ups, gl = sc.n_agents, sc.noise_scale, sc.noise_decay, sc.gamma_l
    paper_reading = n * ups**2 / (2 * lam**2 * (ups - (1 - gl)) ** 2) * dist**2
    xi1 = ctx.xi(sc)
    xi2 = ctx.xi(sc2, seed=ctx.seed + 1)
    m1, m2 = xi1.mean(axis=0), xi2.mean(axis=0)
    res.numbers += [
        number("dist(x̄₀, x̄₀′)", dist, PAPER_DIST),
        number("ρ (Theorem 4)", rho, None, f"n = {n}, λ = {lam}, υ = {ups}, γ_l = {gl}"),
        number(
            "bound coefficient ρ·dist² (D_α <= coefficient × α)",
            coef,
            PAPER_BOUND_COEF,
            "the paper prints 0.9374α",
        ),
        number(
            "the paper's coefficient recomputed with (υ − (1 − γ_l))² for υ² − (1 − γ_l)²",
            paper_reading,
            PAPER_BOUND_COEF,
            "reproduces the paper's number",
        ),
        number("bound at α = 2", 2 * coef, round(2 * PAPER_BOUND_COEF, 4)),
        number("sample mean of group 1 (x̄₀)", m1),
        number("sample mean of group 2 (x̄₀′)", m2),
    ]
    exact = est = None
    if pair is not None:
        from ..privacy import exact_divergence
        from ..privacy.auditors import white_box

        try:
            exact = exact_divergence(pair, 2.0, seed=ctx.seed, coupling=True, coupling_runs=1)
        except PPADRCError as exc:
            res.differences.append(f"exact divergence not available: {exc}")
        try:
            est = white_box(pair, 2.0, runs=R, seed=ctx.seed, confidence=0.95)
        except PPADRCError as exc:
            res.differences.append(f"white-box estimate not available: {exc}")
    if exact is not None:
        ej = exact.to_json()
        res.numbers.append(
            number(
                "exact D_2 (coupling verified; real arithmetic)", ej["estimate"], None, ej["reason"]
            )
        )
    if est is not None:
        side = "above" if PAPER_ESTIMATE_ALPHA2 > 2 * coef else "below"
        res.numbers += [
            number(
                f"estimate of D_2 (white-box, {R} runs)",
                est.estimate,
                PAPER_ESTIMATE_ALPHA2,
                f"the paper's estimate is {side} our bound 2ρ·dist² = {2 * coef:.4f}",
            ),
            number("95 % lower confidence bound of D_2", est.lcb),
            number(
                "estimate <= bound at α = 2",
                bool(est.estimate <= 2 * coef),
                "yes",
                "the paper: 1.2863 < 1.8748",
            ),
        ]
    else:
        res.status = "partial"
        res.numbers.append(
            number(
                "estimate of D_2",
                None,
                PAPER_ESTIMATE_ALPHA2,
                "missing: ppadrc.privacy is not available",
            )
        )
    res.differences.append(
        f"the bound: Theorem 4's ρ gives ρ·dist² = {coef:.4f}, not the paper's 0.9374; the "
        f"paper's number is reproduced ({paper_reading:.4f}) with (υ − (1 − γ_l))² in place "
        "of υ² − (1 − γ_l)²"
    )
    extra = [
        f"bound αρ·dist² = {coef:.4f}α (paper 0.9374α); D_2: "
        + (f"exact {exact.to_json()['estimate']:.4f}, " if exact is not None else "")
        + (
            f"estimate {est.estimate:.4f} (LCB {est.lcb:.4f})"
            if est is not None
            else "estimate missing"
        )
        + f"; paper {PAPER_ESTIMATE_ALPHA2}"
    ]
    cap = caption_lines(res, extra)
    fig, bottom = new_figure(13.0, 4.2, cap)
    ax = fig.add_axes((0.05, bottom + 0.1, 0.26, 0.8 - bottom))
    ax.scatter(*x0.T, s=40, color=BLUE, marker="o", label="x̄₀ (group 1)")
    ax.scatter(*xp.T, s=50, color=RED, marker="x", label="x̄₀′ (group 2)")
    for a, b in zip(x0, xp):
        if np.any(a != b):
            ax.annotate("", xy=b, xytext=a, arrowprops={"arrowstyle": "->", "color": "k"})
    box = sc.faulty["strategy"]
    from ._common import draw_box

    draw_box(ax, box["low"], box["high"], label="faulty messages")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"initial states, dist = {dist:.4f}", fontsize=9)
    ax.legend(fontsize=7)
    ax = fig.add_axes((0.37, bottom + 0.1, 0.26, 0.8 - bottom))
    ax.scatter(*xi1.T, s=8, facecolor="none", edgecolor=BLUE, alpha=0.5, label="group 1 ξ")
    ax.scatter(*xi2.T, s=8, color=BLUE, marker="x", alpha=0.5, label="group 2 ξ")
    ax.scatter(*m1, s=70, color=GREEN, edgecolor="k", marker="o", zorder=5, label="mean 1")
    ax.scatter(*m2, s=80, color=GREEN, edgecolor="k", marker="^", zorder=5, label="mean 2")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("final values", fontsize=9)
    ax.legend(fontsize=7)
    ax = fig.add_axes((0.7, bottom + 0.1, 0.28, 0.8 - bottom))
    ax.plot(ALPHAS, coef * ALPHAS, "-", color="k", label=f"Theorem 4: αρ·dist² = {coef:.4f}α")
    ax.plot(ALPHAS, PAPER_BOUND_COEF * ALPHAS, "--", color=GREY_PAPER, label="paper: 0.9374α")
    per = exact.to_json()["divergence_over_alpha"] if exact is not None else math.nan
    if math.isfinite(per):
        ax.plot(ALPHAS, per * ALPHAS, "-", color=GREEN, label="exact D_α (ours)")
    if est is not None:
        ax.errorbar(
            [2.0],
            [est.estimate],
            yerr=[[max(est.estimate - est.lcb, 0.0)], [0.0]],
            fmt="o",
            color=BLUE,
            capsize=3,
            label="estimate (ours), 95 % LCB",
        )
    ax.scatter(
        [2.0],
        [PAPER_ESTIMATE_ALPHA2],
        marker="*",
        s=120,
        color="orange",
        edgecolor="k",
        zorder=5,
        label="paper's estimate at α = 2",
    )
    ax.set_xlabel("α")
    ax.set_ylabel("D_α(y_x̄₀ ‖ y_x̄₀′)")
    ax.set_yscale("log")
    ax.legend(fontsize=6, loc="lower right")
    res.files = save_figure(fig, ctx.out, res.name)
    res.wall_time_s = tm.elapsed()
    return res


GREY_PAPER = "#999999"
