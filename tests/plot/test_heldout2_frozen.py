"""The held-out plot set v2 is frozen (issue 13, session 3): any edit to it fails here."""

import hashlib
import json
from pathlib import Path

HERE = Path(__file__).parent
HELDOUT2 = HERE / "heldout2" / "plots.json"
FROZEN_SHA256 = "77d3e9977ff99cbe42c51ccd774065e972f115a8cb097bca5d1a4a882ce3db54"


def test_heldout2_set_is_unchanged():
    assert hashlib.sha256(HELDOUT2.read_bytes()).hexdigest() == FROZEN_SHA256, (
        "tests/plot/heldout2/plots.json is frozen: never edit it (write a new set instead)")


def test_heldout2_is_disjoint_from_the_other_sets():
    def plots(path: Path) -> set[str]:
        return {case["plot"] for case in json.loads(path.read_text(encoding="utf-8"))["plots"]}

    mine = plots(HELDOUT2)
    for other in ("heldout", "dev"):
        shared = mine & plots(HERE / other / "plots.json")
        assert not shared, f"tests/plot/heldout2 shares plots with tests/plot/{other}: {sorted(shared)}"
