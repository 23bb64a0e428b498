"""Auditors: coverage of their lower confidence bounds against the exact value, and bias.

Each meta-test runs the auditor on independent seeds of a small version of the paper's
privacy set-up and counts the seeds whose LCB exceeds the exact divergence of what the auditor
sees (first H rounds for the white box, y(0) of the moved robot for the black-box ones). A bound
with confidence c misses with probability <= 1 − c; the default tests fail when the number of
misses is improbable at significance 0.001 under Binomial(seeds, 1 − c) (exact binomial tail).
The ``slow`` versions use 200 seeds and print the bias and coverage tables of the report.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from ppadrc.errors import ParameterError
from ppadrc.privacy import auditors as au
from ppadrc.privacy.exact import exact_divergence
from ppadrc.privacy.pair import ConfigPair
from ppadrc.scenario import load_scenario

CONF = 0.95
SIG = 1e-3


def _pair(T: int) -> ConfigPair:
    sc = load_scenario("paper-privacy").replace(iterations=T)
    return ConfigPair.from_scenario(sc)


def _target(pair: ConfigPair, method: str, alpha: float) -> float:
    if method == "white-box":
        return exact_divergence(pair, alpha, coupling=False).finite_T  # H = T rounds
    d = pair.delta
    return alpha * float((d**2).sum()) / (2 * pair.sc.noise_scale**2)  # y(0) of moved robots


def meta(method: str, seeds: int, runs: int, T: int, alpha: float = 2.0):
    pair = _pair(T)
    target = _target(pair, method, alpha)
    kw = {"rounds": T} if method == "white-box" else {}
    res = [
        au.audit(pair, method, alpha=alpha, runs=runs, seed=s, confidence=CONF, **kw)
        for s in range(seeds)
    ]
    est = np.array([r.estimate for r in res])
    lcb = np.array([r.lcb for r in res])
    misses = int((lcb > target).sum())
    return {
        "method": method,
        "seeds": seeds,
        "runs": runs,
        "T": T,
        "alpha": alpha,
        "target": target,
        "mean_estimate": float(est.mean()),
        "bias": float(est.mean() - target),
        "bias_se": float(est.std(ddof=1) / math.sqrt(seeds)),
        "coverage": 1 - misses / seeds,
        "misses": misses,
        "p_value": float(stats.binom.sf(misses - 1, seeds, 1 - CONF)),
    }


@pytest.mark.parametrize(
    "method, seeds, runs, T",
    [("white-box", 30, 60, 6), ("gaussian", 60, 100, 1), ("knn", 30, 100, 1)],
)
def test_coverage_binomial(method, seeds, runs, T):
    m = meta(method, seeds, runs, T)
    assert m["p_value"] > SIG, m


@pytest.mark.slow
@pytest.mark.parametrize(
    "method, runs, T", [("white-box", 200, 10), ("gaussian", 200, 1), ("knn", 200, 1)]
)
def test_coverage_200_seeds(method, runs, T):
    m = meta(method, 200, runs, T)
    print("\nCOVERAGE", m)
    assert m["coverage"] >= CONF or m["p_value"] > SIG, m


def test_white_box_unbiased_where_gaussian():
    """L is Gaussian under the coupling: mean(L) estimates KL = D_α/α·... exactly on average."""
    m = meta("white-box", 20, 80, 6)
    assert abs(m["bias"]) < 4 * m["bias_se"] + 1e-12, m


def test_hotelling_final_runs_and_reports_guarantee():
    pair = _pair(5)
    r = au.gaussian(pair, 2.0, 40, statistic="final")
    assert "exact_if_gaussian" in r.guarantee and r.to_json()["schema"] == au.SCHEMA


def test_ncx2_lcb_exact_on_synthetic_gaussians():
    """The known-σ bound on pure Gaussian data (no dynamics): coverage ≈ CONF."""
    rng = np.random.default_rng(0)
    misses = 0
    n = 400
    for _ in range(n):
        a = rng.normal(0.0, 2.0, (50, 2))
        b = rng.normal([0.3, 0.1], 2.0, (50, 2))
        _, lcb = au.gaussian_known_sigma(a, b, 2.0, 2.0, CONF)
        misses += lcb > 2.0 * 0.1 / (2 * 4.0)
    assert stats.binom.sf(misses - 1, n, 1 - CONF) > SIG
    assert stats.binom.cdf(misses, n, 1 - CONF) > SIG  # not grossly conservative either


@pytest.mark.parametrize(
    "kw, param",
    [({"alpha": 1.0}, "alpha"), ({"runs": 1}, "runs"), ({"confidence": 1.5}, "confidence")],
)
def test_bad_input(kw, param):
    args = {"alpha": 2.0, "runs": 10} | kw
    with pytest.raises(ParameterError) as ei:
        au.white_box(_pair(3), **args)
    assert ei.value.parameter == param


def test_unknown_method():
    with pytest.raises(ParameterError) as ei:
        au.audit(_pair(3), "nope")
    assert ei.value.parameter == "method"
