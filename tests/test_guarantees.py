"""Declared guarantees of the approximate algorithms on every input class (issue 11 item 3).

``radon`` declares depth >= g(n, d) with probability >= 1 - DELTA (over its own randomness, for
every input). For each (d, input class) of ``ppadrc.testing.points.input_classes`` (degenerate
and near-degenerate classes included) a fixed seeded set of instances is run with many seeds, and
the number of returned points below g is tested against the claim with an exact one-sided
binomial test: H0 "failure probability <= DELTA" is rejected (the test fails, a finding) when
P[Binomial(N, DELTA) >= failures] < ALPHA / K, Bonferroni over the K (d, class) cells, so the
whole file falsely refutes with probability <= ALPHA. Under H0 the pooled failure count over
instances is stochastically at most Binomial(N, DELTA), so pooling keeps the test valid.
A DegenerateInputError is the declared outcome on classes where the guarantee cannot be placed
(degenerate up to rounding, multi-scale input): it counts as no returned point, and the rate is
checked against the declaration (only the declared classes may raise).

``tverberg`` declares a deterministic guarantee: every returned point on every instance must
reach g (any shortfall refutes), or DegenerateInputError.

Run counts scale with the Hypothesis profile (``conftest.scaled``): 120 runs per cell under
``fast``, about 17x under ``thorough``.
"""

import numpy as np
import pytest
from scipy.stats import binomtest

from conftest import scaled
from ppadrc.errors import DegenerateInputError
from ppadrc.geometry import centerpoint
from ppadrc.geometry.radon import DELTA, is_multiscale
from ppadrc.testing.points import input_classes

ALPHA = 0.01  # family-wise error rate of this file
SIZES = [(2, 60), (2, 600), (3, 40)]  # (d, n) of the instances (radon's g: 7, 66, 2)
INSTANCES = 3
CELLS = [(d, n, k) for d, n in SIZES for k in input_classes(n, d, np.random.default_rng(0))]
K = len(CELLS)
# classes on which raising is declared: degenerate up to rounding (radon docstring), multi-scale
MAY_RAISE = {"collinear_up_to_rounding", "coplanar_up_to_rounding", "mixed_magnitude"}


def _instances(d: int, n: int, kind: str) -> list[np.ndarray]:
    return [
        input_classes(n, d, np.random.default_rng(7000 + 10 * d + n + i))[kind]
        for i in range(INSTANCES)
    ]


# the exact depth of multi-scale 3-D input is slow (~1 s per point): that cell runs with --runslow
RADON_CELLS = [
    pytest.param(d, n, k, marks=pytest.mark.slow) if (d, k) == (3, "mixed_magnitude") else (d, n, k)
    for d, n, k in CELLS
]


@pytest.mark.parametrize(("d", "n", "kind"), RADON_CELLS)
def test_radon_probability_holds_per_class(d, n, kind):
    runs = scaled(120) // INSTANCES + 1
    fails = returned = raised = 0
    for i, pts in enumerate(_instances(d, n, kind)):
        for s in range(runs):
            try:
                res = centerpoint(pts, "radon", rng=1_000_003 * i + s)
            except DegenerateInputError:
                raised += 1
                continue
            returned += 1
            fails += res.depth < res.guarantee
            assert res.depth >= 1  # deterministic part of the declaration
    if raised:
        assert kind in MAY_RAISE, f"radon raised on {raised} runs of the undeclared class {kind}"
        if kind == "mixed_magnitude":
            assert all(is_multiscale(p) for p in _instances(d, n, kind))
    if returned == 0:
        return  # the declared outcome on this class is DegenerateInputError, always
    p = binomtest(fails, returned, DELTA, alternative="greater").pvalue
    assert p >= ALPHA / K, (
        f"radon on {kind} (d={d}, n={n}): {fails}/{returned} runs below g; one-sided exact "
        f"binomial p = {p:.3g} < alpha/K = {ALPHA / K:.3g}"
    )


@pytest.mark.parametrize(("d", "n", "kind"), CELLS)
def test_tverberg_deterministic_guarantee_per_class(d, n, kind):
    for pts in _instances(d, n, kind):
        try:
            res = centerpoint(pts, "tverberg")
        except DegenerateInputError:
            continue  # declared: no float point with a verified proof of depth g
        assert res.depth >= res.guarantee, f"tverberg on {kind} (d={d}, n={n}): {res.depth} < g"
