"""Section V-B: Lemma 6 summed vs the tight Gaussian-DP composition, conversions, dp-accounting."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from ppadrc.errors import ParameterError
from ppadrc.privacy import dp
from ppadrc.scenario import load_scenario

ELL = math.sqrt(0.05)


def _sc():
    return load_scenario("paper-privacy")


def test_gdp_curve_matches_gaussian_mechanism_definition():
    """δ(ε) of μ-GDP equals sup_S P(S) − e^ε Q(S) for N(μ, 1) vs N(0, 1) (likelihood-ratio set)."""
    for mu in (0.1, 0.7, 2.5):
        for eps in (0.0, 0.3, 2.0):
            t = eps / mu + mu / 2  # LR > e^ε  ⟺  x > t  for P = N(μ,1), Q = N(0,1)
            direct = stats.norm.sf(t - mu) - math.exp(eps) * stats.norm.sf(t)
            assert dp.gdp_delta(mu, eps) == pytest.approx(direct, abs=1e-14)
            if eps > 0:
                assert dp.gdp_epsilon(mu, dp.gdp_delta(mu, eps)) == pytest.approx(eps, rel=1e-8)


def test_mu_closed_form_and_horizon():
    sc = _sc()
    q = 0.6 / 0.75
    assert dp.gdp_mu(sc, ELL) == pytest.approx(ELL / 2 / math.sqrt(1 - q * q), rel=1e-12)
    assert dp.gdp_mu(sc, ELL, 1000) == pytest.approx(dp.gdp_mu(sc, ELL), rel=1e-12)
    assert dp.gdp_mu(sc, ELL, 1) == pytest.approx(ELL / 2)


def test_table_ordering_for_paper_parameters():
    """tight <= exact-Rényi conversion <= Theorem-4 conversion, and Lemma 6 summed is looser
    than the tight value."""
    rep = dp.dp_report(_sc(), ELL, 1e-5)
    eps = {r["method"]: r["epsilon"] for r in rep.rows}
    tight = eps["tight: Gaussian DP composition, infinite horizon"]
    assert (
        tight
        <= eps["exact Rényi (μ²/2) → DP (CKS)"]
        <= eps["Theorem 4 ρ → DP (Canonne–Kamath–Steinke)"]
        <= eps["Theorem 4 ρ → DP (classical zCDP conversion)"]
    )
    assert eps["Lemma 6, summed over T rounds (δ(h) = δ/T)"] > tight
    assert rep.to_json()["schema"] == dp.SCHEMA


def test_cgp_conversion_sound_against_tight():
    """For a single Gaussian (r = μ²/2) the converted ε is >= the tight ε."""
    for mu in (0.2, 1.0, 3.0):
        for delta in (1e-3, 1e-6, 1e-10):
            c = dp.cgp_to_dp(mu * mu / 2, delta)
            assert c["cks"] >= dp.gdp_epsilon(mu, delta) - 1e-9
            assert c["cks"] <= c["classical"] + 1e-12


@pytest.mark.parametrize("delta", [0.0, 1.0, -1e-5, float("nan")])
def test_bad_delta(delta):
    with pytest.raises(ParameterError) as ei:
        dp.dp_report(_sc(), ELL, delta)
    assert ei.value.parameter == "delta"


def test_bad_ell():
    with pytest.raises(ParameterError) as ei:
        dp.dp_report(_sc(), 0.0, 1e-5)
    assert ei.value.parameter == "ell"


@pytest.mark.crosscheck
def test_dp_accounting_pld_matches_tight():
    pytest.importorskip("dp_accounting")
    cc = dp.crosscheck_dp_accounting(_sc(), ELL, 1e-5)
    tight = dp.gdp_epsilon(dp.gdp_mu(_sc(), ELL), 1e-5)
    assert cc["pld_epsilon"] == pytest.approx(tight, abs=1e-3)
    conv = dp.cgp_to_dp(dp.gdp_mu(_sc(), ELL) ** 2 / 2, 1e-5)["cks"]
    assert cc["rdp_epsilon"] == pytest.approx(conv, abs=1e-3)


def test_plot_needs_matplotlib(tmp_path):
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="plots"):
            dp.plot_epsilon_delta(_sc(), ELL, str(tmp_path / "p.png"))
    else:
        out = dp.plot_epsilon_delta(_sc(), ELL, str(tmp_path / "p.png"), deltas=[1e-6, 1e-3])
        assert (tmp_path / "p.png").stat().st_size > 0 and out.endswith("p.png")


def test_lemma6_flags_theorem_a1_validity():
    big = _sc().replace(noise={"scale": 0.05, "decay": 0.75, "dims": None})
    assert not dp.lemma6(big, ELL, 1e-5)["theorem_A1_valid"]
    assert dp.lemma6(_sc(), ELL, 1e-5)["theorem_A1_valid"]
    assert np.isfinite(dp.lemma6(_sc(), ELL, 1e-5)["epsilon"])
