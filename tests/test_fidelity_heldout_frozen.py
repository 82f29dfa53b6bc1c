"""The held-out built probes are frozen (issue 13, session 10): any edit to them fails here, and their plots
are written in no other set of the repository."""

import hashlib
from pathlib import Path

from tests.plot.test_heldout3_frozen import shared_plots

PROBES = Path(__file__).resolve().parent / "fidelity_heldout" / "plots.json"
FROZEN_SHA256 = "23370e20e522756037ccf0424c01c962cb0c9729ad22857c59ed9b70d2f973e9"


def test_fidelity_heldout_set_is_unchanged():
    assert hashlib.sha256(PROBES.read_bytes()).hexdigest() == FROZEN_SHA256, (
        "tests/fidelity_heldout/plots.json is frozen: never edit it (write a new set instead)")


def test_fidelity_heldout_is_disjoint_from_every_other_set():
    assert not shared_plots(PROBES), f"tests/fidelity_heldout shares plots with: {shared_plots(PROBES)}"
