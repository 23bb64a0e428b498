"""Pinned counterexamples: @example(stored case) + strict xfail naming the report."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import example

from ppadrc.testing.assertions import stored_case

ROOT = Path(__file__).resolve().parents[1] / "counterexamples"


def pinned(name: str):
    """Decorator pair for a refuted claim (stored report ``counterexamples/<name>.json``)."""
    path = ROOT / f"{name}.json"

    def deco(fn):
        fn = example(case=stored_case(name))(fn)
        return pytest.mark.xfail(
            strict=True, reason=f"refuted: {path.relative_to(ROOT.parent)} (see README findings)"
        )(fn)

    return deco
