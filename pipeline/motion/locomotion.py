"""Reference locomotion (paper: GAMMA): a footstep-planned procedural walk along a grid path.

The pelvis follows the path with speed ramps at start and stop; the body turns on the
spot first when the path leaves at a sharp angle to its facing, and at the end when a
final facing is asked for. Footfalls alternate every ``STEP_PERIOD_S``; each foot lands
where the pelvis will be at its mid-stance, offset sideways, so stride follows speed.
A planted foot's anchor never moves (zero sliding): it rolls over the heel after heel
strike and over the ball before toe-off; swing feet follow a lifted arc. Legs are solved
by two-bone IK with forward knee poles; the hips height is capped by leg reach (which
gives the pelvis its bob), the pelvis sways over the stance foot, arms swing against the
legs, the trunk counter-twists and leans into curves, and the head looks ahead.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter1d

from pipeline.body.quaternion import slerp, smoothstep
from pipeline.motion.pose import STANCE_HALF_WIDTH_M, SIDES, X_AXIS, Y_AXIS, Z_AXIS, facing_of, rig_for, yaw_of
from pipeline.motion.types import Motion, State

#: Time between successive footfalls (left, right, left ...), seconds.
STEP_PERIOD_S = 0.53
#: Swing duration as a fraction of the step period (the rest of a stride is stance).
SWING_FRACTION = 0.8
#: Path direction change beyond which the body first turns on the spot, radians.
TURN_ON_SPOT_RAD = np.radians(60)
WALK_HALF_WIDTH_M = 0.085
TOE_OUT_RAD = 0.08
RAMP_UP_S, RAMP_DOWN_S = 0.9, 1.1
BLEND_IN_FRAMES = 10


def wrap(angle):
    """Return angles wrapped to (-pi, pi]."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def _arc_length(path):
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])


def _point_at(path, cumulative, s):
    s = np.clip(s, 0.0, cumulative[-1])
    return np.column_stack([np.interp(s, cumulative, path[:, 0]), np.interp(s, cumulative, path[:, 1])])


def _turn_duration(angle):
    return 0.45 + 1.1 * abs(float(angle)) / np.pi


def _pelvis_plan(start_xy, start_yaw, path, fps, speed, final_yaw):
    """Return per-frame pelvis xy (T,2), yaw (T,), speed fraction (T,), and the frame it stops."""
    dt = 1.0 / fps
    cumulative = _arc_length(path)
    length = cumulative[-1]
    xy_parts, yaw_parts, speed_parts = [], [], []
    yaw_now = start_yaw
    if length > 0.05:
        ahead = _point_at(path, cumulative, np.array([min(0.4, length)]))[0]
        path_yaw = yaw_of(ahead - start_xy)
        turn = wrap(path_yaw - yaw_now)
        if abs(turn) > TURN_ON_SPOT_RAD:
            frames = int(np.ceil(_turn_duration(turn) * fps))
            u = smoothstep(np.arange(1, frames + 1) / frames)
            xy_parts.append(np.repeat(start_xy[None], frames, axis=0))
            yaw_parts.append(yaw_now + turn * u)
            speed_parts.append(np.zeros(frames))
            yaw_now = yaw_now + turn
        if length < speed * (RAMP_UP_S + RAMP_DOWN_S) / 2:
            speed = 2 * length / (RAMP_UP_S + RAMP_DOWN_S)
        duration = length / speed + (RAMP_UP_S + RAMP_DOWN_S) / 2
        frames = int(np.ceil(duration * fps))
        t = np.arange(1, frames + 1) * dt
        profile = smoothstep(t / RAMP_UP_S) * smoothstep((duration - t) / RAMP_DOWN_S)
        s = np.cumsum(profile)
        s = s / s[-1] * length
        xy = _point_at(path, cumulative, s)
        look = _point_at(path, cumulative, s + 0.35) - xy
        heading = yaw_of(look)
        # Near the end the look-ahead collapses: hold the last well-defined heading.
        defined = np.linalg.norm(look, axis=1) > 0.05
        if defined.any():
            last = np.flatnonzero(defined)[-1]
            heading[last + 1:] = heading[last]
        else:
            heading[:] = yaw_now
        heading = yaw_now + np.unwrap(np.concatenate([[0.0], wrap(heading - yaw_now)]))[1:]
        xy_parts.append(xy)
        yaw_parts.append(heading)
        speed_parts.append(profile)
        yaw_now = heading[-1]
    if final_yaw is not None:
        turn = wrap(final_yaw - yaw_now)
        if abs(turn) > np.radians(3):
            frames = int(np.ceil(_turn_duration(turn) * fps))
            u = smoothstep(np.arange(1, frames + 1) / frames)
            last_xy = xy_parts[-1][-1] if xy_parts else start_xy
            xy_parts.append(np.repeat(last_xy[None], frames, axis=0))
            yaw_parts.append(yaw_now + turn * u)
            speed_parts.append(np.zeros(frames))
    stop = 1 + sum(len(p) for p in xy_parts)
    tail = int(np.ceil((2.4 * STEP_PERIOD_S + 0.4) * fps))
    last_xy = xy_parts[-1][-1] if xy_parts else start_xy
    last_yaw = yaw_parts[-1][-1] if yaw_parts else start_yaw
    xy = np.vstack([start_xy[None]] + xy_parts + [np.repeat(last_xy[None], tail, axis=0)])
    yaw = np.concatenate([[start_yaw]] + yaw_parts + [np.full(tail, last_yaw)])
    speed_fraction = np.concatenate([[0.0]] + speed_parts + [np.zeros(tail)])
    sigma = 0.12 * fps
    yaw = gaussian_filter1d(yaw, sigma, mode="nearest")
    return xy, yaw, speed_fraction, stop


def foot_target(side, xy, yaw, walking):
    """Return a foot anchor ``(x, y, yaw)`` beside pelvis ``xy`` (2,) for body ``yaw``; ``walking`` in [0, 1] narrows the stance."""
    sign = 1.0 if side == "Left" else -1.0
    half_width = STANCE_HALF_WIDTH_M + (WALK_HALF_WIDTH_M - STANCE_HALF_WIDTH_M) * walking
    left = np.array([np.cos(yaw), np.sin(yaw)])
    position = xy + sign * half_width * left
    return np.array([position[0], position[1], yaw + sign * TOE_OUT_RAD])


def _moved(a, b):
    return np.linalg.norm(a[:2] - b[:2]) > 0.015 or abs(wrap(a[2] - b[2])) > np.radians(4)


def plan_feet(start_feet, xy, yaw, speed_fraction, stop, fps):
    """Return per-frame foot anchors, pitch and lift for both feet, and the clip length.

    Parameters
    ----------
    start_feet : (2, 3) float
        Left and right anchors ``(x, y, yaw)`` planted at frame 0.
    xy, yaw, speed_fraction : (T,) arrays from the pelvis plan
    stop : int
        Frame after which the pelvis no longer moves.
    fps : float

    Returns
    -------
    feet : dict
        ``{side: (anchor (T', 3), pitch (T',), lift (T',), stance (T',) bool)}``.
    frames : int
        T' (the plan ends once both feet stand at the final pose).
    """
    total = len(xy)
    period = STEP_PERIOD_S * fps
    plants = {side: [(np.asarray(start_feet[k], dtype=np.float64), -np.inf, None)] for k, side in enumerate(SIDES)}
    finals = {side: foot_target(side, xy[-1], yaw[-1], 0.0) for side in SIDES}

    def target(side, land):
        at = int(min(total - 1, round(land + 0.6 * period)))
        return foot_target(side, xy[at], yaw[at], speed_fraction[at])

    first_land = SWING_FRACTION * period + 0.1 * fps
    gaps = [np.linalg.norm(target(side, first_land)[:2] - plants[side][-1][0][:2]) for side in SIDES]
    order = (0, 1) if gaps[0] >= gaps[1] else (1, 0)
    step, end = 0, 0
    while True:
        side = SIDES[order[step % 2]]
        land = first_land + step * period
        lift = land - SWING_FRACTION * period
        if land >= total - 1:
            break
        anchor = target(side, land)
        if _moved(anchor, plants[side][-1][0]):
            plants[side].append((anchor, land, lift))
            end = land
        step += 1
        settled = all(not _moved(plants[s][-1][0], finals[s]) for s in SIDES)
        if lift > stop and settled:
            break
    frames = int(min(total, np.ceil(max(end, stop) + 0.4 * fps)))
    t = np.arange(frames, dtype=np.float64)
    feet = {}
    for side in SIDES:
        anchor = np.zeros((frames, 3))
        pitch = np.zeros(frames)
        lift_height = np.zeros(frames)
        stance = np.ones(frames, dtype=bool)
        chain = plants[side]
        anchor[:] = chain[0][0]
        for (previous, _, _), (current, land, lift) in zip(chain[:-1], chain[1:]):
            step_length = np.linalg.norm(current[:2] - previous[:2])
            scale = min(1.0, step_length / 0.55)
            heel_strike, toe_off = 0.28 * scale, 0.5 * scale
            swing = (t >= lift) & (t < land)
            u = (t[swing] - lift) / (land - lift)
            ease = u ** 3 * (10 - 15 * u + 6 * u ** 2)
            anchor[swing, :2] = previous[:2] + ease[:, None] * (current[:2] - previous[:2])
            anchor[swing, 2] = previous[2] + ease * wrap(current[2] - previous[2])
            pitch[swing] = -toe_off + (heel_strike + toe_off) * smoothstep(1.4 * u - 0.2)
            lift_height[swing] = (0.02 + 0.06 * scale) * np.sin(np.pi * u) ** 1.5 * (1 - 0.25 * u)
            stance[swing] = False
            after = t >= land
            anchor[after] = current
            rocker = after & (t < land + 0.14 * fps)
            pitch[rocker] = heel_strike * (1 - smoothstep((t[rocker] - land) / (0.14 * fps)))
            before = (t >= lift - 0.24 * fps) & (t < lift)
            pitch[before] = np.minimum(pitch[before], -toe_off * smoothstep((t[before] - (lift - 0.24 * fps)) / (0.24 * fps)))
        feet[side] = (anchor, pitch, lift_height, stance)
    return feet, frames


def walk(body, start: State, path, fps: float, rng: np.random.Generator, final_yaw: float | None = None,
         speed_mps: float | None = None) -> Motion:
    """Return a walk along ``path`` from ``start``, ending standing still.

    Parameters
    ----------
    body : BodyModel
    start : State
        The previous clip's last frame; its planted feet are kept.
    path : (k, 2) float
        Waypoints, metres; the first should be at the start.
    fps : float
    rng : numpy.random.Generator
        Draws the cruising speed (1.05-1.3 m/s) unless ``speed_mps`` is given.
    final_yaw : float, optional
        Facing at the end (turns on the spot after arriving), radians.

    Returns
    -------
    Motion
        ``end_state`` set; no segments (the caller records them).
    """
    rig = rig_for(body)
    speed = float(speed_mps if speed_mps is not None else rng.uniform(1.05, 1.3))
    path = np.vstack([start.xy[None], np.asarray(path, dtype=np.float64).reshape(-1, 2)])
    keep = np.concatenate([[True], np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-6])
    path = path[keep]
    start_yaw = float(yaw_of(start.facing))
    xy, yaw, speed_fraction, stop = _pelvis_plan(start.xy, start_yaw, path, fps, speed, final_yaw)
    start_feet = start.feet if start.feet is not None else np.stack(
        [foot_target(side, start.xy, start_yaw, 0.0) for side in SIDES])
    plan, frames = plan_feet(start_feet, xy, yaw, speed_fraction, stop, fps)
    xy, yaw, speed_fraction = xy[:frames], yaw[:frames], speed_fraction[:frames]
    rotations, root = animate_body(rig, xy, yaw, speed_fraction, plan, fps, start)
    end_feet = np.stack([plan[side][0][-1] for side in SIDES])
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), facing_of(yaw[-1]), end_feet)
    checks = [{"kind": "goal", "frame": frames - 1, "xy": path[-1].copy()}]
    return Motion(fps, root, rotations, end_state=end, checks=checks)


def animate_body(rig, xy, yaw, speed_fraction, plan, fps, start: State | None = None):
    """Return (rotations (T, J, 4), root (T, 3)) of a body following a pelvis and foot plan.

    Parameters
    ----------
    rig : Rig
    xy : (T, 2) float
        Pelvis path, metres.
    yaw : (T,) float
        Body yaw, radians.
    speed_fraction : (T,) float
        0 standing .. 1 cruising; scales lean, arm swing and sway.
    plan : dict
        ``{side: (anchor, pitch, lift, stance)}`` from :func:`plan_feet`.
    start : State, optional
        Blended in over the first ``BLEND_IN_FRAMES`` frames (upper body and hips height).
    """
    frames = len(xy)
    feet = {side: rig.foot_world(side, plan[side][0], plan[side][1], plan[side][2]) for side in SIDES}
    forward = np.column_stack([facing_of(yaw), np.zeros(frames)])
    left_vector = np.column_stack([np.cos(yaw), np.sin(yaw)])
    ankle_left, ankle_right = feet["Left"][0], feet["Right"][0]
    stride = np.sum((ankle_left - ankle_right) * forward, axis=1)
    walking = gaussian_filter1d(speed_fraction, 0.1 * fps, mode="nearest")

    # Sway the pelvis over the stance foot.
    weights = np.column_stack([plan[s][3] for s in SIDES]).astype(np.float64)
    weights = gaussian_filter1d(weights, 0.06 * fps, axis=0, mode="nearest") + 1e-3
    support = (weights[:, :1] * ankle_left[:, :2] + weights[:, 1:] * ankle_right[:, :2]) / weights.sum(axis=1, keepdims=True)
    lateral = np.clip(np.sum((support - xy) * left_vector, axis=1), -0.12, 0.12)
    sway = gaussian_filter1d(0.3 * lateral, 0.08 * fps, mode="nearest")
    root_xy = xy + sway[:, None] * left_vector

    yaw_rate = np.gradient(np.unwrap(yaw)) * fps
    twist = -0.16 * stride
    hips_rotation = rig.root_rotation(yaw + twist, pitch=0.05 * walking, roll=-0.4 * sway)
    nominal = rig.hips_height - 0.012 - 0.02 * walking
    cap = np.minimum(*(rig.max_hip_height(side, root_xy, hips_rotation, feet[side][0]) for side in SIDES))
    height = np.minimum(gaussian_filter1d(np.minimum(nominal, cap - 0.004), 0.05 * fps, mode="nearest"), cap)
    root = np.column_stack([root_xy, height])

    rotations = rig.base(frames)
    rotations[:, 0] = hips_rotation
    for name, share in (("Spine", 0.3), ("Spine1", 0.35), ("Spine2", 0.35)):
        rig.rotate(rotations, name, Z_AXIS, -1.6 * twist * share)
        rig.rotate(rotations, name, Y_AXIS, np.clip(0.05 * yaw_rate * walking, -0.08, 0.08) * share)
        rig.rotate(rotations, name, X_AXIS, -0.02 * walking * share)
    breathing = 0.012 * np.sin(2 * np.pi * 0.25 * np.arange(frames) / fps)
    rig.rotate(rotations, "Spine1", X_AXIS, breathing)
    ahead = np.clip(wrap(np.concatenate([yaw[int(0.5 * fps):], np.full(int(0.5 * fps), yaw[-1])])[:frames] - yaw), -0.5, 0.5)
    rig.rotate(rotations, "Neck", Z_AXIS, 0.4 * ahead)
    rig.rotate(rotations, "Head", Z_AXIS, 0.6 * ahead)
    rig.rotate(rotations, "Head", X_AXIS, 0.06 * walking)
    for side, sign in (("Left", -1.0), ("Right", 1.0)):
        swing = np.clip(sign * 0.65 * stride, -0.35, 0.35)
        rig.rotate(rotations, f"{side}Arm", X_AXIS, -swing)
        rig.rotate(rotations, f"{side}ForeArm", X_AXIS, -(0.12 * walking + 0.35 * np.maximum(swing, 0)))

    if start is not None:
        blend = smoothstep(np.arange(1, min(BLEND_IN_FRAMES, frames) + 1) / BLEND_IN_FRAMES)
        count = len(blend)
        legs = {rig.joint(f"{s}{part}") for s in SIDES for part in ("UpLeg", "Leg", "Foot", "ToeBase")}
        upper = [j for j in range(rotations.shape[1]) if j not in legs and j != 0]
        previous = np.asarray(start.rotations, dtype=np.float64)
        rotations[:count, upper] = slerp(np.broadcast_to(previous[upper], (count, len(upper), 4)),
                                         rotations[:count, upper], np.broadcast_to(blend[:, None], (count, len(upper))))
        root[:count, 2] = np.minimum(start.root[2] + blend * (root[:count, 2] - start.root[2]), cap[:count])
    rotations = rig.solve_legs(rotations, root, feet)
    return rotations.astype(np.float32), root.astype(np.float32)
