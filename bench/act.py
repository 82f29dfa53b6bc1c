"""Act benchmark: every single-person action clip on a real body in the living room, its physical
figures, and the contact sheet ``stages/vocab/act_sheet.png``.

    .venv/bin/python bench/act.py            # FS, FP, HSP, frames and seconds per clip (JSON)
    .venv/bin/python bench/act.py --sheet    # also write stages/vocab/act_sheet.png

Each clip starts standing at the same spot of the living room (``SEATED`` ones once more sitting
on the sofa); the ones with a target aim at the TV (look, point, wave, tiptoe, pace, storm off), the
window (look out of the window), the coffee table (write, type) or the sofa (collapse).
"""
import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.scenarios.presets import preset_grid  # noqa: E402
from pipeline.body.kinematics import forward_kinematics  # noqa: E402
from pipeline.body.model import build_body  # noqa: E402
from pipeline.body.skinning import skin  # noqa: E402
from pipeline.metrics.physical import foot_penetration, foot_sliding, foot_thresholds, scene_penetration  # noqa: E402
from pipeline.motion.act import ACT_ACTIONS  # noqa: E402
from pipeline.motion.generators import Task, get_generator, standing_state  # noqa: E402
from pipeline.motion.sheet import clip_sheet  # noqa: E402
from pipeline.plot.orders import Order  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
#: Actions also played sitting on the sofa (upper body only).
SEATED = ("read", "phone", "drink", "type")
START_XY, START_YAW = np.array([0.6, -0.9]), 0.4
#: Scene object each action aims at in the benchmark (the rest play without a target).
TARGETS = {"look": "TV", "point": "TV", "wave": "TV", "look_window": None, "write": "CoffeeTable",
           "type": "CoffeeTable", "tiptoe": "TV_Stand", "pace": "TV_Stand", "storm_off": "Bookshelf", "collapse": "Sofa"}


def play(body, grid, action, start=None, seed=1):
    """Return the act clip of ``action`` from ``start`` (default: standing at ``START_XY``)."""
    name = TARGETS.get(action)
    target = None if name is None else grid.object(name)
    order = Order("act", None if target is None else target.label, action=action)
    start = start or standing_state(body, START_XY, START_YAW)
    return get_generator("act")(Task(order, 0, "Jack", target, 30.0), start, grid, body, np.random.default_rng(seed))


def seated_on_sofa(body, grid):
    """Return the state of sitting on the living-room sofa (a first ``sit`` order starts seated)."""
    task = Task(Order("sit", "sofa"), 0, "Jack", grid.object("Sofa"), 30.0, first=True)
    start = standing_state(body, START_XY, START_YAW)
    return get_generator("seat")(task, start, grid, body, np.random.default_rng(2)).end_state


def figures(body, grid, motion) -> dict:
    """Return FS (m²/frame²), FP (m), HSP (markers inside the scene per frame) and frames of a clip."""
    markers = skin(body, forward_kinematics(body, motion.joint_rotations, motion.root_translation), "markers")
    thresholds = foot_thresholds(body)
    return {"FS": float(f"{foot_sliding(markers, thresholds):.3g}"),
            "FP": round(foot_penetration(markers, thresholds), 5),
            "HSP": round(scene_penetration(markers, grid.sdf), 3), "frames": motion.frames}


def sheet_frames(motion, columns: int = 6) -> np.ndarray:
    """Return ``columns`` frames to draw: evenly over the clip's middle, the key frame (its check) among them."""
    frames = (np.linspace(0.12, 0.88, columns) * (motion.frames - 1)).round().astype(int)
    key = motion.checks[-1]["frame"]
    frames[np.argmin(np.abs(frames - key))] = key
    return np.sort(frames)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sheet", action="store_true", help="write stages/vocab/act_sheet.png")
    parser.add_argument("--only", default="", help="comma-separated actions (default: all)")
    parser.add_argument("--out", default=str(ROOT / "stages" / "vocab" / "act_sheet.png"))
    parser.add_argument("--dpi", type=int, default=60)
    args = parser.parse_args()
    body = build_body(0.0, 1)
    grid = preset_grid("living_room")
    names = [n for n in args.only.split(",") if n] or list(ACT_ACTIONS)
    report, rows = {}, []
    for name in names:
        started = time.perf_counter()
        motion = play(body, grid, name)
        report[name] = {**figures(body, grid, motion), "seconds": round(time.perf_counter() - started, 2)}
        print(json.dumps({name: report[name]}), file=sys.stderr, flush=True)
        rows.append((name, body, motion, sheet_frames(motion)))
    seated = seated_on_sofa(body, grid) if any(n in SEATED for n in names) else None
    for name in (n for n in names if n in SEATED):
        motion = play(body, grid, name, start=seated)
        report[f"{name} (sitting)"] = figures(body, grid, motion)
        rows.append((f"{name} (sitting)", body, motion, sheet_frames(motion)))
    if args.sheet:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        clip_sheet(rows, Path(args.out), title="act clips: front and side views (bench/act.py --sheet)",
                   dpi=args.dpi)
        report["sheet"] = args.out
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
