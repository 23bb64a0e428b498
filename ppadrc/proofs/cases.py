"""Cases of the step checks (plain JSON) and their Hypothesis strategies.

Scenario cases (``kind = "scenario"``) carry a scenario (``ppadrc.scenario/v1``), the seeds and
the run counts: the per-transcript steps use ``transcripts`` runs CONFIRM_BASE + k of
``confirm_seed``; the Monte Carlo steps explore on runs EXPLORE_BASE + k of ``seed`` and confirm
on runs CONFIRM_BASE + k of ``confirm_seed`` (independent streams). Generated scenarios come from
:func:`ppadrc.testing.strategies.scenarios` within the paper's hypotheses (no self loops,
λ > 0, γ_l > 1 − υ).
"""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st

from ..scenario import load_scenario

#: run counts per profile: ``tiny`` (proofs_numeric), ``default`` (``ppadrc proofs``),
#: ``full`` (``ppadrc proofs --full``: the paper's 1,000 runs where it reports them)
RUNS = {
    "tiny": {"explore": 30, "confirm": 80, "transcripts": 1, "T": 8},
    "default": {"explore": 60, "confirm": 200, "transcripts": 2, "T": 30},
    "full": {"explore": 200, "confirm": 1000, "transcripts": 4, "T": 60},
}


def scenario_case(
    scenario: dict[str, Any],
    *,
    seed: int = 0,
    confirm_seed: int = 1,
    runs_explore: int = 60,
    runs_confirm: int = 200,
    transcripts: int = 2,
) -> dict[str, Any]:
    return {
        "kind": "scenario",
        "scenario": scenario,
        "seed": int(seed),
        "confirm_seed": int(confirm_seed),
        "runs_explore": int(runs_explore),
        "runs_confirm": int(runs_confirm),
        "transcripts": int(transcripts),
    }


def preset_case(
    name: str, profile: str = "default", *, iterations: int | None = None, **changes: Any
) -> dict[str, Any]:
    """A preset (``paper-2d`` ...) with ``iterations`` (default: the profile's T) and
    scenario-field ``changes`` (e.g. ``noise={...}``) as a scenario case."""
    p = RUNS[profile]
    sc = load_scenario(name)
    data = sc.to_json()
    data["iterations"] = int(iterations if iterations is not None else p["T"])
    for k, v in changes.items():
        data[k] = v
    return scenario_case(
        data,
        runs_explore=p["explore"],
        runs_confirm=p["confirm"],
        transcripts=p["transcripts"],
    )


def scenario_cases(
    profile: str = "tiny",
    *,
    d: int | None = None,
    max_iterations: int | None = None,
    min_iterations: int = 1,
    partial_noise: bool | None = None,
    max_normal: int = 6,
    max_faulty: int = 2,
    deterministic: bool = False,
):
    """Scenario cases from :func:`ppadrc.testing.strategies.scenarios` (paper's reading, with
    noise). ``deterministic``: the noise is the only randomness (fixed graphs, deterministic
    faulty strategies, constant step size γ_i(t) = γ_l) — the setting in which the proofs treat
    M(t) as given. ``min_iterations``: the least horizon T drawn (a limit checked between T/2
    and T needs T >= 2)."""
    from ..testing.strategies import scenarios

    p = RUNS[profile]
    T = max_iterations if max_iterations is not None else p["T"]
    dims = st.just(d) if d is not None else st.sampled_from([2, 2, 2, 3])
    extra: dict[str, Any] = {}
    if deterministic:
        extra = {
            "graph_kinds": ("complete", "explicit"),
            "fault_kinds": ("fixed", "equivocate", "adaptive_target", "adaptive_outward"),
        }

    def build(dd):
        return scenarios(
            d=dd,
            noise=True,
            include_self=False,
            max_iterations=max(T, min_iterations),
            min_iterations=min_iterations,
            max_normal=max(max_normal, 7) if dd >= 3 else max_normal,
            max_faulty=max_faulty,
            partial_noise=partial_noise,
            **extra,
        )

    def fix(data):
        if deterministic:
            gl = data["step_size"]["gamma_l"]
            data["step_size"] = {"kind": "constant", "value": gl, "gamma_l": gl, "gamma_m": gl}
        return data

    return st.builds(
        lambda sc, s1, s2: scenario_case(
            fix(sc.to_json()),
            seed=s1,
            confirm_seed=s2,
            runs_explore=p["explore"],
            runs_confirm=p["confirm"],
            transcripts=p["transcripts"],
        ),
        dims.flatmap(build),
        st.integers(0, 2**16),
        st.integers(2**16, 2**17),
    )
