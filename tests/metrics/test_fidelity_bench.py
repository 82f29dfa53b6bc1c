"""bench/fidelity.py's choices on a built shot, without building: which order a check is asked of."""

import json
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from bench import fidelity as bench  # noqa: E402


def row(kind, **keys):
    base = {"kind": kind, "target": None, "partner": None, "role": None, "action": None, "after": [], "together": []}
    base.update(keys)
    return base


def waves_back():
    """Felipe waves at Greta, then Greta waves back at him: each has a receiver side and an actor side."""
    return SimpleNamespace(orders={"characters": {
        "Felipe": [row("interact", partner="Greta", role="actor", action="wave"),
                   row("interact", partner="Greta", role="receiver", action="wave")],
        "Greta": [row("interact", partner="Felipe", role="receiver", action="wave"),
                  row("interact", partner="Felipe", role="actor", action="wave")]}})


def test_a_one_way_reply_is_asked_of_the_replier_side():
    shot = waves_back()
    assert bench._interact_index(shot, "Greta", "Felipe", "wave", one_way=True) == 1
    assert bench._interact_index(shot, "Felipe", "Greta", "wave", one_way=True) == 0
    assert bench._interact_index(shot, "Greta", "Felipe", "wave", one_way=False) == 0


def test_walk_checks_fall_back_to_the_walk_when_the_pace_is_wrong():
    document = {"characters": {"Ravi": [row("start", target="door"), row("walk", target="counter", pace=None)]}}
    assert bench._order_index({"who": "Ravi", "goes": "counter", "pace": "fast"}, document, "walk", "counter") == 1
    assert bench._order_index({"who": "Ravi", "goes": "window"}, document, "walk", "window") is None


def test_the_gates_are_v3_and_v2_and_their_built_plots_exist():
    from pipeline.plot.fidelity import load_checks

    assert bench.GATES == ("heldout3", "heldout2") and set(bench.SETS) == {"heldout3", "heldout2", "heldout", "dev",
                                                                          "dev_stranger_s11", "fresh_s11"}
    for name, ids in bench.BUILT_IDS.items():
        known = {case["id"] for case in load_checks(bench.SETS[name])}
        assert set(ids) <= known, f"{name}: BUILT_IDS not in the set: {sorted(set(ids) - known)}"


def test_the_held_out_probes_load_and_their_failures_are_never_printed(capsys):
    """Session 10: ``--set stage_heldout`` builds tests/fidelity_heldout like the staging probes; like the
    gates', its failures stay hidden even with ``--misses`` (only totals per type are printed)."""
    plots = bench.load_stage_checks(bench.STAGE_HELDOUT_SET)
    assert len(plots) >= 16 and {case["scene"] for case in plots} >= {"living_room", "bedroom", "cafe"}
    part = {"shots": 1, "built": 1, "passed": 0, "total": 1, "rate": 0.0, "seconds": 1.0,
            "by_type": {"reaches": {"passed": 0, "total": 1, "rate": 0.0}}, "failures": ["p1 reaches: far apart"]}
    bench.print_built({name: dict(part) for name in (bench.STAGE_HELDOUT, *bench.GATES, bench.STAGE)}, True)
    printed = capsys.readouterr().out
    assert printed.count("FAIL p1") == 1 and bench.LABELS[bench.STAGE_HELDOUT] in printed


def test_the_stage_probes_load_and_a_malformed_stage_check_names_its_plot(tmp_path):
    plots = bench.load_stage_checks()
    assert len(plots) >= 15 and {case["scene"] for case in plots} >= {"living_room", "bedroom", "cafe"}
    assert bench._type({"who": "Jack", "reaches": "Amy"}) == "reaches"
    assert bench._type({"who": "Amy", "does": "nod", "at": "Jack"}) == "act"
    bad = tmp_path / "plots.json"
    for check in ({"who": "Jack", "reaches": "Amy", "on": "sofa"}, {"who": "Amy", "goes": "sofa", "visible": True},
                  {"who": "Amy", "does": "hug", "with": "Jack", "at": "Jack"},
                  {"who": "Amy", "goes": "sofa", "seated": True}):
        bad.write_text(json.dumps({"format": bench.STAGE_FORMAT, "plots": [
            {"id": "x1", "scene": "living_room", "cast": {}, "plot": "...", "checks": [check]}]}))
        with pytest.raises(ValueError, match="plot x1"):
            bench.load_stage_checks(bad)


def test_a_stand_after_another_order_is_timed_on_the_stage(monkeypatch):
    """'Mara walks in and stops by the desk. Hugo gets up and hugs her.': the stand is asked whether it
    starts after her walk ends (s91 on main fc6c8fd: he got up at frame 36, her walk ended at 202, and
    the stand check was scored on the posture alone)."""
    from pipeline.metrics import fidelity as stage
    from pipeline.metrics.fidelity import Finding

    orders = {"characters": {
        "Hugo": [row("start", target="bed", startFrame=0, endFrame=35),
                 row("stand", target="bed", startFrame=36, endFrame=161)],
        "Mara": [row("start", target="door", startFrame=0, endFrame=14),
                 row("walk", target="desk", startFrame=15, endFrame=202)]}}
    shot = SimpleNamespace(orders=orders, bodies={"Hugo": None, "Mara": None},
                           order=lambda name, index: orders["characters"][name][index])
    monkeypatch.setattr(stage, "in_pose", lambda *args, **keys: Finding(True, None, "stands"))
    monkeypatch.setattr(stage, "largest_step", lambda *args, **keys: Finding(True, None, "smooth"))
    case = {"checks": [{"who": "Hugo", "does": "stand", "after": {"who": "Mara", "goes": "desk"}}]}
    found = dict(bench.stage_findings(case, shot))
    assert "after" in found and not found["after"].passed
    orders["characters"]["Hugo"][1].update(startFrame=203, endFrame=320)
    assert dict(bench.stage_findings(case, shot))["after"].passed
