"""Motion generation speed, and the committed contact sheets.

    .venv/bin/python bench/motion.py            # timings (JSON on stdout)
    .venv/bin/python bench/motion.py --sheets   # also write stages/<preset>/motion_sheet.png

Reports frames of animation generated per wall second per character for locomotion and
for seat (sit down + hold + stand up), the time to animate a 2-character ~30 s shot
(metrics excluded, files included), and the full `crafter-stage build` of a 2-character
shot through every module (scene bake to camera), module by module.
"""
import argparse
import json
from dataclasses import replace
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pipeline.augment.feet import plant_feet  # noqa: E402
from pipeline.body.model import build_body  # noqa: E402
from bench.scenarios.goals import finish  # noqa: E402
from pipeline.metrics.report import metrics_met, shot_metrics  # noqa: E402
from pipeline.motion.generators import Task, chain, initial_state  # noqa: E402
from pipeline.motion.module import animate_cast, build_motion  # noqa: E402
from pipeline.motion.sheet import contact_sheet  # noqa: E402
from pipeline.plot.orders import Order  # noqa: E402
from bench.scenarios.presets import preset_grid, rng_factory  # noqa: E402
from bench.scenarios.plots import orders_for  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _rate(body, grid, orders, repeats=3):
    best = np.inf
    for _ in range(repeats):
        start = initial_state(body, grid, rng_factory("Bench", -1), "Bench")
        tasks = [Task(order, i, "Bench", target, 30.0, first=False) for i, (order, target) in enumerate(orders)]
        began = time.perf_counter()
        motion, _ = chain(tasks, body, grid, rng_factory, 30.0, start)
        best = min(best, time.perf_counter() - began)
    return motion.frames / best, motion.frames


FULL_SHOT_PLOT = ("Jack walks to the window, then sits on the sofa. Amy walks to the bookshelf. "
                  "She sits on the armchair, then gets up and walks to the door.")


def full_build() -> dict:
    """Return the seconds of a fresh full build of a 2-character shot, per module and in all."""
    from pipeline.graph import build
    from pipeline.modules import registry
    from pipeline.shot import Shot, ShotParams, create_shot

    with tempfile.TemporaryDirectory() as folder:
        path = create_shot(Path(folder) / "shot.usda", ShotParams(
            plot=FULL_SHOT_PLOT, cast={"Jack": "male", "Amy": "female"}, scene_preset="living_room"))
        began = time.perf_counter()
        reports = build(Shot(path), registry())
        total = time.perf_counter() - began
        frames = Shot(path).layer.endTimeCode + 1
    return {"seconds_of_animation": round(frames / 30.0, 1), "wall_s": round(total, 2),
            "modules_s": {r.module: round(r.seconds, 2) for r in reports}}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sheets", action="store_true")
    args = parser.parse_args()
    body, other = build_body(0.0, 1), build_body(1.0, 2)
    grid = preset_grid("living_room")
    walks = [(Order("walk", None), None) for _ in range(6)]
    seats = [(Order("sit", "sofa"), grid.object("Sofa")), (Order("stand"), None)] * 3
    loco_rate, loco_frames = _rate(body, grid, walks)
    seat_rate, seat_frames = _rate(body, grid, seats)
    shot = {"Jack": [(Order("walk", None), None), (Order("sit", "sofa"), grid.object("Sofa")), (Order("stand"), None),
                     (Order("walk", None), None), (Order("walk", None), None), (Order("walk", "tv_stand"), grid.object("TV_Stand"))],
            "Amy": [(Order("walk", "armchair"), grid.object("Armchair")), (Order("sit", "armchair"), grid.object("Armchair")),
                    (Order("stand"), None), (Order("walk", None), None), (Order("walk", "sofa"), grid.object("Sofa")),
                    (Order("sit", "sofa"), grid.object("Sofa"))]}
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        built = build_motion(shot, {"Jack": body, "Amy": other}, grid, 30.0, rng_factory, Path(folder))
        shot_seconds = time.perf_counter() - began
    result = {"locomotion_frames_per_s": round(loco_rate), "locomotion_frames": loco_frames,
              "seat_frames_per_s": round(seat_rate), "seat_frames": seat_frames,
              "two_character_shot": {"seconds_of_animation": round((built.end_frame + 1) / 30.0, 1),
                                     "wall_s": round(shot_seconds, 2), "clip_files": len(built.assets)},
              "full_build_two_characters": full_build()}
    result["presets"], goals = {}, {}
    for preset in ("living_room", "bedroom", "cafe"):
        grid = preset_grid(preset)
        motions = {name: motion for name, (motion, _) in
                   animate_cast({"Jack": orders_for(grid, preset)}, {"Jack": body}, grid, 30.0, rng_factory).items()}
        rotations, _ = plant_feet(body, motions["Jack"].joint_rotations, motions["Jack"].root_translation)
        motions["Jack"] = replace(motions["Jack"], joint_rotations=rotations)  # the feet layer, as a build has it
        report = shot_metrics(motions, {"Jack": body}, grid)
        result["presets"][preset] = report["metrics"]
        # The check's thresholds (skate p99 <= 2 cm/s among them) are the goals here.
        for metric, met in metrics_met(report).items():
            goals[f"{preset}_{metric}"] = met
        if args.sheets:
            contact_sheet(motions, {"Jack": body}, grid, ROOT / "stages" / preset / "motion_sheet.png", columns=10,
                          title=f"{preset}: walk / sit / lie / stand")
    print(json.dumps(result, indent=2))
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
