"""Time of the augmentation modules (sync, collision, hands) on a 2-character ~30 s shot,
and of collision on the paper shot.

    .venv/bin/python bench/augment.py            # JSON on stdout

Builds a living-room shot whose plot keeps both characters busy for about 30 s and ends
in a handshake, then rebuilds each augmentation module alone (``--only <module> --force``)
and reports its wall time, the shot's frames, and what each module recorded. Then the
same for collision on the paper's plot (the ``paper_shot`` test fixture), and ``revise``
alone on two walkers side by side, 22 cm apart, for 9 s: bodies that stay inside each
other's bounding boxes for hundreds of frames, every candidate warp re-scoring them all
(the collision module's hard case, whatever the interaction planner does to the shots).
"""
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
from pxr import Usd  # noqa: E402

from pipeline.cli import main as crafter_stage  # noqa: E402

PLOT = ("Jack walks to the bookcase. Jack sits on the sofa. Amy walks to the armchair. Amy sits on the armchair. "
        "Amy stands up. Jack stands up. Jack and Amy shake hands.")
#: The paper's §B.1 plot, as ``tests/conftest.py``'s ``PAPER_PLOT``.
PAPER_PLOT = "Jack sits on the sofa. Amy walks in from the door and they hug."
MODULES = ("sync", "collision", "hands")


def _timed_shot(folder: Path, plot: str, modules) -> tuple[Usd.Stage, dict]:
    """Build a living-room shot of ``plot`` through ``modules``, rebuild each alone; return the stage and seconds."""
    shot = folder / "shot.usda"
    assert crafter_stage(["new", str(shot), "--scene", "living_room", "--plot", plot,
                          "--cast", "Jack:male,Amy:female"]) == 0
    assert crafter_stage(["build", str(shot), "--only", "scene,orders,cast,motion,sync," + ",".join(modules)]) == 0
    seconds = {}
    for module in modules:
        began = time.perf_counter()
        assert crafter_stage(["build", str(shot), "--only", module, "--force"]) == 0
        seconds[module] = round(time.perf_counter() - began, 2)
    return Usd.Stage.Open(str(shot)), seconds


def _collisions(stage: Usd.Stage) -> list:
    records = stage.GetPrimAtPath("/Shot/Orders").GetAttribute("crafter:collisions").Get()
    return [c for c in map(json.loads, records) if c["kind"] in ("pair", "remaining")]


def _side_by_side() -> dict:
    """Time collision ``revise`` on two walkers side by side; return seconds, frames and its summary."""
    from pipeline.augment.collision import revise
    from pipeline.augment.timeline import Timeline
    from pipeline.body.model import build_body
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk
    from pipeline.motion.pose import yaw_of
    from pipeline.motion.types import Segment
    from pipeline.scene.navmesh import WalkableGrid
    from pipeline.seeding import seeded_rng

    bodies = {"A": build_body(0.0, 1), "B": build_body(1.0, 2)}
    timelines = {}
    for name, y, speed in (("A", 0.0, 1.0), ("B", 0.22, 0.95)):
        state = standing_state(bodies[name], np.array([-4.0, y]), float(yaw_of(np.array([1.0, 0.0]))))
        motion = walk(bodies[name], state, np.array([[4.0, y]]), 30.0, np.random.default_rng(0), speed_mps=speed)
        timelines[name] = Timeline(name, motion.joint_rotations.astype(np.float64),
                                   motion.root_translation.astype(np.float64),
                                   [Segment(0, "locomotion", 0, motion.frames)],
                                   [{"kind": "walk", "partner": None, "text": None}], [[0, motion.frames]], [])
    cells = np.zeros((200, 140), bool)
    cells[:, np.abs(-3.5 + 0.05 * np.arange(140)) <= 1.5] = True  # a 3 m wide hall along x
    began = time.perf_counter()
    _, report = revise(timelines, bodies, 30.0, WalkableGrid(cells, np.array([-5.0, -3.5])),
                       lambda character, order: seeded_rng(0, "collision", character, order))
    return {"seconds": round(time.perf_counter() - began, 2), "frames": max(t.frames for t in timelines.values()),
            "before": report["before"], "after": report["after"], "revisions": len(report["revisions"]),
            "remaining": len(report["remaining"])}


def main():
    with tempfile.TemporaryDirectory() as folder:
        stage, seconds = _timed_shot(Path(folder) / "busy", PLOT, MODULES)
        orders = stage.GetPrimAtPath("/Shot/Orders")
        hands = {f"{prim.GetParent().GetName()}/{prim.GetName()}": [prim.GetAttribute("crafter:handPose").Get(),
                                                                   prim.GetAttribute("crafter:handPoseSimilarity").Get()]
                 for character in orders.GetChildren() for prim in character.GetChildren()
                 if prim.GetAttribute("crafter:handPose")}
        paper, paper_seconds = _timed_shot(Path(folder) / "paper", PAPER_PLOT, ("collision",))
        print(json.dumps({"frames": int(stage.GetEndTimeCode()) + 1, "seconds": seconds,
                          "collision": _collisions(stage), "hands": hands,
                          "paper_shot": {"frames": int(paper.GetEndTimeCode()) + 1, "seconds": paper_seconds,
                                         "collision": _collisions(paper)},
                          "side_by_side_collision": _side_by_side(),
                          "load_average_1min": round(os.getloadavg()[0], 2)}, indent=2))


if __name__ == "__main__":
    main()
