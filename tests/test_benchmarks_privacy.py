"""Benchmarks of the privacy layer (disabled in the default run by --benchmark-disable; there
each executes once as a test). Measure with
``pytest tests/test_benchmarks_privacy.py --benchmark-enable``."""

from __future__ import annotations

from ppadrc.dynamics import build_run_inputs
from ppadrc.privacy.exact import exact_divergence
from ppadrc.privacy.pair import ConfigPair
from ppadrc.scenario import load_scenario


def test_bench_exact_divergence_paper_privacy(benchmark):
    """Exact D_2 for paper-privacy after set-up (pair and γ schedule built, coupling checked
    once outside the timed call)."""
    pair = ConfigPair.from_scenario(load_scenario("paper-privacy"))
    gamma = build_run_inputs(pair.sc, 0, 0).gamma
    res = benchmark(exact_divergence, pair, 2.0, gamma=gamma, coupling=False)
    assert res.verdict == "consistent"


def test_bench_theorem4_verdict_paper_setup(benchmark):
    """The whole Theorem 4 verdict for Section VI-C: load, coupling check on 2 runs of 1,000
    iterations, exact value, loosening steps."""

    def verdict():
        pair = ConfigPair.from_scenario(load_scenario("paper-privacy"))
        return exact_divergence(pair, 2.0, coupling_runs=2)

    res = benchmark.pedantic(verdict, rounds=3, iterations=1)
    assert res.verdict == "consistent" and res.coupling["verified"]
