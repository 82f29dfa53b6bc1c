"""Supporting feet stay where they stand: the ``feet`` layer (issue 19 §6).

Every generator plants feet its own way (footsteps, seat's rise, interaction reactions,
sync's seam blends, collision's speed warps), and each leaves some sliding where the
ground should hold the foot. This module works on the result, whatever made it: it finds
each foot's support phases with the skate measure's own definition
(:func:`pipeline.metrics.physical.foot_support`), fits the supporting markers' motion over
each frame step as a turn and shift about the vertical, and undoes it
(:func:`support_corrections`): the foot turns back about its ankle and the ankle moves back;
the leg is solved to it (:func:`two_bone_ik`, knee in the plane it had), the foot keeps its
pitch and roll and its toes their bend, so heights and FP do not change. Between support
phases the correction eases out and in over ``FADE_FRAMES`` of the swing, which then lands
where the generator meant. Shifts are capped at ``MAX_OFFSET_M`` (beyond that the generator
means to move the foot), and shortened where the hip would have to reach beyond
``MAX_LEG_STRETCH`` of the leg's length (the generators' own limit: the knee is never
locked straight). A foot the leg cannot hold in place cannot stand there: it is a heel
skimming the floor into its strike, or toes dragged at toe-off, and it is lifted clear of
the floor (``CLEARANCE_M``) on those frames instead of sliding along it.

What it cannot remove: as the heel rises, our rig's foot turns about the toe-base joint,
3 cm above the sole, and the RSTBEEF marker beside the ball (1 cm above it) swings along the
floor at the foot's pitch rate times 2 cm while the toes stay flat; rigid foot and toe
segments cannot hold both still, and the fit shares the difference between them.
"""
from __future__ import annotations

import numpy as np

from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.quaternion import matrix_to_quat, smoothstep
from pipeline.body.skinning import skin
from pipeline.metrics.physical import FOOT_MARKERS_PER_FOOT, FOOT_TOUCH_M, foot_support, foot_thresholds
from pipeline.motion.pose import MAX_LEG_STRETCH, rig_for, rot_z

#: The sides in ``FOOT_MARKER_INDICES`` order (RHEE, RTOE, RRSTBEEF, then the left foot's).
FOOT_SIDES = ("Right", "Left")
#: Frames over which a lifted foot's offset fades to nothing (0.2 s at 30 fps).
FADE_FRAMES = 6
#: Largest horizontal offset a pin may reach, metres.
MAX_OFFSET_M = 0.10
#: A foot whose support the leg cannot reach is lifted so its lowest marker is this far above
#: its rest height (clear of ``FOOT_TOUCH_M``), metres, eased over ``LIFT_TAPER_FRAMES`` each side.
CLEARANCE_M = FOOT_TOUCH_M + 0.003
LIFT_TAPER_FRAMES = 2
#: Largest turn a pin may give a foot about the vertical, radians (20 deg).
MAX_TURN_RAD = 0.35
#: Offsets and turns below these leave a frame's leg untouched, metres and radians.
MIN_OFFSET_M = 1e-5
MIN_TURN_RAD = 1e-5


def _phases(touching) -> list[tuple[int, int]]:
    """Return the ``[start, end)`` frame runs where ``touching`` (T,) bool is True."""
    edges = np.diff(np.concatenate([[0], touching.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _rigid_step(before, after) -> np.ndarray:
    """Return the 2D rigid motion (3, 3) that best carries points ``before`` (n, 2) onto ``after``
    (n, 2), least squares (a translation alone for one point)."""
    start, end = before.mean(axis=0), after.mean(axis=0)
    angle = 0.0
    if len(before) > 1:
        cross = (before - start).T @ (after - end)
        angle = np.arctan2(cross[0, 1] - cross[1, 0], cross[0, 0] + cross[1, 1])
    motion = np.eye(3)
    motion[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    motion[:2, 2] = end - motion[:2, :2] @ start
    return motion


def support_corrections(feet, ankles, support) -> np.ndarray:
    """Return each foot's correction per frame that keeps its support still, (T, 2, 3).

    Over each frame step of a support phase the supporting markers' motion is fitted as a
    rigid turn and shift about the vertical (least squares, :func:`_rigid_step`); the phase's
    corrections undo the accumulated motion, relative to the phase's medoid frame (the one
    nearest, in total, to where the foot is on all the others), so the foot stands where the
    generator kept it most (a heel skimming into its strike is held at the footstep, not
    where it first touched). A correction turns the foot by ``angle`` about its ankle's vertical
    and moves the ankle by ``(x, y)``. Between phases the correction eases from one phase's
    last value to the next one's first (``smoothstep``), over at most ``FADE_FRAMES`` on either
    side of the swing. Shifts are capped at ``MAX_OFFSET_M``, turns at ``MAX_TURN_RAD``.

    Parameters
    ----------
    feet : (T, 6, 3) float
        The feet markers (``FOOT_MARKER_INDICES`` order), metres, world space.
    ankles : (T, 2, 2) float
        The right and left ankles' xy, metres.
    support : (T, 6) bool
        From :func:`pipeline.metrics.physical.foot_support`.

    Returns
    -------
    (T, 2, 3) float64
        ``[frame, foot (right, left), (angle rad, x m, y m)]``.
    """
    feet = np.asarray(feet, dtype=np.float64)
    frames = len(feet)
    corrections = np.zeros((frames, 2, 3))
    for foot in range(2):
        columns = slice(foot * FOOT_MARKERS_PER_FOOT, (foot + 1) * FOOT_MARKERS_PER_FOOT)
        xy = feet[:, columns, :2]
        phases = _phases(support[:, columns].any(axis=1))
        for start, end in phases:
            carried = [np.eye(3)]  # the support's motion from the phase's first frame
            for t in range(start, end - 1):
                held = support[t, columns] & support[t + 1, columns]
                step = _rigid_step(xy[t, held], xy[t + 1, held]) if held.any() else np.eye(3)
                carried.append(step @ carried[-1])
            carried = np.array(carried)
            where = carried[:, :2, :2] @ xy[start].mean(axis=0) + carried[:, :2, 2]  # the foot's centre, carried
            anchor = carried[int(np.argmin(np.linalg.norm(where[:, None] - where[None], axis=2).sum(axis=1)))]
            undo = anchor @ np.linalg.inv(carried)  # (n, 3, 3): back to where the anchor frame has it
            angle = np.clip(np.arctan2(undo[:, 1, 0], undo[:, 0, 0]), -MAX_TURN_RAD, MAX_TURN_RAD)
            ankle = ankles[start:end, foot]
            shift = np.einsum("nij,nj->ni", undo[:, :2, :2], ankle) + undo[:, :2, 2] - ankle
            norm = np.linalg.norm(shift, axis=1, keepdims=True)
            corrections[start:end, foot] = np.column_stack(
                [angle, shift * np.minimum(1.0, MAX_OFFSET_M / np.maximum(norm, 1e-12))])
        ends = [(0, np.zeros(3))] + [(end - 1, corrections[end - 1, foot]) for _, end in phases]
        starts = [(start, corrections[start, foot]) for start, _ in phases] + [(frames, np.zeros(3))]
        for (last, leaving), (first, arriving) in zip(ends, starts):
            gap = np.arange(last + 1, first)
            if not len(gap):
                continue
            if first - last <= 2 * FADE_FRAMES:
                weight = smoothstep((gap - last) / (first - last))[:, None]
                corrections[gap, foot] = (1.0 - weight) * leaving + weight * arriving
            else:
                fade_out = 1.0 - smoothstep((gap - last) / FADE_FRAMES)
                fade_in = smoothstep((gap - (first - FADE_FRAMES)) / FADE_FRAMES)
                corrections[gap, foot] = fade_out[:, None] * leaving + fade_in[:, None] * arriving
    return corrections


def plant_feet(body, rotations, root) -> tuple[np.ndarray, dict]:
    """Return local rotations with every supporting foot held still, and what was done.

    Parameters
    ----------
    body : BodyModel
        The character whose legs are re-solved.
    rotations : (T, J, 4) float
        The animation's local joint quaternions (w, x, y, z); only the legs' change.
    root : (T, 3) float
        Hips path in world space, metres; kept as it is.

    Returns
    -------
    rotations : (T, J, 4) float64
    report : dict
        ``frames_moved`` (frames whose legs changed), ``max_offset_m``, ``max_turn_deg``,
        ``capped_frames`` (frames whose offset reached ``MAX_OFFSET_M``), ``short_frames`` (frames
        where a leg could not reach the whole offset) and ``lifted_frames`` (a foot lifted).
    """
    rotations = np.array(rotations, dtype=np.float64)
    root = np.asarray(root, dtype=np.float64)
    world = forward_kinematics(body, rotations, root)
    markers = skin(body, world, "markers")
    thresholds = foot_thresholds(body)
    feet = markers[:, list(FOOT_MARKER_INDICES)]
    ankle_joints = [body.joint_index(f"{side}Foot") for side in FOOT_SIDES]
    corrections = support_corrections(feet, world[:, ankle_joints][:, :, :2, 3], foot_support(markers, thresholds))
    offsets = corrections[:, :, 1:]
    lowest = (feet[:, :, 2] - thresholds).reshape(len(feet), 2, FOOT_MARKERS_PER_FOOT).min(axis=2)  # (T, 2)
    reach = MAX_LEG_STRETCH * rig_for(body).leg_length
    shifts = np.zeros((len(feet), 2, 3))
    shifts[:, :, :2] = offsets
    short = np.zeros(len(feet), bool)
    for foot, side in enumerate(FOOT_SIDES):
        hip = world[:, body.joint_index(f"{side}UpLeg"), :3, 3]
        ankle = world[:, body.joint_index(f"{side}Foot"), :3, 3]
        unreachable = _within_reach(ankle - hip, shifts[:, foot], reach) < 1.0
        short |= unreachable
        shifts[:, foot, 2] = _tapered(np.where(unreachable, np.maximum(CLEARANCE_M - lowest[:, foot], 0.0), 0.0))
        lifted = ankle + shifts[:, foot] * [0.0, 0.0, 1.0]
        reachable = _within_reach(lifted - hip, shifts[:, foot] * [1.0, 1.0, 0.0], reach)
        shifts[:, foot, :2] *= _eased_minimum(reachable)[:, None]
    turns = corrections[:, :, 0]
    moved = np.flatnonzero((np.abs(shifts) > MIN_OFFSET_M).any(axis=(1, 2)) | (np.abs(turns) > MIN_TURN_RAD).any(axis=1))
    if len(moved):
        part = rotations[moved]
        for foot, side in enumerate(FOOT_SIDES):
            shift = shifts[moved, foot]
            ankle = world[moved, ankle_joints[foot], :3, 3] + shift
            knee = world[moved, body.joint_index(f"{side}Leg"), :3, 3] + shift
            foot_world = rot_z(turns[moved, foot]) @ world[moved, ankle_joints[foot], :3, :3]
            part = two_bone_ik(body, part, root[moved], f"{side.lower()}_leg", ankle, knee, keep_end_orientation=False)
            leg = forward_kinematics(body, part, root[moved])[:, body.joint_index(f"{side}Leg"), :3, :3]
            part[:, ankle_joints[foot]] = matrix_to_quat(np.swapaxes(leg, 1, 2) @ foot_world)
        rotations[moved] = part
    magnitude = np.linalg.norm(offsets, axis=2)
    return rotations, {"frames_moved": int(len(moved)),
                       "max_offset_m": round(float(magnitude.max(initial=0.0)), 4),
                       "max_turn_deg": round(float(np.degrees(np.abs(turns).max(initial=0.0))), 2),
                       "capped_frames": int(np.sum(magnitude.max(axis=1) >= MAX_OFFSET_M - 1e-9)),
                       "lifted_frames": int(np.sum(shifts[:, :, 2].max(axis=1) > 0)),
                       "short_frames": int(short.sum())}


def _eased_minimum(fraction) -> np.ndarray:
    """Return ``fraction`` (T,) lowered to its minimum within ``LIFT_TAPER_FRAMES + 1`` frames, then
    averaged over ``LIFT_TAPER_FRAMES`` either side: never above the input, and no jump where a
    straightening leg cuts a shift short."""
    radius = LIFT_TAPER_FRAMES + 1
    padded = np.pad(np.asarray(fraction, dtype=np.float64), radius, mode="edge")
    lowest = np.min([padded[k:k + len(fraction)] for k in range(2 * radius + 1)], axis=0)
    padded = np.pad(lowest, LIFT_TAPER_FRAMES, mode="edge")
    return np.mean([padded[k:k + len(fraction)] for k in range(2 * LIFT_TAPER_FRAMES + 1)], axis=0)


def _tapered(lift) -> np.ndarray:
    """Return ``lift`` (T,) metres eased in and out over ``LIFT_TAPER_FRAMES`` on either side."""
    eased = np.array(lift, dtype=np.float64)
    for k in range(1, LIFT_TAPER_FRAMES + 1):
        weight = 1.0 - smoothstep(k / (LIFT_TAPER_FRAMES + 1))
        eased[k:] = np.maximum(eased[k:], weight * lift[:-k])
        eased[:-k] = np.maximum(eased[:-k], weight * lift[k:])
    return eased


def _within_reach(ankle, shift, reach) -> np.ndarray:
    """Return the largest fraction (n,) in [0, 1] of ``shift`` (n, 3) that keeps ``ankle + s shift``
    within ``reach`` metres of the hip; ``ankle`` (n, 3) is relative to the hip. An ankle the
    generator already put out of reach may move only nearer."""
    a = np.einsum("ni,ni->n", shift, shift)
    b = 2 * np.einsum("ni,ni->n", ankle, shift)
    c = np.einsum("ni,ni->n", ankle, ankle) - reach ** 2
    root = (-b + np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))) / np.maximum(2 * a, 1e-18)
    outside = np.where(a + b <= 0, 1.0, 0.0)
    return np.where(a + b + c <= 0, 1.0, np.where(c > 0, outside, np.clip(root, 0.0, 1.0)))

