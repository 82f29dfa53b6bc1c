"""Time of the augmentation modules (sync, collision, hands) on a 2-character ~30 s shot.

    .venv/bin/python bench/augment.py            # JSON on stdout

Builds a living-room shot whose plot keeps both characters busy for about 30 s and ends
in a handshake, then rebuilds each augmentation module alone (``--only <module> --force``)
and reports its wall time, the shot's frames, and what each module recorded.
"""
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pxr import Usd  # noqa: E402

from pipeline.cli import main as crafter_stage  # noqa: E402

PLOT = ("Jack walks to the bookcase. Jack sits on the sofa. Amy walks to the armchair. Amy sits on the armchair. "
        "Amy stands up. Jack stands up. Jack and Amy shake hands.")
MODULES = ("sync", "collision", "hands")


def main():
    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "shot.usda"
        assert crafter_stage(["new", str(shot), "--scene", "living_room", "--plot", PLOT,
                              "--cast", "Jack:male,Amy:female"]) == 0
        assert crafter_stage(["build", str(shot), "--only", "scene,orders,cast,motion," + ",".join(MODULES)]) == 0
        seconds = {}
        for module in MODULES:
            began = time.perf_counter()
            assert crafter_stage(["build", str(shot), "--only", module, "--force"]) == 0
            seconds[module] = round(time.perf_counter() - began, 2)
        stage = Usd.Stage.Open(str(shot))
        orders = stage.GetPrimAtPath("/Shot/Orders")
        collisions = [json.loads(line) for line in orders.GetAttribute("crafter:collisions").Get()]
        hands = {f"{prim.GetParent().GetName()}/{prim.GetName()}": [prim.GetAttribute("crafter:handPose").Get(),
                                                                   prim.GetAttribute("crafter:handPoseSimilarity").Get()]
                 for character in orders.GetChildren() for prim in character.GetChildren()
                 if prim.GetAttribute("crafter:handPose")}
        print(json.dumps({"frames": int(stage.GetEndTimeCode()) + 1, "seconds": seconds,
                          "collision": [c for c in collisions if c["kind"] in ("pair", "remaining")],
                          "hands": hands}, indent=2))


if __name__ == "__main__":
    main()
