"""Time of the augmentation modules (sync, collision, hands) on a 2-character ~30 s shot,
and of collision on the paper shot.

    .venv/bin/python bench/augment.py            # JSON on stdout

Builds a living-room shot whose plot keeps both characters busy for about 30 s and ends
in a handshake, then rebuilds each augmentation module alone (``--only <module> --force``)
and reports its wall time, the shot's frames, and what each module recorded. Then the
same for collision on the paper's plot (the ``paper_shot`` test fixture), where the two
bodies stay close for long stretches: the collision module's hard case.
"""
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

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
                          "load_average_1min": round(os.getloadavg()[0], 2)}, indent=2))


if __name__ == "__main__":
    main()
