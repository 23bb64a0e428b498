"""Every claim's text (``ppadrc.claims``): the paper's statement, the reading, the hypotheses
and the α split, against the snapshot ``tests/data/claim_texts.json``.

The statements quote the paper's LaTeX (abridged in places, ``[...]`` where a sentence is cut;
the corrected and derived claims state their own sentence); a changed character changes what a
verdict says it checked, so it must show up here and be re-recorded on purpose:
``PPADRC_UPDATE_CLAIM_TEXTS=1 pytest tests/test_claim_texts.py`` rewrites the snapshot (then
review the diff)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from ppadrc.claims.registry import all_claims

SNAPSHOT = Path(__file__).parent / "data" / "claim_texts.json"


def claim_texts() -> dict[str, dict]:
    out = {}
    for c in all_claims().values():
        out[c.id] = {
            "number": c.number,
            "label": c.label,
            "statement": c.statement,
            "reading": c.reading,
            "hypotheses": [[h.id, h.text] for h in c.hypotheses],
            "alpha_split": dict(getattr(c, "alpha_split", {}) or {}),
            "monte_carlo": bool(c.monte_carlo),
        }
    return out


def test_claim_texts_match_the_snapshot():
    texts = claim_texts()
    if os.environ.get("PPADRC_UPDATE_CLAIM_TEXTS") == "1":
        SNAPSHOT.write_text(json.dumps(texts, indent=1, ensure_ascii=False) + "\n")
    stored = json.loads(SNAPSHOT.read_text())
    assert sorted(texts) == sorted(stored)
    for cid, t in texts.items():
        assert t == stored[cid], cid


@pytest.mark.parametrize("cid", sorted(all_claims()))
def test_alpha_split_is_a_partition(cid):
    split = claim_texts()[cid]["alpha_split"]
    if split:
        assert abs(sum(split.values()) - 1.0) < 1e-12 and all(v > 0 for v in split.values())
