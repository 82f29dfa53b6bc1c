"""The held-out plot set v3 is frozen (issue 13, session 10): any edit to it fails here, and its plots are
written in no other set of the repository."""

import hashlib
import json
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
HELDOUT3 = TESTS / "plot" / "heldout3" / "plots.json"
FROZEN_SHA256 = "90eb7d2575de7927b76c689fc422d3dc7874976dbdd60afa8fd32f9bf09ecbfb"


def shared_plots(path: Path) -> dict[str, list[str]]:
    """Return, per other plot set under tests/ (any ``plots.json`` with a ``plots`` list), the plot
    texts it shares with the set at ``path``; only sets that share any."""
    def plots(of: Path) -> set[str]:
        return {case["plot"] for case in json.loads(of.read_text(encoding="utf-8")).get("plots", [])}

    mine = plots(path)
    shared = {}
    for other in sorted(TESTS.rglob("plots.json")):
        if other.resolve() != path.resolve():
            common = mine & plots(other)
            if common:
                shared[str(other.relative_to(TESTS))] = sorted(common)
    return shared


def test_heldout3_set_is_unchanged():
    assert hashlib.sha256(HELDOUT3.read_bytes()).hexdigest() == FROZEN_SHA256, (
        "tests/plot/heldout3/plots.json is frozen: never edit it (write a new set instead)")


def test_heldout3_is_disjoint_from_every_other_set():
    assert not shared_plots(HELDOUT3), f"tests/plot/heldout3 shares plots with: {shared_plots(HELDOUT3)}"
