"""Reference sit / lie / stand (paper: DIMOS), from the seat's ``CrafterAffordanceAPI``.

Sit: an approach point 1.0-1.2 m in front of the seat within ±30° (upstream rule) is
reached by locomotion, which then steps up to the seat's front edge and turns to face
away from it; the body sits down with its feet planted (hips back and down, trunk
leaning forward then upright), hips on the seat, thighs on the surface, hands resting on
the thighs, then holds with breathing and slow head motion. Lie: sit on the mattress's
long edge, swing the legs up while turning a quarter turn and reclining, and lie along
the long axis with the head at the pillow end (the end nearer the headboard). Standing up
is its own motion: lean forward over the knees, hands pushing on the thighs, weight onto
the feet, then rise (from a bed: sit up on the edge first, the lie-down backwards and quicker). The seated height is the lowest at which no marker
above the feet is inside the scene (SDF ≥ ``SEAT_CLEARANCE_M``).
"""

from __future__ import annotations

import numpy as np

from pipeline.errors import MotionError
from pipeline.motion.locomotion import foot_target, walk, wrap
from pipeline.motion.pose import SIDES, X_AXIS, Z_AXIS, rig_for, yaw_of
from pipeline.motion.types import Motion, Seated, State
from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.quaternion import slerp, smoothstep
from pipeline.body.skinning import skin

SIT_DOWN_S = 1.7
LIE_DOWN_S = 2.2
#: Rising from a seat, and sitting up on a bed's edge before it, seconds.
STAND_UP_S = 1.5
SIT_UP_S = 1.8
#: Peak forward lean of rising (radians of the lean curve ``_seated_frames`` takes; sitting down peaks at 0.75).
STAND_UP_LEAN = 1.0
HOLD_S = 1.2
APPROACH_RANGE_M = (1.0, 1.2)
APPROACH_HALF_ANGLE = np.pi / 6
APPROACH_TRIES = 24
#: How far in front of the seat's front edge the pelvis stands before sitting down, metres: far enough
#: that the feet turning on the spot there keep out of the seat's front (0.13 let the toes in).
STAND_GAP_M = 0.2
SEAT_CLEARANCE_M = 0.008
#: Head-to-heel length of a lying adult when no body is given, metres.
ADULT_LENGTH_M = 1.75
#: Spine flexion (+) lying on the back, radians per joint.
LYING_SPINE_RAD = (("Spine", -0.05), ("Spine1", 0.05), ("Spine2", 0.05))
#: The seated pelvis sits at most this fraction of the thigh's length behind the seat's front edge.
KNEE_REACH = 0.8


def _axes(facing):
    forward = np.asarray(facing[:2], dtype=np.float64)
    forward = forward / np.linalg.norm(forward)
    return forward, np.array([-forward[1], forward[0]])


def seat_layout(obj, scene, kind: str, rng: np.random.Generator, body_length_m: float = ADULT_LENGTH_M) -> dict:
    """Return where to sit or lie on ``obj``: seated pelvis xy, facing, stand spot, lying spot.

    Parameters
    ----------
    obj : ObjectInfo
        With an affordance listing ``kind``.
    scene : SceneGrid
    kind : {"sit", "lie"}
    rng : numpy.random.Generator
        Draws the place along a wide seat.
    body_length_m : float
        Head to heel, metres: where a lying body's pelvis goes (``seat_motion`` passes the body's own).

    Returns
    -------
    dict
        ``seat_xy`` (2,), ``facing`` (2,), ``stand_xy`` (2,), ``height_m``, ``surface`` (k, 3)
        and for ``lie`` also ``head`` (2,) the unit long-axis direction towards the pillow end
        and ``lie_xy`` (2,) the lying pelvis.
    """
    affordance = obj.affordance
    surface = np.asarray(affordance["surface"], dtype=np.float64)
    points = surface[:, :2]
    height = float(affordance["seat_height_m"])
    layout = {"height_m": height, "surface": surface}
    # A bed is sat on at its long side's edge, as it is lain on: not 0.2 m from its far side.
    if kind == "sit" and "lie" not in affordance.get("kinds", ()):
        forward, lateral = _axes(affordance["facing"])
        depth = points @ forward
        across = points @ lateral
        spare = max(0.0, 0.5 * (across.max() - across.min()) - 0.4)
        along = 0.5 * (across.max() + across.min()) + rng.uniform(-spare, spare)
        seat_depth = depth.max() - depth.min()
        back = depth.min() + min(0.2, 0.45 * seat_depth)
        layout.update(seat_xy=along * lateral + back * forward, facing=forward,
                      stand_xy=along * lateral + (depth.max() + STAND_GAP_M) * forward)
        return layout
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre)
    long_axis = vt[0] / np.linalg.norm(vt[0])
    extent = (points - centre) @ long_axis
    # The pillow end is the one nearer to tall geometry (the headboard) above the mattress.
    probe_z = height + 0.35
    ends = [centre + sign * (np.abs(extent).max() - 0.05) * long_axis for sign in (1.0, -1.0)]
    nearness = scene.sdf.query(np.array([[*e, probe_z] for e in ends]))
    head = long_axis if nearness[0] <= nearness[1] else -long_axis
    head_edge = float(np.max((points - centre) @ head))
    lie_along = head_edge - (0.5 * body_length_m + 0.12)
    lie_xy = centre + lie_along * head
    side_axis = np.array([-head[1], head[0]])
    facing_hint = np.asarray(affordance["facing"][:2], dtype=np.float64)
    sides = sorted((side_axis, -side_axis), key=lambda s: -float(s @ facing_hint))
    layout.update(head=head, lie_xy=lie_xy, candidates=[])
    for outward in sides:
        edge = float(np.max((points - centre) @ outward))
        seat_xy = lie_xy + (edge - 0.24) * outward
        stand_xy = lie_xy + (edge + STAND_GAP_M) * outward
        layout["candidates"].append({"seat_xy": seat_xy, "facing": outward, "stand_xy": stand_xy})
    layout.update(layout["candidates"][0])
    return layout


def knees_past_edge(layout, rig) -> dict:
    """Return a sit layout whose pelvis is far enough forward for the knees to clear the seat's front edge.

    On a deep seat a short thigh leaves the knees over the cushion, below its top (the shins
    are shorter than the seat is high): the pelvis moves forward to ``KNEE_REACH`` of the
    thigh's length behind the front edge when it sits farther back.
    """
    body = rig.body
    bind = body.bind_transforms
    thigh = float(np.linalg.norm(bind[body.joint_index("LeftLeg"), :3, 3] - bind[body.joint_index("LeftUpLeg"), :3, 3]))
    forward = np.asarray(layout["facing"], dtype=np.float64)
    front = float(np.max(layout["surface"][:, :2] @ forward))
    behind = front - KNEE_REACH * thigh - float(layout["seat_xy"] @ forward)
    if behind <= 0:
        return layout
    return {**layout, "seat_xy": layout["seat_xy"] + behind * forward}


def approach_point(scene, layout, rng, where, start_xy=None, seat_path=None):
    """Return a walkable approach point for the seat, (2,) metres.

    First upstream's rule: 1.0-1.2 m in front of the seat within ±30°. When no draw is free
    (a chair pushed in at a table, a sofa behind a coffee table), the free floor from which
    the stand spot is reached straight from the front, at an angle or from the side
    (:func:`pipeline.scene.targets.seat_approach`).

    Parameters
    ----------
    start_xy : (2,) float, optional
        The character's position: the point must be reachable from it.
    seat_path : str, optional
        The seat's prim path, kept out of the "what blocks it" answer.

    Raises
    ------
    MotionError
        No walkable point reaches the stand spot in a straight line; names the object
        nearest to the stand spot (what blocks it).
    """
    from pipeline.scene.targets import blocking_object, clear_line, reachable_cells, seat_approach

    forward = layout["facing"]
    reachable = reachable_cells(scene.walkable, start_xy)
    for _ in range(APPROACH_TRIES):
        radius = rng.uniform(*APPROACH_RANGE_M)
        angle = rng.uniform(-APPROACH_HALF_ANGLE, APPROACH_HALF_ANGLE)
        c, s = np.cos(angle), np.sin(angle)
        direction = np.array([c * forward[0] - s * forward[1], s * forward[0] + c * forward[1]])
        point = layout["seat_xy"] + radius * direction
        if scene.walkable.is_walkable(point[None])[0] and reachable[tuple(scene.walkable.world_to_cell(point[None])[0])] \
                and _clear_line(scene, point, layout["stand_xy"]) and clear_line(scene.sdf, point, layout["stand_xy"]):
            return point
    point = seat_approach(scene, layout["stand_xy"], forward, start_xy, rng)
    if point is None:
        blocker = blocking_object(scene, layout["stand_xy"], exclude=(seat_path,) if seat_path else ())
        raise MotionError(f"the seat {seat_path or ''} has no free approach: no reachable floor leads straight to "
                          f"its front edge from the front, an angle or a side; {blocker} stands in the way "
                          "(move it, or pull the seat out)", where=where)
    return point


def _clear_line(scene, a, b):
    samples = np.linspace(0.0, 1.0, 12)[:, None]
    line = a + samples * (b - a)
    heights = [0.15, 0.35, 0.6]
    points = np.concatenate([np.column_stack([line, np.full(len(line), z)]) for z in heights])
    return bool(np.all(scene.sdf.query(points) > 0.1))


def _arm_rest_targets(rig, rotations, root):
    """Return rotations with both wrists resting on the thighs (for seated frames)."""
    body = rig.body
    world = forward_kinematics(body, rotations, root)
    for side in SIDES:
        hip = world[:, rig.joint(f"{side}UpLeg"), :3, 3]
        knee = world[:, rig.joint(f"{side}Leg"), :3, 3]
        shoulder = world[:, rig.joint(f"{side}Arm"), :3, 3]
        target = hip + 0.55 * (knee - hip) + np.array([0.0, 0.0, 0.11])
        outward = shoulder - world[:, rig.joint("Spine2"), :3, 3]
        outward[:, 2] = 0
        pole = shoulder + np.array([0, 0, -0.3]) + 0.6 * outward
        rotations = two_bone_ik(body, rotations, root, f"{side.lower()}_arm", target, pole, keep_end_orientation=False)
    return rotations


def _seated_frames(rig, seat_xy, yaw, hips_z, lean, feet, arms_weight):
    """Return (rotations, root) of seated frames: hips at ``seat_xy``/``hips_z``, feet planted.

    Parameters
    ----------
    seat_xy : (T, 2) float
    yaw, hips_z, lean, arms_weight : (T,) float
        Body yaw, hips height, trunk lean (forward +, radians), hands-on-thighs weight.
    feet : dict
        Foot world placements as from ``Rig.foot_world``.
    """
    frames = len(seat_xy)
    root = np.column_stack([seat_xy, hips_z])
    rotations = rig.base(frames)
    rotations[:, 0] = rig.root_rotation(yaw, pitch=0.6 * lean)
    for name, share in (("Spine", 0.3), ("Spine1", 0.4), ("Spine2", 0.3)):
        rig.rotate(rotations, name, X_AXIS, 0.4 * lean * share)
    rotations = rig.solve_legs(rotations, root, feet)
    resting = _arm_rest_targets(rig, rotations.copy(), root)
    arms = [rig.joint(f"{s}{p}") for s in SIDES for p in ("Arm", "ForeArm", "Hand")]
    weight = np.broadcast_to(smoothstep(arms_weight)[:, None], (frames, len(arms)))
    rotations[:, arms] = slerp(rotations[:, arms], resting[:, arms], weight)
    return rotations, root


def _lowest_clear_height(rig, scene, candidates_z, pose_at, exclude):
    """Return the lowest of ``candidates_z`` (ascending) whose pose keeps markers out of the scene."""
    rotations, root = pose_at(candidates_z)
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers")
    keep = np.setdiff1d(np.arange(markers.shape[1]), exclude)
    distance = scene.sdf.query(markers[:, keep].reshape(-1, 3)).reshape(len(candidates_z), -1)
    clear = np.flatnonzero(distance.min(axis=1) >= SEAT_CLEARANCE_M)
    return float(candidates_z[clear[0]] if len(clear) else candidates_z[-1])


def sit_down(rig, scene, layout, feet_anchors, fps):
    """Return (rotations, root) of sitting down from standing at the stand spot, feet planted."""
    frames = int(round(SIT_DOWN_S * fps))
    yaw = float(yaw_of(layout["facing"]))
    feet = rig.planted_feet(feet_anchors, frames)
    start_xy = np.asarray(layout["stand_xy"], dtype=np.float64)

    def seated(z):
        count = len(z)
        return _seated_frames(rig, np.repeat(layout["seat_xy"][None], count, axis=0), np.full(count, yaw), z,
                              np.full(count, -0.05), rig.planted_feet(feet_anchors, count), np.ones(count))

    candidates = layout["height_m"] + np.arange(0.03, 0.20, 0.005)
    hips_z = _lowest_clear_height(rig, scene, candidates, seated, list(FOOT_MARKER_INDICES))
    u = np.arange(1, frames + 1) / frames
    move = smoothstep(u / 0.85)[:, None]
    xy = start_xy + move * (layout["seat_xy"] - start_xy)
    stand_z = rig.standing_hips_z
    z = stand_z + (hips_z - stand_z) * smoothstep((u - 0.1) / 0.85)
    lean = 0.75 * np.sin(np.pi * np.clip(u / 0.9, 0, 1)) ** 1.5 - 0.05 * smoothstep(u)
    rotations, root = _seated_frames(rig, xy, np.full(frames, yaw), z, lean, feet, smoothstep((u - 0.3) / 0.6))
    return rotations, root


def lie_down(rig, scene, layout, seated_rotations, seated_root, fps):
    """Return (rotations, root) from sitting on the mattress edge to lying along it, head at the pillow end."""
    frames = int(round(LIE_DOWN_S * fps))
    u = np.arange(1, frames + 1) / frames
    start_yaw = float(yaw_of(layout["facing"]))
    end_yaw = start_yaw + float(wrap(yaw_of(-layout["head"]) - start_yaw))
    legs = [rig.joint(f"{s}{p}") for s in SIDES for p in ("UpLeg", "Leg", "Foot", "ToeBase")]
    lifted = rig.base(1)
    straight = rig.base(1)
    for side in SIDES:
        rig.rotate(lifted, f"{side}UpLeg", X_AXIS, -1.35)
        rig.rotate(lifted, f"{side}Leg", X_AXIS, 0.35)
        rig.rotate(straight, f"{side}Leg", X_AXIS, 0.06)
    arms = [j for j in range(rig.body.joint_count) if j not in legs and j != 0]

    def lying(z):
        count = len(z)
        rotations = rig.base(count)
        rotations[:, 0] = rig.root_rotation(np.full(count, end_yaw), pitch=-np.pi / 2)
        rotations[:, legs] = straight[0, legs]
        # The back settles into the mattress: the lumbar curve flattens, the upper back rounds.
        for name, angle in LYING_SPINE_RAD:
            rig.rotate(rotations, name, X_AXIS, angle)
        root = np.column_stack([np.repeat(layout["lie_xy"][None], count, axis=0), z])
        return rotations, root

    candidates = layout["height_m"] + np.arange(0.04, 0.30, 0.005)
    lie_z = _lowest_clear_height(rig, scene, candidates, lying, [])
    final_rotations, final_root = lying(np.array([lie_z]))

    turn = smoothstep((u - 0.1) / 0.65)
    recline = (np.pi / 2) * smoothstep((u - 0.25) / 0.75)
    rotations = rig.base(frames)
    rotations[:, 0] = rig.root_rotation(start_yaw + turn * (end_yaw - start_yaw), pitch=-recline)
    first, second = u < 0.45, u >= 0.45
    seated_legs = seated_rotations[legs]
    w1 = smoothstep(u[first] / 0.45)
    rotations[np.ix_(first, legs)] = slerp(np.broadcast_to(seated_legs, (first.sum(), len(legs), 4)),
                                           np.broadcast_to(lifted[0, legs], (first.sum(), len(legs), 4)),
                                           np.broadcast_to(w1[:, None], (first.sum(), len(legs))))
    w2 = smoothstep((u[second] - 0.45) / 0.55)
    rotations[np.ix_(second, legs)] = slerp(np.broadcast_to(lifted[0, legs], (second.sum(), len(legs), 4)),
                                            np.broadcast_to(straight[0, legs], (second.sum(), len(legs), 4)),
                                            np.broadcast_to(w2[:, None], (second.sum(), len(legs))))
    rotations[:, arms] = slerp(np.broadcast_to(seated_rotations[arms], (frames, len(arms), 4)),
                               np.broadcast_to(final_rotations[0, arms], (frames, len(arms), 4)),
                               np.broadcast_to(smoothstep(u)[:, None], (frames, len(arms))))
    slide = smoothstep((u - 0.15) / 0.85)[:, None]
    xy = seated_root[:2] + slide * (final_root[0, :2] - seated_root[:2])
    rise = np.sin(np.pi * np.clip((u - 0.1) / 0.6, 0, 1)) * 0.08
    z = seated_root[2] + smoothstep(u) * (lie_z - seated_root[2]) + rise
    return rotations, np.column_stack([xy, z])


def idle(rig, rotations, root, seconds, fps, rng):
    """Return a hold of a pose with breathing and slow head motion, (T, J, 4) and (T, 3)."""
    frames = max(1, int(round(seconds * fps)))
    t = np.arange(frames) / fps
    held = np.repeat(np.asarray(rotations, dtype=np.float64)[None], frames, axis=0)
    phase = rng.uniform(0, 2 * np.pi, 2)
    ramp = smoothstep(t / 0.5)
    rig.rotate(held, "Spine1", X_AXIS, ramp * 0.015 * np.sin(2 * np.pi * 0.25 * t + phase[0]))
    rig.rotate(held, "Head", Z_AXIS, ramp * 0.12 * np.sin(2 * np.pi * 0.11 * t + phase[1]))
    return held, np.repeat(np.asarray(root, dtype=np.float64)[None], frames, axis=0)


def _feet_at(stand_xy, facing):
    yaw = float(yaw_of(facing))
    return np.stack([foot_target(side, np.asarray(stand_xy), yaw, 0.0) for side in SIDES])


def seat_motion(body, scene, obj, kind, start: State, fps, rng, where, walk_path=None, seated_start=False):
    """Return the clips of a sit or lie order: [locomotion approach, seat], or [seat] when starting seated.

    Parameters
    ----------
    body : BodyModel
    scene : SceneGrid
    obj : ObjectInfo
        The seat, its affordance listing ``kind``.
    kind : {"sit", "lie"}
    start : State
    fps : float
    rng : numpy.random.Generator
    where : str
        Names the order in errors.
    walk_path : callable, optional
        ``walk_path(start_xy, goal_xy) -> (k, 2)`` path on the walkable grid.
    seated_start : bool
        Start already seated (a plot's opening ``sit``): no approach, no transition shown.

    Returns
    -------
    list of (generator name, Motion)
    """
    rig = rig_for(body)
    if obj.affordance is None or kind not in obj.affordance.get("kinds", ()):
        raise MotionError(f"{obj.prim_path} cannot be used to {kind} on (affordances: "
                          f"{None if obj.affordance is None else obj.affordance.get('kinds')})", where=where)
    layout = seat_layout(obj, scene, kind, rng, float(np.ptp(body.rest_vertices[:, 2])))
    if kind == "sit":
        layout = knees_past_edge(layout, rig)
    clips = []
    if seated_start:
        feet = _feet_at(layout["stand_xy"], layout["facing"])
    else:
        options = layout.get("candidates", [layout])
        errors = []
        for option in options:
            candidate = {**layout, **option}
            try:
                point = approach_point(scene, candidate, rng, where, start.xy, obj.prim_path)
            except MotionError as error:
                errors.append(error)
                continue
            layout = candidate
            break
        else:
            raise errors[0]
        path = walk_path(start.xy, point)
        approach = walk(body, start, np.vstack([path, layout["stand_xy"]]), fps, rng,
                        final_yaw=float(yaw_of(layout["facing"])))
        clips.append(("locomotion", approach))
        feet = approach.end_state.feet
    down_r, down_t = sit_down(rig, scene, layout, feet, fps)
    if kind == "lie":
        lie_r, lie_t = lie_down(rig, scene, layout, down_r[-1], down_t[-1], fps)
        down_r, down_t = np.concatenate([down_r, lie_r]), np.concatenate([down_t, lie_t])
    hold_r, hold_t = idle(rig, down_r[-1], down_t[-1], HOLD_S, fps, rng)
    if seated_start:
        rotations, root = hold_r, hold_t
    else:
        rotations, root = np.concatenate([down_r, hold_r]), np.concatenate([down_t, hold_t])
    seated = Seated(kind, obj.prim_path, np.asarray(layout["stand_xy"]), np.asarray(layout["facing"]), feet,
                    down_r.astype(np.float32), down_t.astype(np.float32))
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(layout["facing"]),
                None if kind == "lie" else feet, seated)
    check = {"kind": "seat", "frame": len(root) - 1, "prim_path": obj.prim_path, "seat": kind,
             "height_m": layout["height_m"], "surface": layout["surface"]}
    clips.append(("seat", Motion(fps, root, rotations, end_state=end, checks=[check])))
    return clips


def rise(rig, seated_rotations, seated_root, stand_xy, yaw, feet_anchors, fps):
    """Return (rotations, root) of rising from a seat to standing at ``stand_xy``, feet planted.

    Not the sit-down played backwards: the trunk first leans forward over the knees while
    the hands push on the thighs, the hips slide forward over the feet (weight onto them),
    and only then do the hips rise, the trunk straightening on the way up.

    Parameters
    ----------
    seated_rotations : (J, 4) float
        The seated pose it starts from (blended in over the first frames).
    seated_root : (3,) float
        Seated hips position, metres.
    stand_xy : (2,) float
    yaw : float
    feet_anchors : (2, 3) float
        Planted (left, right) anchors ``(x, y, yaw)``.
    """
    frames = int(round(STAND_UP_S * fps))
    u = np.arange(1, frames + 1) / frames
    seated_root = np.asarray(seated_root, dtype=np.float64)
    lean = STAND_UP_LEAN * np.sin(np.pi * np.clip(u / 0.8, 0.0, 1.0)) ** 1.3
    xy = seated_root[:2] + smoothstep(u / 0.6)[:, None] * (np.asarray(stand_xy, dtype=np.float64) - seated_root[:2])
    z = seated_root[2] + smoothstep((u - 0.3) / 0.6) * (rig.standing_hips_z - seated_root[2])
    pushing = 1.0 - smoothstep((u - 0.35) / 0.35)
    rotations, root = _seated_frames(rig, xy, np.full(frames, yaw), z, lean, rig.planted_feet(feet_anchors, frames),
                                     pushing)
    blend = smoothstep(np.arange(1, 9) / 8)
    rotations[:8] = slerp(np.broadcast_to(seated_rotations, (8,) + rotations.shape[1:]), rotations[:8],
                          np.broadcast_to(blend[:, None], (8, rotations.shape[1])))
    return rotations, root


def stand_up(body, start: State, fps, rng, where) -> Motion:
    """Return standing up from a seat or bed, then a short hold.

    From a seat: :func:`rise`. From a bed: the lie-down played backwards and quicker (sitting
    up on the mattress edge with the legs swinging down), then :func:`rise`.
    """
    if start.seated is None:
        raise MotionError("a stand order needs the character to be sitting or lying first", where=where)
    rig = rig_for(body)
    seated = start.seated
    yaw = float(yaw_of(seated.facing))
    parts_r, parts_t = [], []
    sit_rotations, sit_root = np.asarray(start.rotations, dtype=np.float64), np.asarray(start.root, dtype=np.float64)
    if seated.kind == "lie":
        lying = int(round(LIE_DOWN_S * fps))
        way_r = seated.down_rotations[-lying:][::-1].astype(np.float64)
        way_t = seated.down_translation[-lying:][::-1].astype(np.float64)
        frames = int(round(SIT_UP_S * fps))
        at = np.linspace(0.0, 1.0, frames) ** 0.8 * (lying - 1)
        low = np.floor(at).astype(int)
        high = np.minimum(low + 1, lying - 1)
        weight = at - low
        up_r = slerp(way_r[low], way_r[high], np.broadcast_to(weight[:, None], (frames, way_r.shape[1])))
        up_t = way_t[low] + weight[:, None] * (way_t[high] - way_t[low])
        blend = smoothstep(np.arange(1, 9) / 8)
        up_r[:8] = slerp(np.broadcast_to(sit_rotations, (8,) + up_r.shape[1:]), up_r[:8],
                         np.broadcast_to(blend[:, None], (8, up_r.shape[1])))
        parts_r.append(up_r)
        parts_t.append(up_t)
        sit_rotations, sit_root = up_r[-1], up_t[-1]
    rise_r, rise_t = rise(rig, sit_rotations, sit_root, seated.stand_xy, yaw, seated.feet, fps)
    hold_r, hold_t = idle(rig, rise_r[-1], rise_t[-1], 0.3, fps, rng)
    rotations = np.concatenate(parts_r + [rise_r, hold_r])
    root = np.concatenate(parts_t + [rise_t, hold_t])
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(seated.facing),
                np.asarray(seated.feet), None)
    return Motion(fps, root, rotations, end_state=end)
