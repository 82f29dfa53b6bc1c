"""The held-out plot set is frozen (issue 13): any edit to it fails here."""

import hashlib
from pathlib import Path

HELDOUT = Path(__file__).parent / "heldout" / "plots.json"
FROZEN_SHA256 = "07cd93ece2d13d53c496d61280324eed0a72ad537fa3f71fd3b9efb5350ae1c3"


def test_heldout_set_is_unchanged():
    assert hashlib.sha256(HELDOUT.read_bytes()).hexdigest() == FROZEN_SHA256, (
        "tests/plot/heldout/plots.json is frozen: never edit it (write a new set instead)")
