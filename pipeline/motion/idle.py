"""Standing still like a person: weight shifts, breathing and glances while waiting.

A character told to stay (or waiting for another) does not freeze: its pelvis drifts from
one foot to the other and back over several seconds (the hip dropping on the unloaded
side), the chest rises and falls with breathing, and the head glances about at random
moments. The feet stay planted (the legs are solved to them), the clip eases in from and
back to the pose it started in, and everything is drawn from the caller's generator, so
a seed gives the same idle.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply, smoothstep
from pipeline.motion.pose import X_AXIS, Z_AXIS, facing_of, yaw_of

#: Weight shift: sideways pelvis travel (metres, either way) and its period range (seconds).
SHIFT_M, SHIFT_PERIOD_S = 0.025, (5.0, 8.0)
#: Breathing: chest pitch amplitude (radians) and rate (Hz).
BREATH_RAD, BREATH_HZ = 0.015, 0.25
#: Glances: the head turns to a new yaw (at most this, radians) every few seconds.
GLANCE_RAD, GLANCE_EVERY_S = 0.35, (1.8, 4.0)
#: Seconds to ease in from and back to the starting pose.
EASE_S = 0.6


def _glances(t, rng) -> np.ndarray:
    """Return head yaw (T,) radians: holds between random glances, smooth turns of 0.4 s."""
    times, angles, now = [0.0], [0.0], 0.0
    while now < t[-1]:
        now += rng.uniform(*GLANCE_EVERY_S)
        times.append(now)
        angles.append(rng.uniform(-GLANCE_RAD, GLANCE_RAD))
    yaw = np.zeros(len(t))
    for start, before, after in zip(times[1:], angles[:-1], angles[1:]):
        yaw = np.where(t >= start, before + (after - before) * smoothstep((t - start) / 0.4), yaw)
    return yaw


def standing_idle(rig, state, frames: int, fps: float, rng) -> tuple[np.ndarray, np.ndarray]:
    """Return ``frames`` of waiting on the spot from a standing ``state``: (rotations (T, J, 4), root (T, 3)).

    Parameters
    ----------
    rig : Rig
    state : State
        Standing, ``feet`` planted (2, 3) ``(x, y, yaw)``.
    frames : int
    fps : float
    rng : numpy.random.Generator
        Draws the shift's period and phase, the breathing phase and the glances.
    """
    t = np.arange(frames) / fps
    total = (frames - 1) / fps
    ease = smoothstep(t / EASE_S) * smoothstep((total - t) / EASE_S)
    period = rng.uniform(*SHIFT_PERIOD_S)
    phase, breath_phase = rng.uniform(0, 2 * np.pi, 2)
    # Start from where the weight is and drift: the shift is 0 at both ends by the ease.
    shift = SHIFT_M * np.sin(2 * np.pi * t / period + phase) * ease
    yaw = float(yaw_of(state.facing))
    left = np.array([np.cos(yaw), np.sin(yaw)])
    rotations = np.repeat(np.asarray(state.rotations, dtype=np.float64)[None], frames, axis=0)
    root = np.repeat(np.asarray(state.root, dtype=np.float64)[None], frames, axis=0)
    root[:, :2] += shift[:, None] * left
    # The pelvis tilts down on the unloaded side (about the body's forward axis, in the world).
    forward = np.append(facing_of(yaw), 0.0)
    tilt = axis_angle_to_quat(forward[None] * (1.2 * shift)[:, None])
    rotations[:, 0] = quat_multiply(tilt, rotations[:, 0])
    rig.rotate(rotations, "Spine", Z_AXIS, 0.8 * shift)
    rig.rotate(rotations, "Spine1", X_AXIS, ease * BREATH_RAD * np.sin(2 * np.pi * BREATH_HZ * t + breath_phase))
    glance = ease * _glances(t, rng)
    rig.rotate(rotations, "Neck", Z_AXIS, 0.4 * glance)
    rig.rotate(rotations, "Head", Z_AXIS, 0.6 * glance)
    feet = rig.planted_feet(state.feet, frames)
    cap = np.min([rig.max_hip_height(side, root[:, :2], rotations[:, 0], feet[side][0]) for side in feet], axis=0)
    root[:, 2] = np.minimum(root[:, 2], cap)
    return rig.solve_legs(rotations, root, feet), root

