"""The unseen stranger batch fresh_s11 is frozen (issue 13, session 11): any edit to it fails here, its plots
are written in no other set of the repository, and bench/fidelity.py never prints its misses."""

import hashlib
import sys
from pathlib import Path

from tests.plot.test_heldout3_frozen import shared_plots

ROOT = Path(__file__).resolve().parents[2]
FRESH = ROOT / "tests" / "plot" / "fresh_s11" / "plots.json"
FROZEN_SHA256 = "9fb810ef7308256f200a642773bceee767b3f99ddc3686e2b860be1c1ccd60f4"

sys.path.insert(0, str(ROOT))
from bench import fidelity as bench  # noqa: E402


def test_fresh_s11_set_is_unchanged():
    assert hashlib.sha256(FRESH.read_bytes()).hexdigest() == FROZEN_SHA256, (
        "tests/plot/fresh_s11/plots.json is frozen: never edit it (write a new set instead)")


def test_fresh_s11_is_disjoint_from_every_other_set():
    assert not shared_plots(FRESH), f"tests/plot/fresh_s11 shares plots with: {shared_plots(FRESH)}"


def fake_score(cases: list[dict]) -> dict:
    """Return a set's numbers with every check of its first plot missed (no parser run)."""
    first = cases[0]
    misses = [{"id": first["id"], "plot": first["plot"], "check": check, "orders": None, "problem": None}
              for check in first["checks"]]
    part = {"passed": 0, "total": len(misses), "rate": 0.0}
    return {**part, "by_type": {"act": part}, "plots": len(cases), "valid": len(cases), "valid_rate": 1.0,
            "ms_median": 1.0, "ms_max": 1.0, "load_average": 0.0, "cpus": 1, "misses": misses}


def test_fresh_s11_misses_are_never_printed_but_a_dev_sets_are(monkeypatch, capsys):
    """Totals only for the unseen batch, even with --misses or --json; batch A's misses are listed."""
    monkeypatch.setattr(bench, "score_set", fake_score)
    first_id = bench.load_checks(FRESH)[0]["id"]
    for extra in ([], ["--json"]):
        bench.main(["--set", "fresh_s11", "--no-built", "--misses", *extra])
        printed = capsys.readouterr().out
        assert "fresh s11" in printed or '"fresh_s11"' in printed
        assert "MISS" not in printed and first_id not in printed and '"misses"' not in printed
    bench.main(["--set", "dev_stranger_s11", "--no-built", "--misses"])
    assert "MISS dev_stranger_s11" in capsys.readouterr().out
