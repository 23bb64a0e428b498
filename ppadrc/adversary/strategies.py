"""Hypothesis strategies for the parametrized adversary families (``faulty.strategy`` data).

Built from Hypothesis primitives (lists of floats, integers, sampled choices), so failures
shrink to small readable strategies: one row, zero weights, no memory, ``transmitted``.
"""

from __future__ import annotations

from hypothesis import strategies as st


def _coef(bound: float) -> st.SearchStrategy[float]:
    """0.0 or a coefficient with 1e-3 <= |v| <= bound (no subnormal or tiny products: a
    subnormal message coordinate is a known separate finding, see tests/test_dynamics.py)."""
    mag = st.floats(1e-3, bound)
    return st.one_of(st.just(0.0), mag, mag.map(lambda v: -v))


def _vec(d: int, bound: float) -> st.SearchStrategy[list[float]]:
    return st.lists(_coef(bound), min_size=d, max_size=d)


@st.composite
def linear_strategies(
    draw, d: int = 2, max_rows: int = 4, observes: tuple[str, ...] | None = None
) -> dict:
    """A ``linear`` strategy (see :mod:`ppadrc.faults`) for dimension d with 1..max_rows rows:
    W entries in [-3, 3], c in [-3, 3], b in [-2, 2], random g in [-3, 3] (or omitted), memory
    in [-1, 1] (or omitted), each 0 or of magnitude >= 1e-3; round_shift in 0..3; min_spread
    1e-12 (omitted), 0 or in [1e-6, 1]."""
    K = draw(st.integers(1, max_rows))
    strat = {
        "kind": "linear",
        "observes": draw(st.sampled_from(observes or ("transmitted", "true_states"))),
        "deviation": draw(st.lists(st.lists(_vec(d, 3.0), min_size=d, max_size=d),
                                   min_size=K, max_size=K)),
        "direction": draw(st.lists(_vec(d, 3.0), min_size=K, max_size=K)),
        "offset": draw(st.lists(_vec(d, 2.0), min_size=K, max_size=K)),
    }  # fmt: skip
    if draw(st.booleans()):
        strat["random"] = draw(st.lists(_vec(d, 3.0), min_size=K, max_size=K))
    if draw(st.booleans()):
        strat["memory"] = draw(st.lists(_coef(1.0), min_size=K, max_size=K))
    shift = draw(st.integers(0, 3))
    if shift:
        strat["round_shift"] = shift
    spread = draw(st.one_of(st.none(), st.just(0.0), st.floats(1e-6, 1.0)))
    if spread is not None:
        strat["min_spread"] = spread
    return strat
