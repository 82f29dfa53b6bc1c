"""Foot skate in cm/s (issue 19 §6): real capture, the presets and the demo shot, before and
after the feet layer, with each sliding frame step put down to the order and generator that made it.

    .venv/bin/python bench/skate.py             # everything; exit 1 when a goal is missed
    .venv/bin/python bench/skate.py --mocap     # only the capture reference
    .venv/bin/python bench/skate.py --json out.json

Skate: the horizontal speed of feet markers while they support the body
(``pipeline.metrics.physical.foot_support``), mean and 99th percentile per character; beside it
"literal p99", the issue's words (every marker within 2 cm of the rest sole), not gated.
Reference: the DeepMimic walks and turns of the pybullet wheel put on our two bodies
(``pipeline.motion.mocap_body``), and the same clips with the standing foot slid 1 cm a frame
(goal: caught, its median above the gate). Capture does not meet the gate itself (capture jitter
of 1-2 mm a frame, heels slipping after they strike, one-frame jumps in the clips): its table is
the yardstick, not a goal.
Ours: each preset's plot (bench/scenarios/plots.py) animated per body, as bench/naturalness.py
does, measured as generated ("before") and after ``pipeline.augment.feet.plant_feet``
("after"), beside the gait figures both ways; and the demo plot built through every module,
measured with the feet layer muted (and hands above it, which re-authors whole arrays) and not. Goals: after the feet layer, skate p99 <= 2 cm/s
on every character; the gait figures stay within bench/naturalness.py's targets; FP <= 0.005.
"""
import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.naturalness import _pooled, legs_of, mocap_reference  # noqa: E402
from bench.scenarios.goals import finish  # noqa: E402
from bench.scenarios.plots import orders_for  # noqa: E402
from bench.scenarios.presets import preset_grid, rng_factory  # noqa: E402
from pipeline.augment.feet import plant_feet  # noqa: E402
from pipeline.body.markers import FOOT_MARKER_INDICES  # noqa: E402
from pipeline.body.model import build_body  # noqa: E402
from pipeline.metrics.gait import gait_figures, knee_flexion, walking_runs  # noqa: E402
from pipeline.metrics.physical import (foot_penetration, foot_support, foot_thresholds, literal_skate_speeds,  # noqa: E402
                                       skate_contact)
from pipeline.motion.types import Motion  # noqa: E402

PRESETS = ("living_room", "bedroom", "cafe")
CLIPS = ("humanoid3d_walk.txt", "walker/0walk_forward.txt", "walker/turn_left0.txt", "walker/turn_left1.txt",
         "walker/turn_right0.txt", "walker/turn_right1.txt")
DEMO_PLOT = "Jack sits on the sofa. Amy walks in from the door and they hug."
GATE_CM_S = 2.0
#: bench/naturalness.py's gait targets (issue 14).
GAIT_TARGETS = {"knee_p2_deg": ("max", 8.0), "knee_p98_deg": ("range", (60.0, 80.0)), "pelvis_range_cm": ("max", 4.5),
                "knee_rms_deg": ("max", 10.0)}


def figures(speeds) -> dict:
    """Return mean, median, p90, p99 (cm/s) and the share above the gate of contact speeds (n,)."""
    speeds = np.asarray(speeds, dtype=np.float64)
    if not len(speeds):
        return {"samples": 0}
    return {"samples": int(len(speeds)), "mean": round(float(speeds.mean()), 3),
            "median": round(float(np.median(speeds)), 3), "p90": round(float(np.percentile(speeds, 90)), 3),
            "p99": round(float(np.percentile(speeds, 99)), 3),
            "over_gate": round(float(np.mean(speeds > GATE_CM_S)), 4)}


def attribution(markers, thresholds, fps, segments, kinds) -> dict:
    """Return, per ``<order index>:<kind>/<generator>``, the contact samples and those above the gate.

    Parameters
    ----------
    markers : (T, 67, 3) float
    thresholds : (6,) float
    fps : float
    segments : list of Segment
        Frame ranges ``[start, end)`` of each generator clip.
    kinds : list of str
        Order kinds by order index.
    """
    speed, contact = skate_contact(markers, thresholds, fps)
    rows = {}
    for segment in segments:
        steps = slice(segment.start, min(segment.end, len(speed)))
        part, held = speed[steps], contact[steps]
        key = f"{segment.order_index}:{kinds[segment.order_index]}/{segment.generator}"
        row = rows.setdefault(key, {"samples": 0, "over_gate": 0, "frames_over": []})
        row["samples"] += int(held.sum())
        row["over_gate"] += int((held & (part > GATE_CM_S)).sum())
        row["frames_over"] += [int(segment.start + t) for t in np.flatnonzero((held & (part > GATE_CM_S)).any(axis=1))]
    return rows


def _literal_p99(markers, thresholds, fps) -> float:
    """Return the p99 (cm/s) of the issue's literal contact (within 2 cm of the rest sole)."""
    return figures(literal_skate_speeds(markers, thresholds, fps)).get("p99", 0.0)


def mocap_table(bodies) -> dict:
    """Return the capture reference per body and clip, and the same with the standing foot slid 1 cm a frame."""
    from pipeline.motion.mocap import WALK_CLIPS, load_clip
    from pipeline.motion.mocap_body import mocap_on_body

    rows = {}
    for name, body in bodies.items():
        thresholds = foot_thresholds(body)
        for clip_name in CLIPS:
            motion, _ = mocap_on_body(load_clip(clip_name, loops=4 if clip_name in WALK_CLIPS else 1), body)
            markers = motion.markers(body)
            speed, contact = skate_contact(markers, thresholds, motion.fps)
            slid = markers.copy()
            standing = foot_support(markers, thresholds).any(axis=1)
            slid[:, list(FOOT_MARKER_INDICES), 0] += (np.cumsum(standing) * 0.01 * standing)[:, None]
            slid_speed, slid_contact = skate_contact(slid, thresholds, motion.fps)
            rows[f"{name} {clip_name}"] = {"contact_share": round(float(contact.mean()), 3), **figures(speed[contact]),
                                          "literal_p99": _literal_p99(markers, thresholds, motion.fps),
                                          "slid_median": figures(slid_speed[slid_contact])["median"]}
    return rows


def _gait(body, motion, reference) -> dict:
    hips, knees, ankles, pelvis = legs_of(body, motion.world(body))
    runs = [gait_figures(pelvis[a:b], hips[a:b], knees[a:b], ankles[a:b], motion.fps, reference)
            for a, b in walking_runs(pelvis, motion.fps)]
    flexion = np.concatenate([knee_flexion(hips[a:b], knees[a:b], ankles[a:b]).ravel()
                              for a, b in walking_runs(pelvis, motion.fps)])
    return {k: (None if v is None else round(v, 2)) for k, v in _pooled(runs, flexion).items()}


def gait_met(pooled) -> bool:
    """Return whether pooled gait figures meet bench/naturalness.py's targets (None figures pass)."""
    for key, (sense, limit) in GAIT_TARGETS.items():
        value = pooled.get(key)
        if value is None:
            continue
        if sense == "max" and value > limit or sense == "range" and not limit[0] <= value <= limit[1]:
            return False
    return True


def preset_rows(bodies, reference) -> dict:
    """Return per preset and body: skate before/after the feet layer, attribution, gait and FP both ways."""
    from pipeline.motion.module import animate_cast

    rows = {}
    for preset in PRESETS:
        grid = preset_grid(preset)
        orders = orders_for(grid, preset)
        kinds = [order.kind for order, _ in orders]
        for name, body in bodies.items():
            motion, _ = animate_cast({name: orders}, {name: body}, grid, 30.0, rng_factory)[name]
            rotations, report = plant_feet(body, motion.joint_rotations, motion.root_translation)
            after = Motion(fps=motion.fps, root_translation=motion.root_translation, joint_rotations=rotations,
                           segments=motion.segments)
            thresholds = foot_thresholds(body)
            row = {"feet": report}
            for label, version in (("before", motion), ("after", after)):
                markers = version.markers(body)
                speed, contact = skate_contact(markers, thresholds, version.fps)
                row[label] = {**figures(speed[contact]), "FP": round(foot_penetration(markers, thresholds), 6),
                              "literal_p99": _literal_p99(markers, thresholds, version.fps),
                              "gait": _gait(body, version, reference),
                              "by_order": attribution(markers, thresholds, version.fps, version.segments, kinds)}
            rows[f"{preset} {name}"] = row
    return rows


def demo_rows() -> dict:
    """Return the demo plot built through every module, measured with the feet layer muted and not."""
    from pxr import Usd

    from pipeline.augment.timeline import read_timelines
    from pipeline.graph import build
    from pipeline.modules import registry
    from pipeline.shot import Shot, ShotParams, create_shot
    from pipeline.usdio.skel import read_bodies

    rows = {}
    with tempfile.TemporaryDirectory() as folder:
        path = create_shot(Path(folder) / "shot.usda", ShotParams(
            plot=DEMO_PLOT, cast={"Jack": "male", "Amy": "female"}, scene_preset="living_room"))
        build(Shot(path), registry())
        for label, muted in (("before", True), ("after", False)):
            stage = Usd.Stage.Open(str(path))
            if muted:  # hands re-authors the whole arrays over feet: mute both (hands moves fingers only)
                for layer in ("feet.usda", "hands.usda"):
                    stage.MuteLayer(str((Path(folder) / "shot.layers" / layer).resolve()))
            bodies = read_bodies(stage)
            for name, timeline in read_timelines(stage).items():
                body = bodies[name]
                motion = Motion(fps=30.0, root_translation=timeline.root, joint_rotations=timeline.rotations)
                markers = motion.markers(body)
                thresholds = foot_thresholds(body)
                speed, contact = skate_contact(markers, thresholds, 30.0)
                kinds = [order["kind"] for order in timeline.orders]
                rows.setdefault(f"demo {name}", {})[label] = {
                    **figures(speed[contact]), "FP": round(foot_penetration(markers, thresholds), 6),
                    "literal_p99": _literal_p99(markers, thresholds, 30.0),
                    "by_order": attribution(markers, thresholds, 30.0, timeline.segments, kinds)}
    return rows


def _line(label, row) -> str:
    return (f"{label:<40} {row.get('samples', 0):6d} {row.get('mean', 0):7.2f} {row.get('median', 0):7.2f} "
            f"{row.get('p90', 0):7.2f} {row.get('p99', 0):7.2f} {row.get('over_gate', 0):7.3f} "
            f"{row['literal_p99']:11.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mocap", action="store_true", help="only the capture reference")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    bodies = {"Jack": build_body(0.0, 1), "Amy": build_body(1.0, 2)}
    header = (f"{'':<40} {'n':>6} {'mean':>7} {'median':>7} {'p90':>7} {'p99':>7} {'>2cm/s':>7} "
              f"{'literal p99':>11}")
    result = {"mocap": mocap_table(bodies)}
    print("capture on our bodies (cm/s)\n" + header)
    for label, row in result["mocap"].items():
        print(_line(label, row) + f"   slid 1 cm/frame: median {row['slid_median']:.1f}")
    goals = {f"slid {label}": row["slid_median"] > GATE_CM_S for label, row in result["mocap"].items()}
    if not args.mocap:
        _, reference = mocap_reference()
        result["presets"] = preset_rows(bodies, reference)
        result["demo"] = demo_rows()
        print("\nours, before -> after the feet layer (cm/s)\n" + header)
        for label, row in {**result["presets"], **result["demo"]}.items():
            for side in ("before", "after"):
                print(_line(f"{label} {side}", row[side]) + f"   FP {row[side]['FP']:.5f}")
                worst = sorted(row[side]["by_order"].items(), key=lambda kv: -kv[1]["over_gate"])[:3]
                print(" " * 8 + "; ".join(f"{k}: {v['over_gate']}/{v['samples']}" for k, v in worst if v["over_gate"]))
            if "gait" in row["after"]:
                print(" " * 8 + f"gait before {row['before']['gait']}\n" + " " * 8 + f"gait after  {row['after']['gait']}")
                goals[f"{label} gait"] = gait_met(row["after"]["gait"])
            goals[f"{label} skate_p99"] = row["after"].get("p99", 0.0) <= GATE_CM_S
            goals[f"{label} FP"] = row["after"]["FP"] <= 0.005
    if args.json:
        args.json.write_text(json.dumps(result, indent=1))
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
