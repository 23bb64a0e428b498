"""Hypothesis strategies for scenarios and Byzantine strategies (public through
:mod:`ppadrc.testing.strategies`)."""

from __future__ import annotations

from hypothesis import assume
from hypothesis import strategies as st

from .points import _rng

# ----------------------------------------------------------------------------------------------
# scenarios
# ----------------------------------------------------------------------------------------------


@st.composite
def fault_strategies(draw, d: int = 2):
    """A faulty-agent strategy dict (plain data), adversarial placements included."""
    from ..scenario import FAULT_KINDS

    kind = draw(st.sampled_from(FAULT_KINDS))
    rng = _rng(draw)
    far = float(draw(st.sampled_from([0.5, 3.0, 100.0])))
    if kind == "fixed":
        return {"kind": kind, "point": (rng.normal(size=d) * far).tolist()}
    if kind == "uniform_box":
        lo = rng.normal(size=d) * far
        return {"kind": kind, "low": lo.tolist(), "high": (lo + rng.uniform(0, 1, d)).tolist()}
    if kind == "equivocate":
        return {"kind": kind, "points": (rng.normal(size=(3, d)) * far).tolist()}
    if kind == "adaptive_target":
        return {"kind": kind, "target": (rng.normal(size=d) * far).tolist(), "factor": 3.0}
    if kind == "adaptive_outward":
        return {"kind": kind, "factor": float(draw(st.sampled_from([2.0, 10.0])))}
    return {"kind": "silent"}


@st.composite
def scenarios(
    draw,
    d: int = 2,
    noise: bool | None = None,
    max_normal: int = 8,
    max_faulty: int = 3,
    max_iterations: int = 40,
):
    """A valid PP-ADRC scenario (``Scenario``) within the paper's hypotheses.

    The graph is ``random_in_neighbourhoods`` (admissible sizes exist by construction) or the
    complete graph with few enough faulty agents; initial states are gaussian or grid points
    (duplicates, collinear subsets)."""
    from ..scenario import Scenario

    nb = draw(st.integers(3, max_normal))
    rng = _rng(draw)
    if draw(st.booleans()):
        x0 = rng.normal(size=(nb, d))
    else:
        x0 = rng.integers(-2, 3, size=(nb, d)).astype(float)
    graph_kind = draw(st.sampled_from(["random_in_neighbourhoods", "complete"]))

    def g(m: int) -> int:  # guarantee of the kernel's algorithm: ceil(m / (d + 1))
        return -(-m // (d + 1))

    # in d >= 3 a set of m = d + 2 points has a single-point depth region (the Radon point),
    # which floating point cannot represent: the kernel then stops with DegenerateInputError,
    # so generated sets have m >= d + 3 there (in 2-D the kernel handles m = 4 at rounding level)
    m_min = d + 3 if d >= 3 else 1
    strategy = draw(fault_strategies(d))
    silent = strategy["kind"] == "silent"  # silent faulty agents do not add to the received set
    if graph_kind == "complete":
        # m = n̄ + n_f with self; need n_f < g(m)
        ok = [
            k
            for k in range(0, max_faulty + 1)
            if k < g(nb + k) and nb + (0 if silent else k) >= m_min
        ]
        assume(ok)
        nf = draw(st.sampled_from(ok))
        graph = {"kind": "complete"}
    else:
        nf = draw(st.integers(0, max_faulty))
        # smallest normal in-degree k with nf < g(k + nf + 1), capped at n̄ - 1
        k_min = next((k for k in range(nb) if nf < g(k + nf + 1) and k + nf + 1 >= m_min), None)
        if k_min is None:
            nf = 0
            k_min = next((k for k in range(nb) if k + 1 >= m_min), None)
            assume(k_min is not None)
        graph = {
            "kind": "random_in_neighbourhoods",
            "min_normal_in": max(1, k_min),
            "faulty_links": "all",
            "require_rooted_each_round": True,
        }
    with_noise = draw(st.booleans()) if noise is None else noise
    ups = draw(st.sampled_from([0.6, 0.75, 0.9]))
    lam = float(draw(st.sampled_from([0.5, 2.0]))) if with_noise else 0.0
    gl = draw(st.sampled_from([0.5, 0.8]))
    if with_noise and gl <= 1 - ups:
        gl = 0.8
    step = (
        {"kind": "constant", "value": gl, "gamma_l": gl, "gamma_m": gl}
        if draw(st.booleans())
        else {"kind": "uniform", "gamma_l": gl, "gamma_m": 0.95}
    )
    return Scenario.from_json(
        {
            "schema": "ppadrc.scenario/v1",
            "name": "generated",
            "dimension": d,
            "initial_states": x0.tolist(),
            "faulty": {"count": nf, "strategy": strategy},
            "graph": graph,
            "noise": {"scale": lam, "decay": ups, "dims": None},
            "step_size": step,
            "iterations": draw(st.integers(1, max_iterations)),
            "runs": 10,
            "centerpoint": "exact2d" if d == 2 else "exact",
            "include_self": True,
        }
    )
