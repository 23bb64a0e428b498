"""The small 2-D case of the adversary-search demo (``benchmarks/attack_demo.py``, the
acceptance test in ``tests/test_adversary.py``).

n̄ = 7 normal agents at the first seven initial states of the ``paper-2d`` preset, one faulty
agent, the complete graph, T = 20, λ = 1, υ = 0.75, constant γ = 0.8, the paper's reading
(no self in the centerpoint set), exact2d centerpoints.
"""

from __future__ import annotations

from ..scenario import Scenario, load_scenario


def demo_scenario(iterations: int = 20, noise_scale: float = 1.0) -> Scenario:
    """The demo scenario (module docstring); its faulty agent is ``silent`` until tuned."""
    x0 = load_scenario("paper-2d").initial_states[:7]
    return Scenario.from_json(
        {
            "schema": "ppadrc.scenario/v1",
            "name": "attack-demo-2d",
            "description": "n̄ = 7 (paper-2d's first seven states), 1 faulty, complete graph, "
            f"T = {iterations}, λ = {noise_scale}, υ = 0.75, γ = 0.8",
            "dimension": 2,
            "initial_states": x0.tolist(),
            "faulty": {"count": 1, "strategy": {"kind": "silent"}},
            "graph": {"kind": "complete"},
            "noise": {"scale": noise_scale, "decay": 0.75, "dims": None},
            "step_size": {"kind": "constant", "value": 0.8, "gamma_l": 0.8, "gamma_m": 0.8},
            "iterations": iterations,
            "runs": 1000,
        }
    )
