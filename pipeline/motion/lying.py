"""Lying on a bed or sofa, and getting up from it: a supine pose fitted to the surface.

The lying pose is not a rigid plank: the upper back flexes and the neck bends so the
shoulders and head rest on a pillow, the pelvis tilts and the hips flex so the legs lie on
the mattress. Each candidate pose is lowered as a whole until its first marker would touch
the scene (the SDF, pillows and duvet included); the pose whose back and head markers end
nearest the surface wins; on a sofa shorter than the body the legs bend (knees up with the feet
on the cushion, or over an arm) in the same search. Lying down: from sitting on the long edge,
lean towards the pillow end, swing the legs up while turning a quarter turn, lie back, the
trunk propped on one elbow on the way down. Getting up is its own
motion, not that played backwards: sit up first with the legs still on the mattress, then
pivot on the buttocks swinging the legs off the edge to the floor.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import quat_to_matrix, slerp, smoothstep
from pipeline.body.skinning import skin
from pipeline.motion.locomotion import wrap
from pipeline.motion.pose import SIDES, X_AXIS, facing_of, rig_for, yaw_of
from pipeline.motion.types import Motion, State

LIE_DOWN_S = 2.4
#: Sitting up on the mattress, then swinging the legs off its edge, seconds.
GET_UP_S = 2.2
#: Markers keep at least this far out of the scene (SDF), metres: the 5 cm SDF's zero lies within
#: about 1 cm of a bed's mesh (its outermost layer; tests/scene_grids/test_surface_accuracy.py).
LIE_CLEARANCE_M = 0.012
#: The fit's candidates, searched in turn (each stage keeps the best of the one before): where
#: along the bed (``shift``, metres towards the head: heels on the mattress, not on a footboard
#: or over its end); then, radians, pelvis tilt (+ raises the trunk) with neck flexion (head up
#: onto a pillow), upper-back flexion (chest onto it) with lumbar flexion, the tilt again with hip
#: flexion (+ raises the legs), and the place again for the pose found.
TILTS = ("tilt", (-0.05, 0.0, 0.08, 0.16, 0.24))
SHIFTS = ("shift", (-0.06, -0.03, 0.0, 0.04, 0.08, 0.12))
FIT_STAGES = ((SHIFTS,),
              (TILTS, ("neck", (0.0, 0.2, 0.4, 0.6, 0.8))),
              (("upper", (-0.2, -0.1, 0.0, 0.1, 0.2, 0.3)), ("lumbar", (-0.1, 0.0, 0.1))),
              (TILTS, ("hip", (0.0, 0.06, 0.12))),
              (SHIFTS,))
#: Lying on a seat shorter than the body between its ends (most sofas between their arms): knees
#: bent with the feet on the cushion, or the head on one arm and the lower legs over the other.
#: Stages as ``FIT_STAGES``, with hip and knee flexion (radians; hip is the thighs' rise over the
#: trunk, knee from straight) searched with where along it (towards the head: onto the arm), then
#: the trunk propped up on the arm (tilt) with the head bent onto it, the back, and both again.
SHORT_SHIFTS = ("shift", (-0.1, 0.0, 0.1, 0.2, 0.3, 0.4))
SHORT_LEGS = (("hip", (0.1, 0.5, 0.9, 1.3)), ("knee", (0.0, 0.7, 1.4, 2.1)))
SHORT_FIT_STAGES = ((SHORT_SHIFTS, *SHORT_LEGS),
                    (("tilt", (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)), ("neck", (0.0, 0.3, 0.6, 0.9))),
                    (("upper", (-0.1, 0.0, 0.1, 0.2, 0.3)), ("lumbar", (-0.1, 0.0, 0.1))),
                    (SHORT_SHIFTS, ("hip", (-0.15, 0.0, 0.15)), ("knee", (-0.35, 0.0, 0.35))))
#: Short-span stages start this far above the surface top (bent knees and hanging shins reach
#: higher and lower than a flat body), metres.
SHORT_START_M = 0.55
#: Leg markers, one of which on each side rests on something in a short-span fit (heels or toes on
#: the cushion, knees or calves on an arm).
LEG_RESTING = ("HEE", "TOE", "MT5", "ANK", "TIB", "KNE", "KNI")
#: Weight of the buttocks' gap in the fit (the pelvis must rest on the surface, not only the back).
BUTTOCKS_WEIGHT = 3.0
#: How far the body may be lowered onto the surface from its start height, metres; sphere-tracing steps.
DROP_RANGE_M = 0.6
TRACE_STEPS = 14
#: Markers whose distance to the surface the fit minimises: back, buttocks, back of the head, heels.
RESTING = ("T8", "LBAK", "RBAK", "LBSH", "RBSH", "LBUM", "RBUM", "LBWT", "RBWT", "LBHD", "RBHD", "LHEE", "RHEE")
#: A resting marker's gap counts in the fit up to this, metres: heels over a bed's end (a tall body
#: on a short bed) or a head beside a thin pillow do not outweigh the back resting.
GAP_CAP_M = 0.12
#: Frames on each side over which a transition's lift out of the scene is spread.
LIFT_SPREAD = 3
#: The head's slow turn lying on the pillow, radians (sitting: 0.12).
LYING_HEAD_RAD = 0.03
#: Feet leaving or reaching the floor move straight up or down this far, metres, over this share of
#: lying down (and the last ``FEET_OFF_U`` of getting up), so that no foot slides on the floor.
FEET_LIFT_M = 0.04
FEET_OFF_U = 0.12
#: Lying down, the legs come up onto the mattress by this share of it, thighs this far above the
#: horizontal (radians, in the world) and knees flexed this far (radians), before stretching out.
LEGS_UP_U = 0.5
LEGS_UP_RAD = 0.35
KNEES_UP_RAD = 0.7
#: Lying down, the arm on the pillow side props the reclining trunk on its elbow: its weight rises
#: over the first two and falls over the last two of these shares of the lie-down.
PROP_U = (0.3, 0.5, 0.75, 0.95)
#: The propping elbow goes this far out from the shoulder and this far towards the head, metres; the
#: elbow and wrist joints stay this high over the surface (the forearm's half-thickness and more).
PROP_OUT_M = 0.05
PROP_BACK_M = 0.05
PROP_LIFT_M = 0.09
#: A propping arm whose markers would reach this far into the scene (m) gives way entirely.
PROP_GIVE_M = 0.02
#: Long-sitting on the mattress while getting up: trunk reclined this far from upright, radians.
SIT_UP_RECLINE_RAD = 0.3


def _supine(rig, count, yaw, tilt, upper, neck, lumbar, hip, knee):
    """Return (T, J, 4) supine rotations for per-pose parameters (T,) radians each (see ``FIT_STAGES``
    and ``SHORT_FIT_STAGES``)."""
    rotations = rig.base(count)
    rotations[:, 0] = rig.root_rotation(np.full(count, yaw), pitch=-np.pi / 2 + tilt)
    rig.rotate(rotations, "Spine", X_AXIS, lumbar)
    for name in ("Spine1", "Spine2"):
        rig.rotate(rotations, name, X_AXIS, 0.5 * upper)
    for name, share in (("Neck", 0.5), ("Head", 0.5)):
        rig.rotate(rotations, name, X_AXIS, share * neck)
    for side in SIDES:
        rig.rotate(rotations, f"{side}UpLeg", X_AXIS, -(hip + tilt))
        rig.rotate(rotations, f"{side}Leg", X_AXIS, 0.06 + knee)
    return rotations


def _drops(scene, markers):
    """Return how far each marker can move straight down before touching the scene, (P, M) metres.

    Sphere tracing along -z on the SDF (each step the SDF value, which never overshoots the
    first surface below), less ``LIE_CLEARANCE_M``; 0 for a marker already inside.

    Parameters
    ----------
    markers : (P, M, 3) float
        Markers of P poses at their start height, metres.
    """
    points = markers.reshape(-1, 3).copy()
    start = points[:, 2].copy()
    for _ in range(TRACE_STEPS):
        step = scene.sdf.query(points)
        points[:, 2] -= np.clip(step - LIE_CLEARANCE_M, 0.0, None)
    return np.clip(start - points[:, 2], 0.0, DROP_RANGE_M).reshape(markers.shape[:2])


def surface_below(scene, points) -> np.ndarray:
    """Return the top of the scene straight below each of ``points`` (n, 3), (n,) metres."""
    points = np.asarray(points, dtype=np.float64)
    return points[:, 2] - _drops(scene, points[None])[0] - LIE_CLEARANCE_M


def support_height(scene, pelvis) -> float:
    """Return the top of what lies under a pelvis (3,): the highest surface below it, metres.

    Traced straight down on the SDF from the pelvis on a 3 x 3 grid 0.1 m apart (the buttocks'
    extent): the mattress, or the duvet or pillow the body lies on.
    """
    pelvis = np.asarray(pelvis, dtype=np.float64)
    offsets = np.array([[x, y] for x in (-0.1, 0.0, 0.1) for y in (-0.1, 0.0, 0.1)])
    return float(surface_below(scene, np.column_stack([pelvis[:2] + offsets, np.full(len(offsets), pelvis[2])])).max())


def lying_pose(rig, scene, lie_xy, yaw, top_z, short=False):
    """Return the supine pose resting on the surface at ``lie_xy``: rotations (J, 4), root (3,) and
    the largest gap (m) left under its back and buttocks.

    Each candidate of ``FIT_STAGES`` is lowered until its first marker would touch the scene;
    its cost is how far each resting marker then stays above what lies under it (capped at
    ``GAP_CAP_M``, the buttocks weighted ``BUTTOCKS_WEIGHT``), so the body settles where every
    segment finds support: heels on the mattress, not on a footboard, back and head on it.
    ``short``: the surface is shorter than the body (a sofa between its arms): the legs bend
    (``SHORT_FIT_STAGES``) and instead of the heels, the best supported of each leg's
    ``LEG_RESTING`` markers counts: feet on the cushion or knees over an arm.

    Parameters
    ----------
    lie_xy : (2,) float
        Hips position, metres, before the fit's ``shift`` along the body.
    yaw : float
        Body yaw lying (head towards the pillow end), radians.
    top_z : float
        A height (m) the body starts above: the mattress top; the search starts 0.35 m higher
        (``SHORT_START_M`` when ``short``).
    short : bool
    """
    body = rig.body
    names = [n for n in RESTING if not (short and n in ("LHEE", "RHEE"))]
    resting = [body.marker_names.index(n) for n in names]
    legs = [[body.marker_names.index(side + n) for n in LEG_RESTING] for side in "LR"] if short else []
    back = [k for k, n in enumerate(names) if n not in ("LBHD", "RBHD")]
    towards_head = -facing_of(yaw)
    weights = np.array([BUTTOCKS_WEIGHT if n in ("LBUM", "RBUM") else 1.0 for n in names])
    chosen = {"tilt": 0.0, "upper": 0.0, "neck": 0.0, "lumbar": 0.0, "hip": 0.0, "knee": 0.0, "shift": 0.0}
    start = SHORT_START_M if short else 0.35
    for stage in SHORT_FIT_STAGES if short else FIT_STAGES:
        names_ = [name for name, _ in stage]
        # A refining stage ("hip", "knee" after the first) searches offsets from the value chosen.
        refine = short and stage is SHORT_FIT_STAGES[-1]
        options = np.array(np.meshgrid(*[values for _, values in stage], indexing="ij")).reshape(len(stage), -1)
        params = {name: np.full(options.shape[1], value) for name, value in chosen.items()}
        params.update({name: options[k] + (chosen[name] if refine and name != "shift" else 0.0)
                       for k, name in enumerate(names_)})
        shift = params.pop("shift")
        rotations = _supine(rig, options.shape[1], yaw, **params)
        root = np.column_stack([lie_xy + shift[:, None] * towards_head, np.full(len(shift), top_z + start)])
        drops = _drops(scene, skin(body, forward_kinematics(body, rotations, root), "markers").astype(np.float64))
        drop = drops.min(axis=1)
        gaps = np.minimum(drops - drop[:, None], GAP_CAP_M)
        cost = gaps[:, resting] @ weights + sum(gaps[:, leg].min(axis=1) for leg in legs)
        best = int(np.argmin(cost))
        chosen.update({name: float(params[name][best]) if name in params else float(shift[best])
                       for name in names_})
    gap = float((drops[best, resting] - drop[best])[back].max())
    return rotations[best], root[best] - np.array([0.0, 0.0, drop[best]]), gap


def _blend(a, b, weight):
    """Return per-frame slerps of poses ``a`` and ``b`` (J, 4) or (T, J, 4) by ``weight`` (T,)."""
    frames = len(weight)
    a = np.broadcast_to(a, (frames,) + np.shape(a)[-2:])
    b = np.broadcast_to(b, (frames,) + np.shape(b)[-2:])
    return slerp(a, b, np.broadcast_to(np.asarray(weight)[:, None], (frames, a.shape[1])))


def _lifted_clear(rig, scene, rotations, root, weight):
    """Return ``root`` (T, 3) raised where a marker would be inside the scene, by ``weight`` (T,) of that.

    The lift per frame is how deep the deepest marker is (plus ``LIE_CLEARANCE_M``), spread over
    the neighbouring frames (a running maximum, then a running mean over 0.2 s at 30 fps), so the
    body eases over a mattress edge or a duvet fold instead of jumping.
    """
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers").astype(np.float64)
    depth = LIE_CLEARANCE_M - scene.sdf.query(markers.reshape(-1, 3)).reshape(markers.shape[:2]).min(axis=1)
    need = np.clip(depth, 0.0, None)
    padded = np.pad(need, LIFT_SPREAD, mode="edge")
    spread = np.lib.stride_tricks.sliding_window_view(padded, 2 * LIFT_SPREAD + 1).max(axis=1)
    padded = np.pad(spread, LIFT_SPREAD, mode="edge")
    smooth = np.lib.stride_tricks.sliding_window_view(padded, 2 * LIFT_SPREAD + 1).mean(axis=1)
    lifted = np.array(root, dtype=np.float64)
    lifted[:, 2] += np.maximum(smooth, need) * weight
    return lifted


def _recline(rig, root_rotations) -> np.ndarray:
    """Return how far each hips rotation (T, 4) leans back from upright, (T,) radians (pi/2: supine)."""
    up = quat_to_matrix(root_rotations) @ rig.body.bind_transforms[0, :3, :3].T @ np.array([0.0, 0.0, 1.0])
    return np.arccos(np.clip(up[:, 2], -1.0, 1.0))


def _legs_on_surface(rig, recline, thigh_rise, knee) -> np.ndarray:
    """Return (T, J, 4) rotations whose legs hold their thighs ``thigh_rise`` (T,) radians above the
    horizontal in the world whatever the pelvis's ``recline`` (T,), knees flexed ``knee`` (T,)."""
    legs = rig.base(len(recline))
    for side in SIDES:
        rig.rotate(legs, f"{side}UpLeg", X_AXIS, -(thigh_rise + np.pi / 2 - recline))
        rig.rotate(legs, f"{side}Leg", X_AXIS, knee)
    return legs


def leg_bend(rig, rotations, root) -> tuple[float, float]:
    """Return (thigh rise over the horizontal in the world, knee flexion), radians, of a pose (J, 4)
    at ``root`` (3,), the mean of both legs: what :func:`_legs_on_surface` holds."""
    world = forward_kinematics(rig.body, np.asarray(rotations, dtype=np.float64)[None],
                               np.asarray(root, dtype=np.float64)[None])[0]
    rises, knees = [], []
    for side in SIDES:
        hip, knee, ankle = (world[rig.joint(f"{side}{part}"), :3, 3] for part in ("UpLeg", "Leg", "Foot"))
        thigh, shin = knee - hip, ankle - knee
        rises.append(np.arcsin(np.clip(thigh[2] / np.linalg.norm(thigh), -1.0, 1.0)))
        knees.append(np.arccos(np.clip(thigh @ shin / np.linalg.norm(thigh) / np.linalg.norm(shin), -1.0, 1.0)))
    return float(np.mean(rises)), float(np.mean(knees))


def lie_down(rig, scene, layout, seated_rotations, seated_root, feet_anchors, fps, lying):
    """Return (rotations, root) from sitting on the long edge to lying along it, head at the pillow end.

    The body stays supported throughout: feet on the floor first lift straight off it
    (``FEET_LIFT_M``); the legs then swing up onto the mattress as the body turns, knees
    bent and thighs ``LEGS_UP_RAD`` above the horizontal in the world (so they rise onto the
    bed, not into the air, however far the trunk has reclined), the buttocks staying on the
    mattress; last the trunk lies back and the legs stretch out along it (on a short sofa: into
    the lying pose's bend, :func:`leg_bend`).

    Parameters
    ----------
    layout : dict
        From :func:`pipeline.motion.seat.seat_layout` with kind ``"lie"``: ``facing``, ``head``,
        ``lie_xy``, ``height_m``.
    seated_rotations : (J, 4) float
    seated_root : (3,) float
        The last frame of sitting down on the edge.
    feet_anchors : (2, 3) float or None
        Where the feet stand seated, ``(x, y, yaw)`` (left, right); None when they hang (perched
        on a high bed).
    lying : tuple
        The :func:`lying_pose` it ends in: rotations (J, 4), root (3,).
    """
    frames = int(round(LIE_DOWN_S * fps))
    u = np.arange(1, frames + 1) / frames
    start_yaw = float(yaw_of(layout["facing"]))
    end_yaw = start_yaw + float(wrap(yaw_of(-layout["head"]) - start_yaw))
    final_rotations, final_root = (np.asarray(part, dtype=np.float64) for part in lying)
    final_rise, final_knee = leg_bend(rig, final_rotations, final_root)
    legs = [rig.joint(f"{s}{p}") for s in SIDES for p in ("UpLeg", "Leg", "Foot", "ToeBase")]
    upper = [j for j in range(rig.body.joint_count) if j not in legs and j != 0]
    turn = smoothstep((u - 0.15) / 0.5)
    recline = smoothstep((u - 0.35) / 0.55)
    rotations = np.empty((frames, rig.body.joint_count, 4))
    # The trunk leans back a little as it turns, then lies back towards the pillow end.
    path = rig.root_rotation(start_yaw + turn * (end_yaw - start_yaw),
                             pitch=-0.2 * smoothstep(u / 0.35) * (1 - recline) - (np.pi / 2) * recline)
    # Settling into the fitted pose's pelvis tilt over the last half.
    rotations[:, 0] = slerp(path, np.broadcast_to(final_rotations[0], path.shape), smoothstep((u - 0.5) / 0.5))
    rotations[:, upper] = _blend(seated_rotations[upper], final_rotations[upper], smoothstep((u - 0.2) / 0.8))
    slide = smoothstep((u - 0.2) / 0.8)[:, None]
    xy = seated_root[:2] + slide * (final_root[:2] - seated_root[:2])
    z = seated_root[2] + smoothstep((u - 0.3) / 0.7) * (final_root[2] - seated_root[2])
    # Feet on the floor lift straight up off it first.
    off = u < (0.0 if feet_anchors is None else FEET_OFF_U)
    rotations[np.ix_(off, legs)] = seated_rotations[legs]
    lifted = seated_rotations[legs]
    if off.any():
        rotations[off] = rig.solve_legs(rotations[off], np.column_stack([xy, z])[off], rig.flat_feet(
            np.repeat(np.asarray(feet_anchors, dtype=np.float64)[None], int(off.sum()), axis=0),
            np.repeat(FEET_LIFT_M * smoothstep(u[off] / FEET_OFF_U)[:, None], 2, axis=1)))
        lifted = rotations[np.flatnonzero(off)[-1], legs]
    # Then knees up onto the mattress (thighs held in the world, whatever the trunk does), and
    # stretched out along it into the fitted pose.
    begin = u[off].max(initial=0.0)
    rising = smoothstep((u - begin) / (LEGS_UP_U - begin))
    lowering = smoothstep((u - LEGS_UP_U) / (1.0 - LEGS_UP_U))
    placed = _legs_on_surface(rig, _recline(rig, rotations[:, 0]),
                              LEGS_UP_RAD * rising * (1 - lowering) + final_rise * lowering,
                              np.pi / 2 + (KNEES_UP_RAD - np.pi / 2) * rising + (final_knee - KNEES_UP_RAD) * lowering)
    moving = ~off
    rotations[np.ix_(moving, legs)] = _blend(lifted, placed[np.ix_(moving, legs)],
                                             smoothstep((u[moving] - begin) / (0.3 - begin)))
    late = smoothstep((u - 0.75) / 0.25)
    rotations[:, legs] = _blend(rotations[:, legs], final_rotations[legs], late)
    # Feet planted at first, the fitted pose at the end: the lift acts between.
    weight = smoothstep((u - 0.1) / 0.15) * (1 - smoothstep((u - 0.85) / 0.15))
    root = _lifted_clear(rig, scene, rotations, np.column_stack([xy, z]), weight)
    prop = smoothstep((u - PROP_U[0]) / (PROP_U[1] - PROP_U[0])) * (1 - smoothstep((u - PROP_U[2]) / (PROP_U[3] - PROP_U[2])))
    return _elbow_prop(rig, scene, rotations, root, np.asarray(layout["head"], dtype=np.float64),
                       layout["height_m"], prop), root


def _elbow_prop(rig, scene, rotations, root, head, surface_z, weight):
    """Return rotations (T, J, 4) whose arm that comes down on the seat props the reclining trunk on its elbow.

    Of the two arms, the one whose elbow and forearm come down nearest ``surface_z`` (m, the seat's
    or mattress's top: not over its front edge, nor onto a backrest). The elbow goes down beside its shoulder and a little towards
    the head (``PROP_OUT_M``, ``PROP_BACK_M``) onto the surface below, the forearm lying along it
    towards the feet, both ``PROP_LIFT_M`` over it; where the shoulder is still too high for the
    upper arm, the arm reaches down towards it.
    Blended in by ``weight`` (T,).

    Parameters
    ----------
    root : (T, 3) float
        Hips positions, metres.
    head : (2,) float
        Unit direction towards the pillow end.
    """
    from pipeline.body.kinematics import two_bone_ik

    body = rig.body
    world = forward_kinematics(body, rotations, root)
    chest = world[:, rig.joint("Spine2"), :3, 3]
    bind = body.bind_transforms[:, :3, 3]
    count = len(root)
    best = None
    for side in SIDES:
        shoulder = world[:, rig.joint(f"{side}Arm"), :3, 3]
        outward = shoulder[:, :2] - chest[:, :2]
        outward /= np.maximum(np.linalg.norm(outward, axis=1, keepdims=True), 1e-9)
        forearm = float(np.linalg.norm(bind[rig.joint(f"{side}Hand")] - bind[rig.joint(f"{side}ForeArm")]))
        elbow_xy = shoulder[:, :2] + PROP_OUT_M * outward + PROP_BACK_M * head
        wrist_xy = elbow_xy - forearm * head
        tops = surface_below(scene, np.column_stack([np.vstack([elbow_xy, wrist_xy]),
                                                     np.tile(shoulder[:, 2], 2)]))
        # The arm whose elbow and forearm come down on what the body lies on, not over the seat's
        # front edge nor onto its backrest.
        miss = float(weight @ np.abs(np.column_stack([tops[:count], tops[count:]]) - surface_z).max(axis=1))
        if best is None or miss < best[0]:
            best = (miss, side, np.column_stack([elbow_xy, tops[:count] + PROP_LIFT_M]),
                    np.column_stack([wrist_xy, tops[count:] + PROP_LIFT_M]))
    _, side, elbow, wrist = best
    propped = two_bone_ik(body, rotations, root, f"{side.lower()}_arm", wrist, elbow, keep_end_orientation=False)
    arm = [rig.joint(f"{side}{part}") for part in ("Arm", "ForeArm", "Hand")]
    # The body is already lifted clear without the prop: where the propping arm would press into
    # the scene (a pillow's slope, a trunk low on the mattress) it gives way, eased over the
    # neighbouring frames, instead of lifting the body.
    markers = skin(body, forward_kinematics(body, propped, root), "markers").astype(np.float64)
    inside = np.clip(-scene.sdf.query(markers.reshape(-1, 3)).reshape(markers.shape[:2]).min(axis=1), 0.0, None)
    padded = np.pad(inside, LIFT_SPREAD, mode="edge")
    worst = np.lib.stride_tricks.sliding_window_view(padded, 2 * LIFT_SPREAD + 1).max(axis=1)
    weight = weight * (1.0 - smoothstep(worst / PROP_GIVE_M))
    rotations = np.array(rotations)
    rotations[:, arm] = slerp(rotations[:, arm], propped[:, arm], np.broadcast_to(weight[:, None], (count, len(arm))))
    return rotations


def head_yaw(rig, rotations, root) -> float:
    """Return the body yaw (radians) of a lying pose (J, 4) at ``root`` (3,): feet towards its facing."""
    world = forward_kinematics(rig.body, np.asarray(rotations, dtype=np.float64)[None],
                               np.asarray(root, dtype=np.float64)[None])[0]
    return float(yaw_of(world[0, :2, 3] - world[rig.joint("Head"), :2, 3]))


def get_up(rig, scene, lying_rotations, lying_root, seated_rotations, seated_root, lying_yaw, seated_yaw,
           feet_anchors, fps):
    """Return (rotations, root) from lying to sitting on the edge with the feet on the floor.

    Sitting up comes first: the trunk curls up to a long sit, legs still along the mattress
    (hips flexing as the trunk rises); then the body pivots on the buttocks a quarter turn
    and the legs swing off the edge and down, the hips sliding to the edge, to ``FEET_LIFT_M``
    above where they will stand; last they come straight down onto the floor.

    Parameters
    ----------
    lying_rotations : (J, 4) float
    lying_root : (3,) float
    seated_rotations : (J, 4) float
        The seated-on-the-edge pose (feet planted) it ends in.
    seated_root : (3,) float
    lying_yaw, seated_yaw : float
        Body yaw lying and seated, radians.
    feet_anchors : (2, 3) float or None
        Where the feet stand seated, ``(x, y, yaw)`` (left, right); None when they hang (perched
        on a high bed): the legs then end in the seated pose.
    """
    frames = int(round(GET_UP_S * fps))
    u = np.arange(1, frames + 1) / frames
    seated_yaw = lying_yaw + float(wrap(seated_yaw - lying_yaw))
    legs = [rig.joint(f"{s}{p}") for s in SIDES for p in ("UpLeg", "Leg", "Foot", "ToeBase")]
    upper = [j for j in range(rig.body.joint_count) if j not in legs and j != 0]
    # The long sit: trunk up, legs ahead along the mattress, slightly lifted as they swing (on a
    # short sofa they keep their bend: straightened, they would go into its arm).
    rise, bend = leg_bend(rig, lying_rotations, lying_root)
    long_sit = _legs_on_surface(rig, np.array([SIT_UP_RECLINE_RAD]), np.array([max(0.12, rise)]),
                                np.array([max(0.15, bend)]))
    hanging = rig.base(1)
    for side in SIDES:
        # Over the edge, before the feet are placed: thighs forward and down, shins forward.
        rig.rotate(hanging, f"{side}UpLeg", X_AXIS, -1.25)
        rig.rotate(hanging, f"{side}Leg", X_AXIS, 0.5)
    curl = smoothstep(u / 0.4)
    swing = smoothstep((u - 0.3) / 0.45)
    pitch = (-np.pi / 2) * (1 - curl) - SIT_UP_RECLINE_RAD * curl * (1 - swing)
    rotations = np.empty((frames, rig.body.joint_count, 4))
    path = rig.root_rotation(lying_yaw + swing * (seated_yaw - lying_yaw), pitch=pitch)
    # Out of the fitted pose's pelvis tilt over the first frames.
    rotations[:, 0] = slerp(np.broadcast_to(lying_rotations[0], path.shape), path, smoothstep(u / 0.3))
    # The legs stay up while the body turns, swing down over the edge, then the feet are placed:
    # (from u, to u, from pose, to pose, blend starts, blend ends).
    seated_rotations = np.asarray(seated_rotations, dtype=np.float64)
    seated_root = np.asarray(seated_root, dtype=np.float64)
    down = 1.01 if feet_anchors is None else 1.0 - FEET_OFF_U
    hover = seated_rotations if feet_anchors is None else rig.solve_legs(
        seated_rotations[None].copy(), seated_root[None],
        rig.flat_feet(np.asarray(feet_anchors, dtype=np.float64)[None], np.full((1, 2), FEET_LIFT_M)))[0]
    for low, high, a, b, start, end in ((0.0, 0.4, lying_rotations, long_sit[0], 0.0, 0.4),
                                        (0.4, 0.8, long_sit[0], hanging[0], 0.5, 0.8),
                                        (0.8, 1.01, hanging[0], hover, 0.8, down)):
        span = (u >= low) & (u < high)
        rotations[np.ix_(span, legs)] = _blend(a[legs], b[legs], smoothstep((u[span] - start) / (end - start)))
    # The arms push on the mattress while sitting up, then settle on the thighs.
    rotations[:, upper] = _blend(lying_rotations[upper], seated_rotations[upper], smoothstep(u / 0.9))
    lying_root = np.asarray(lying_root, dtype=np.float64)
    xy = lying_root[:2] + swing[:, None] * (seated_root[:2] - lying_root[:2])
    z = lying_root[2] + smoothstep(u / 0.5) * (seated_root[2] - lying_root[2])
    weight = smoothstep(u / 0.1) * (1 - smoothstep((u - 0.8) / 0.15))
    root = _lifted_clear(rig, scene, rotations, np.column_stack([xy, z]), weight)
    placing = u >= down
    if not placing.any():
        return rotations, root
    rotations[placing] = rig.solve_legs(rotations[placing], root[placing], rig.flat_feet(
        np.repeat(np.asarray(feet_anchors, dtype=np.float64)[None], int(placing.sum()), axis=0),
        np.repeat(FEET_LIFT_M * (1.0 - smoothstep((u[placing] - down) / FEET_OFF_U))[:, None], 2, axis=1)))
    return rotations, root


#: Sat up on the edge, the character holds still this long before its next order, seconds.
SAT_UP_HOLD_S = 0.3


def sit_up(body, scene, start, fps, rng):
    """Return sitting up from lying to sitting on the edge of the same bed or sofa ("Lena sits up"), a Motion.

    The first half of getting up (:func:`get_up`: the trunk curls up, the body pivots and the legs
    swing off the edge onto the floor, or hang from a high bed), then a short seated hold. The
    character ends seated (``Seated.kind`` ``sit``) on the same place, where its lie began: the
    sit-down part of its way down (``down_rotations`` up to the sat frame) is kept, so a later
    stand order gets up from the edge as from any seat.

    Parameters
    ----------
    body : BodyModel
    scene : SceneGrid
    start : State
        Lying (``start.seated.kind == "lie"``).
    fps : float
    rng : numpy.random.Generator
        The seated hold's breathing.
    """
    from dataclasses import replace

    from pipeline.motion.seat import SIT_DOWN_S, feet_off_floor, idle  # seat builds on this module

    rig, lying = rig_for(body), start.seated
    sat = int(round(SIT_DOWN_S * fps)) - 1
    edge_r = np.asarray(lying.down_rotations[sat], dtype=np.float64)
    edge_t = np.asarray(lying.down_translation[sat], dtype=np.float64)
    perched = feet_off_floor(rig, edge_r, edge_t)
    lie_r, lie_t = np.asarray(start.rotations, dtype=np.float64), np.asarray(start.root, dtype=np.float64)
    up_r, up_t = get_up(rig, scene, lie_r, lie_t, edge_r, edge_t, head_yaw(rig, lie_r, lie_t),
                        float(yaw_of(lying.facing)), None if perched else lying.feet, fps)
    hold_r, hold_t = idle(rig, up_r[-1], up_t[-1], SAT_UP_HOLD_S, fps, rng)
    rotations, root = np.concatenate([up_r, hold_r]), np.concatenate([up_t, hold_t])
    seated = replace(lying, kind="sit", down_rotations=lying.down_rotations[:sat + 1],
                     down_translation=lying.down_translation[:sat + 1])
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(lying.facing), lying.feet,
                seated)
    return Motion(fps, root.astype(np.float32), rotations.astype(np.float32), end_state=end)
