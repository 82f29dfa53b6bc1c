"""Per-character and per-shot metric reports, and threshold checks (``crafter-stage check``).

Shot values add the characters' values (upstream reports A + B); ``sit_success`` and
``goal_reached`` are fractions over all characters' seat and goal checks; the skate speeds
(cm/s of feet in contact) are the worst character's.
"""

from __future__ import annotations

import itertools

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.skinning import skin
from pipeline.metrics.physical import (foot_penetration, foot_sliding, foot_thresholds, human_penetration,
                                       literal_skate_speeds, scene_penetration, skate_speeds, skate_summary)
from pipeline.motion.seat_top import over_seat_top

#: Pelvis within this of the seat surface at the end of a sit/lie clip, metres.
SEAT_TOLERANCE_M = 0.10
#: Sitting or lying, the pelvis may rest this far above its support beyond the body's own depth
#: there (hip joints to the skin of the buttocks, :func:`buttocks_depth`): the bodies' 12 mm
#: clearance of the scene's SDF and a fold of cushion or bedding, metres.
LIE_MARGIN_M = 0.025
#: Root within this of the goal at the end of a walk (upstream goal_thresh_final), metres.
GOAL_TOLERANCE_M = 0.25
#: Default limits, checked per character: (metric, "max"|"min", value). ``skate_p99_cm_s`` is
#: issue 19's gate: the 99th percentile of the horizontal speed of feet markers while they
#: support the body (``physical.skate_contact``), cm/s.
THRESHOLDS = {"FS": ("max", 1e-4), "FP": ("max", 0.005), "HSP": ("max", 0.5), "skate_p99_cm_s": ("max", 2.0),
              "sit_success": ("min", 1.0), "goal_reached": ("min", 1.0)}


def _inside_polygon(xy, polygon) -> bool:
    x, y = xy
    inside = False
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0)):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def buttocks_depth(body) -> float:
    """Return how far the buttocks' skin lies behind the hip joints in the rest pose, metres.

    The mean of the two buttocks markers' offsets from the hip joints' midpoint along the
    body's backward direction (the spine's T8 marker from the sternum's, level): a body lying
    on its back has its hip joints at least this high above what it lies on.
    """
    rest = body.marker_rest_positions.astype(np.float64)
    names = body.marker_names
    bind = body.bind_transforms
    hips = bind[[body.joint_index("LeftUpLeg"), body.joint_index("RightUpLeg")], :3, 3].mean(axis=0)
    backward = rest[names.index("T8")] - rest[names.index("STRN")]
    backward[2] = 0.0
    backward /= np.linalg.norm(backward)
    return float(np.mean([(rest[names.index(n)] - hips) @ backward for n in ("LBUM", "RBUM")]))


def seat_tolerance(check, body=None) -> float:
    """Return how far (m) the pelvis may be from ``check``'s height: ``SEAT_TOLERANCE_M``, or with a
    ``body`` given, at least its :func:`buttocks_depth` plus ``LIE_MARGIN_M``.

    Sitting as lying: the hip joints rest the buttocks' depth over the seat (0.081-0.108 m over
    the cast's bodies), so a fixed 10 cm failed most women sitting on the seat's top (corpus 120
    plot 0: depth 0.107, pelvis 0.111 over the couch, SDF top 0.007 over its seat height).
    """
    if body is None:
        return SEAT_TOLERANCE_M
    return max(SEAT_TOLERANCE_M, buttocks_depth(body) + LIE_MARGIN_M)


def seat_check(pelvis, check, body=None, scene=None) -> bool:
    """Return whether the pelvis (3,) is on the seat: over its surface and within
    :func:`seat_tolerance` of its height (10 cm, or by the body's own depth).

    With a ``scene`` (SceneGrid), over the surface means over its seat top
    (:func:`~pipeline.motion.seat_top.over_seat_top`: the cells of the polygon that hold
    geometry at or up to 12 cm under the check's height), not only inside the polygon: an
    L-shaped sofa's polygon is the convex hull of its top and spans the floor of its inner corner.
    """
    surface = np.asarray(check["surface"], dtype=np.float64)
    over = _inside_polygon(pelvis[:2], surface[:, :2])
    if over and scene is not None:
        over = over_seat_top(scene, surface, float(check["height_m"]), pelvis[:2])
    return bool(over and abs(pelvis[2] - check["height_m"]) <= seat_tolerance(check, body))


def pelvis_positions(body, world) -> np.ndarray:
    """Return the pelvis per frame, (T, 3) metres: the midpoint of the hip joints.

    This is where SMPL-X's pelvis joint sits; mixamo's ``Hips`` root is ~5 cm higher.
    """
    hips = [body.joint_index("LeftUpLeg"), body.joint_index("RightUpLeg")]
    return world[:, hips][..., :3, 3].mean(axis=1)


def character_metrics(motion, body, scene) -> dict:
    """Return FS, FP, HSP, sit and goal checks of one character's motion.

    Returns
    -------
    dict
        ``FS``, ``FP``, ``HSP``, ``skate_mean_cm_s`` and ``skate_p99_cm_s`` (horizontal speed of
        feet markers in contact, None without contact), ``skate_literal_mean_cm_s`` and
        ``skate_literal_p99_cm_s`` (the same within 2 cm of the rest sole, reported, not gated),
        ``sit_success`` and ``goal_reached``
        (fractions, None when the motion has no such check), ``seats`` and ``goals`` (per check
        details), ``frames``.
    """
    world = forward_kinematics(body, motion.joint_rotations, motion.root_translation)
    markers = skin(body, world, "markers")
    thresholds = foot_thresholds(body)
    pelvis = pelvis_positions(body, world)
    seats, goals = [], []
    for check in motion.checks:
        frame = min(int(check["frame"]), motion.frames - 1)
        if check["kind"] == "seat":
            ok = seat_check(pelvis[frame], check, body, scene)
            seats.append({"frame": frame, "prim_path": check["prim_path"], "ok": ok,
                          "pelvis_above_seat_m": round(float(pelvis[frame, 2] - check["height_m"]), 4),
                          "tolerance_m": round(seat_tolerance(check, body), 4)})
        elif check["kind"] == "goal":
            miss = float(np.linalg.norm(pelvis[frame, :2] - np.asarray(check["xy"])))
            goals.append({"frame": frame, "ok": miss <= GOAL_TOLERANCE_M, "miss_m": round(miss, 4)})
    return {
        "FS": foot_sliding(markers, thresholds),
        "FP": foot_penetration(markers, thresholds),
        "HSP": scene_penetration(markers, scene.sdf),
        **skate_summary(skate_speeds(markers, thresholds, motion.fps)),
        **skate_summary(literal_skate_speeds(markers, thresholds, motion.fps), "skate_literal"),
        "sit_success": float(np.mean([s["ok"] for s in seats])) if seats else None,
        "goal_reached": float(np.mean([g["ok"] for g in goals])) if goals else None,
        "frames": motion.frames, "seats": seats, "goals": goals,
    }


def shot_metrics(motions: dict, bodies: dict, scene) -> dict:
    """Return ``{"metrics": {FS, FP, HSP, HHP, skate_mean_cm_s, skate_p99_cm_s, sit_success,
    goal_reached}, "per_character": {...}}``.

    Parameters
    ----------
    motions : dict of str to Motion
    bodies : dict of str to BodyModel
    scene : SceneGrid
    """
    per_character = {name: character_metrics(motions[name], bodies[name], scene) for name in sorted(motions)}
    proxies = {name: skin(bodies[name], motions[name].world(bodies[name]), "proxy") for name in motions}
    hhp = 0.0
    for a, b in itertools.combinations(sorted(motions), 2):
        hhp += human_penetration(proxies[a], bodies[a].proxy_faces, proxies[b], bodies[b].proxy_faces)
    seats = [s["ok"] for m in per_character.values() for s in m["seats"]]
    goals = [g["ok"] for m in per_character.values() for g in m["goals"]]
    metrics = {key: float(sum(m[key] for m in per_character.values())) for key in ("FS", "FP", "HSP")}
    for key in ("skate_mean_cm_s", "skate_p99_cm_s", "skate_literal_mean_cm_s", "skate_literal_p99_cm_s"):
        values = [m[key] for m in per_character.values() if m[key] is not None]
        metrics[key] = max(values) if values else None
    metrics.update(HHP=float(hhp), sit_success=float(np.mean(seats)) if seats else None,
                   goal_reached=float(np.mean(goals)) if goals else None)
    return {"metrics": metrics, "per_character": per_character}


def threshold_breaches(report: dict, thresholds: dict | None = None) -> list[str]:
    """Return one line per broken threshold, checked on every character's values.

    Parameters
    ----------
    report : dict
        From :func:`shot_metrics`.
    thresholds : dict, optional
        ``{metric: ("max"|"min", value)}``; default ``THRESHOLDS``.
    """
    breaches = []
    for name, values in report["per_character"].items():
        for metric, (sense, limit) in (thresholds or THRESHOLDS).items():
            value = values.get(metric)
            if not _within(value, sense, limit):
                breaches.append(f"{name}: {metric} = {value:.6g} {'>' if sense == 'max' else '<'} {limit:g}")
    return breaches


def metrics_met(report: dict, thresholds: dict | None = None) -> dict[str, bool]:
    """Return, per metric of ``thresholds`` (default ``THRESHOLDS``), whether every character meets it."""
    return {metric: all(_within(values.get(metric), sense, limit) for values in report["per_character"].values())
            for metric, (sense, limit) in (thresholds or THRESHOLDS).items()}


def _within(value, sense: str, limit: float) -> bool:
    # A metric a motion has no samples for (no seat, no contact) breaks no limit.
    return value is None or (value <= limit if sense == "max" else value >= limit)
