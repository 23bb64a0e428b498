"""Shared helpers of proofs_numeric/: pins of failing steps and example counts.

``pinned(name)`` = ``@example(case=<stored case>)`` + a strict xfail naming the stored report
``counterexamples/steps/<name>.json`` (as ``properties/_pins.py``): the suite stays green while
the step fails, and turns red if it ever passes. ``examples(f)`` is a fraction of the active
Hypothesis profile's example count (the root conftest's rule: tests never fix a count).
"""

from __future__ import annotations

import pytest
from hypothesis import example, settings

from ppadrc.proofs.assertions import stored_case, stored_path


def pinned(name: str):
    path = stored_path(name)

    def deco(fn):
        fn = example(case=stored_case(name))(fn)
        return pytest.mark.xfail(
            strict=True,
            reason=f"fails: counterexamples/steps/{path.name} (a finding about the paper)",
        )(fn)

    return deco


def pin_mark(name: str):
    """The strict xfail of :func:`pinned` alone (for parametrized, non-Hypothesis tests)."""
    return pytest.mark.xfail(
        strict=True, reason=f"fails: counterexamples/steps/{stored_path(name).name}"
    )


def examples(fraction: float) -> int:
    """``fraction`` of the active profile's max_examples (at least 1)."""
    return max(1, int(settings().max_examples * fraction))
