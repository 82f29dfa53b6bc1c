"""Reference locomotion (paper: GAMMA): a footstep-planned procedural walk along a grid path,
shaped by motion capture.

The path is rounded along its length (``rounded_path``) and timed (``timed_path``): speeding
up from standing, slowing down for sharp bends (``CURVE_ACCELERATION_MPS2``) and to stop. A
start that leaves at a sharp angle to the facing turns its excess standing (stepping round),
the rest over the first steps; a final facing is turned into over the last steps and then
standing. The plot's pace scales the character's ordinary speed (``paced_gait``: past the
walk-run transition it runs, else clamped to what a walk can do); stride length grows with
speed and leg length as in human walking (``stride_length``), so cadence does too, and the
slower the walk the longer each foot stays on the floor (``SWING_FRACTION``). Each foot lands
where the pelvis will be early in its stance (``LAND_AHEAD_STEPS``), offset sideways, but never
further ahead than the leg reaches, nearer while speeding up (``ACCELERATION_PLACEMENT``), and sooner where the stance
foot would fall too far behind (``MAX_TRAIL_BEHIND_LEG``): the first step of a start is a full
one, and the last steps of a stop shorten until the feet stand together. A planted foot's
anchor never moves (zero sliding): it rolls over the heel after heel strike and onto the toe
tips before toe-off (harder where the trailing leg would not reach); swing feet follow the mocap
cycle's ankle path (rise, progress and pitch over the swing, ``SWING_*``). Stance phase runs
from gait events (own heel strike, the other's, own toe-off), so irregular steps keep the
curves in step. The hips height is chosen so that the leading stance knee follows the mocap
stance knee curve (``STANCE_KNEE_DEG``: nearly straight at heel strike, loading flexion,
extension in mid-stance) within the legs' reach; legs are solved by two-bone IK with forward
knee poles. The pelvis sways over the stance foot and drops on the swing side, arms swing
against the legs, the trunk counter-twists and leans into curves, more so the faster the walk
(``STYLE_SPEED_MPS``); where the head looks is ``pipeline.motion.gaze``'s. A tiptoe
(``TIPTOE_*``) keeps its heels up through every stance; a run (``RUN_*``) stands a third of
each stride, flies between footfalls (``flown``) and bends its knees and elbows more.

The ``STANCE_*`` and ``SWING_*`` tables are sampled from ``humanoid3d_walk.txt``, the ``RUN_*``
ones from ``humanoid3d_run.txt`` (pybullet wheel, zlib licence; ``pipeline.motion.mocap``);
``tests/motion/test_gait.py`` checks them against the clips.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from pipeline.body.quaternion import quat_to_matrix, slerp, smoothstep
from pipeline.errors import MotionError
from pipeline.motion.pose import (MAX_LEG_STRETCH, STAND_KNEE_RAD, STANCE_HALF_WIDTH_M, SIDES, X_AXIS, Y_AXIS,
                                  Z_AXIS, facing_of, rig_for, yaw_of)
from pipeline.motion.types import Motion, State

#: Stride length from speed and leg length by the walk ratio (step length over cadence, m per
#: step/min): constant in adults over a wide range of speeds, from about 1 m/s to fast walking
#: (Sekiya & Nagasaki 1998; Murakami & Otaka 2017, J Phys Ther Sci 29:722, who find it rising below
#: ~62 m/min), about 0.0064 at 1.7 m stature and in proportion to body size; the hip-ankle leg is
#: ~0.485 of stature. Step length s = WR c and speed v = s c / 60 give c = sqrt(60 v / WR) and a
#: stride of 2 sqrt(60 v WR): 1.0 m/s ~97 steps/min, 1.3 m/s ~110, 1.8 m/s ~130 at 1.7 m
#: (people: ~100-115 at 1.0-1.3 m/s, 120-135 brisk, the walk-run transition at ~140; the mocap
#: walker's 0.94 m/s, 1.24 m stride at a 0.83 m leg is this law within 3%). Below
#: ``SLOW_WALK_MPS`` the ratio rises as (``SLOW_WALK_MPS`` / v) ** ``SLOW_WALK_RATIO_EXPONENT``
#: (slow walkers lengthen their steps relative to cadence: fewer, longer steps).
WALK_RATIO_PER_LEG = 0.0064 / (0.485 * 1.7)
SLOW_WALK_MPS, SLOW_WALK_RATIO_EXPONENT = 1.03, 0.25
GRAVITY = 9.81
#: Swing duration as a fraction of the step period (the rest of a stride is stance) at walking
#: speeds (m/s): toe-off at 60% of the stride from a stepping pace (0.8 m/s) to an ordinary walk
#: (the mocap's), people stay on the floor longer the slower they walk (stance ~65-68% of the stride
#: at 0.5 m/s, ~55% at 2 m/s). Shorter swings at 0.8 m/s raised the skate of turns on the spot.
SWING_SPEED_MPS, SWING_FRACTION = np.array([0.5, 0.8, 1.3, 2.0]), np.array([0.65, 0.8, 0.8, 0.9])
#: Cruising speeds drawn for an ordinary walk (pace 1), m/s.
ORDINARY_SPEED_MPS = (1.05, 1.3)
#: The fastest walk as a Froude number (speed^2 / (g x leg)): a walk asked faster, short of the
#: walk-run transition (``RUN_FROUDE``, where people break into a run), is clamped to this brisk walk
#: (1.77-1.88 m/s for the preset bodies' legs, where the gait figures meet the issue's targets);
#: past the transition it runs (``paced_gait``).
MAX_WALK_FROUDE = 0.4
#: The slowest walk played, m/s.
MIN_WALK_MPS = 0.3
#: A pace whose speed is clamped by more than this share of the asked speed is reported (``pace`` check).
PACE_REPORT_SHARE = 0.1
#: The upper body's walking style by cruising speed (m/s): arm swing amplitude at the shoulder,
#: pelvis rotation per metre of the feet's fore-aft separation (the thorax turns against it,
#: ``THORAX_COUNTER``), elbow flexion and forward lean, radians. The faster people walk, the more
#: they swing their arms, rotate the trunk, bend the elbows and lean into it; over the ordinary
#: speeds (1.05-1.3 m/s) the style is the one the gait figures were tuned with.
STYLE_SPEED_MPS = np.array([0.5, 1.05, 1.3, 2.0])
ARM_SWING_RAD = np.array([0.15, 0.35, 0.35, 0.55])
PELVIS_TWIST_PER_M = np.array([0.12, 0.16, 0.16, 0.19])
ELBOW_FLEXION_RAD = np.array([0.10, 0.12, 0.12, 0.50])
LEAN_RAD = np.array([0.03, 0.05, 0.05, 0.09])
THORAX_COUNTER = 1.6
#: Pelvic list (roll, radians) per metre of the pelvis's sway over the stance foot: the pelvis drops
#: on the swing side (mocap: the swing hip ~1.3 cm below the stance hip mid-stance, ~4 deg), which
#: lowers the pelvis at mid-stance and raises it at heel strike (the landing hip is the low one).
LIST_PER_SWAY = 2.2
#: The slowest speed (fraction of cruising) whose cadence the first and last steps take.
MIN_CADENCE_SPEED_FRACTION = 0.6
#: Mocap stance, stride phase 0 (heel strike) .. 0.6 (toe-off) every 0.05: knee flexion and
#: foot pitch (degrees, toes up +) of the stance foot.
STANCE_PHASE = np.linspace(0.0, 0.6, 13)
STANCE_KNEE_DEG = np.array([3.4, 13.7, 20.5, 22.6, 20.6, 17.3, 14.4, 13.2, 12.3, 11.9, 14.4, 21.9, 38.7])
STANCE_PITCH_DEG = np.array([19.2, 9.9, 1.9, 0.7, 0.2, -0.3, -0.8, -1.8, -3.1, -5.9, -10.7, -21.4, -40.6])
#: Mocap swing, toe-off (0) .. heel strike (1) every 0.1: ankle rise above its flat height
#: (fraction of leg length), progress from the old to the new footprint, foot pitch (degrees).
SWING_PHASE = np.linspace(0.0, 1.0, 11)
SWING_RISE = np.array([0.1245, 0.1856, 0.2298, 0.2458, 0.2316, 0.1857, 0.121, 0.064, 0.0327, 0.0308, 0.0285])
SWING_PROGRESS = np.array([0.0, 0.059, 0.145, 0.238, 0.337, 0.445, 0.567, 0.701, 0.831, 0.937, 1.0])
SWING_PITCH_DEG = np.array([-40.6, -59.6, -78.0, -79.9, -68.0, -48.3, -29.4, -15.4, -0.4, 12.9, 19.2])
#: A swing foot that points its toes down (more than ``SWING_TOES_DOWN_RAD``: fully) keeps its toes
#: clear of the floor by the height they would gain rising this steeply from its last footprint
#: (height per horizontal travel), at least ``SWING_LIFT_OFF_M`` from its first swing frame and up
#: to ``SWING_CLEARANCE_M``: it leaves the floor at toe-off and does not skim it (human toe
#: clearance is 1-2 cm).
SWING_CLEARANCE_SLOPE, SWING_LIFT_OFF_M, SWING_CLEARANCE_M = 2.0, 0.008, 0.02
SWING_TOES_DOWN_RAD = np.radians(15)
#: Under a stance heel rising over the ball, the toes tip down this share of the foot's pitch about
#: their tips (``Rig.foot_world``): the foot rolls onto its toe tips and the ball's marker rises
#: off the floor where it stands (at 0.7: within 0.1 cm over a 40 deg heel-off, off the floor
#: from ~20 deg) instead of sweeping back 1.3 cm per radian under flat toes, which pivot on the
#: toe base 3 cm up. Swing toes pitch ``SWING_TOE_SHARE`` of the foot's pitch, reached over the
#: first ``SWING_TOE_PEEL`` of the swing.
STANCE_TOE_SHARE = 0.7
SWING_TOE_SHARE, SWING_TOE_PEEL = 0.6, 0.3
#: A swing heel stays this far above its footprint's height until it strikes: it comes down on
#: its footprint, not touching the floor while it still travels (2-8 cm a frame at 30 fps).
LANDING_HEEL_CLEARANCE_M = 0.008
#: Stride over leg length at which the swing tables play at full size: shorter ones smaller, longer
#: ones lower (``plan_feet``; from 1.34, a 0.9 m/s stroll's 1.38-leg strides bent the knee to 81 deg
#: where the capture's, at that speed, peak at 78).
FULL_SWING_STRIDE_PER_LEG = 1.25
#: A foot lands where the pelvis will be this many step periods later (mocap: the ankle passes
#: under the pelvis a quarter stride after heel strike).
LAND_AHEAD_STEPS = 0.5
#: ... but never further ahead of the pelvis at heel strike than this many leg lengths (mocap: 0.38
#: at a 0.745-leg step) or this share of a cruising step (``stride_length``: longer steps reach further).
MAX_REACH_AHEAD_LEG, MAX_REACH_AHEAD_STEP = 0.36, 0.52
#: Share of the pendulum offset (acceleration x leg / g) by which a foot lands nearer (speeding up)
#: or further ahead (slowing down) than in cruising.
ACCELERATION_PLACEMENT = 0.5
#: ... and the stance foot never further behind it at the other's heel strike (mocap: 0.33-0.39
#: legs, 0.44-0.52 of its step).
MAX_TRAIL_BEHIND_LEG, MAX_TRAIL_BEHIND_STEP = 0.36, 0.47
#: The path is rounded along its length by a Gaussian this wide, metres (no turning on a point).
CORNER_SIGMA_M = 0.2
#: Sideways acceleration a walker accepts in a curve, m/s^2: speed through a bend of radius r
#: is at most sqrt(a r) (people slow down for sharp corners).
CURVE_ACCELERATION_MPS2 = 1.2
#: Speeding up from standing and slowing down to stop, m/s^2 (cruising within about two steps).
START_ACCELERATION_MPS2, STOP_DECELERATION_MPS2 = 1.4, 1.2
#: One who hurries speeds up, brakes and takes bends harder: the three rates above scale with the
#: cruising speed over the fastest ordinary one (``ORDINARY_SPEED_MPS``), at most this much (a run at
#: 2.4 m/s: about 2.6 m/s^2 from standing, as runners' first steps; at 1.4 m/s a 2.4 m dash out of a
#: room never got past a walk, 1.26 m/s). Ordinary and slower walks keep them.
HURRY_RAMP_MAX = 2.0
#: The speed profile is smoothed over this many seconds (no jerks at the ramps' ends).
SPEED_SMOOTHING_S = 0.12
#: The pelvis faces the rounded path this far ahead, metres.
HEADING_AHEAD_M = 0.15
#: Paths shorter than this are not walked (the character only turns), metres.
MIN_WALK_M = 0.05
#: Stepping sideways (``walk(sideways=True)``), a foot landing beside the other keeps at least this
#: sideways gap between their anchors, metres (standing: 0.22 m): the trailing foot closes up, it does
#: not cross in front of the leading one.
MIN_STEP_WIDTH_M = 0.12
#: Turning on the spot (a start's or a final turn's standing part, a turn with no walk): people step
#: round, a step every ``TURN_STEP_S`` seconds each turning the body at most ``TURN_STEP_RAD``
#: (180 deg: four steps in 1.2 s, done with the feet still by ~1.5 s), so the pelvis never turns far
#: over a planted foot (hip rotation stays within about a step's turn); they do not spin on planted
#: feet. People turn 90-180 deg standing in about 0.8-1.5 s; the capture's walking turns
#: (DeepMimic walker/turn_*) turn 94 deg in 1.13 s, a step every 0.38 s. (At 0.5 s a step, 180 deg
#: took 2.2 s; 60 deg steps turned the hips 43 deg over a planted foot, 45 deg steps 35.)
TURN_STEP_S, TURN_STEP_RAD = 0.3, np.radians(45)
#: A step is sized for the turn rate over the coming this many seconds.
TURN_RATE_WINDOW_S = 0.5
#: Walking, a step comes at least every ``TURN_STEP_RAD`` of a turn, but no quicker than this, seconds.
MIN_TURN_STEP_S = 0.35
#: Standing or slower than this share of cruising, the pelvis faces between the feet
#: (``between_feet``), eased in and out over ``BETWEEN_FEET_SMOOTHING_S`` seconds.
BETWEEN_FEET_SPEED_FRACTION = 0.25
BETWEEN_FEET_SMOOTHING_S = 0.1
#: The most of a start or final turn done while walking (over ``TURN_WHILE_WALKING_S`` of the
#: first or last steps); the rest turns standing first / after.
WALKING_TURN_RAD = np.radians(60)
TURN_WHILE_WALKING_S = 0.6
#: A walk asked to make its whole final turn while stepping (backing onto a seat: ``walk(...,
#: turn_walking=True)``) turns at this rate over its last steps, rad/s, never over less than
#: ``TURN_WHILE_WALKING_S``.
WALKING_TURN_RATE = np.radians(120)
#: The fastest the hips go down or up to stay within the legs' reach, leg lengths per step period
#: (0.19 m/s at an ordinary walk of the 0.9 m leg; a brisk walker's rise and fall twice as high in a
#: shorter step, faster).
MAX_HIPS_DROP_LEG_PER_STEP = 0.123
#: The most a trailing foot's heel rises to keep the leg within reach, radians.
MAX_PUSH_OFF_RAD = np.radians(60)
WALK_HALF_WIDTH_M = 0.085
#: Tiptoeing (``walk(style="tiptoe")``): on the balls of the feet, heels raised this much (radians)
#: the whole stance, toes flat; a walk ratio (``stride_length``) this share of a walk's (short steps,
#: sqrt(1 / share) ~1.5 x a walk's cadence at the same speed: no published tiptoe cadence was found); the stance knee
#: flexed this much (radians, softer); each foot lifted this high (m) mid-swing, pointing a little
#: further down; the trunk leaning further forward and the elbows bending more (radians). The heels
#: rise over the first and settle over the last ``TIPTOE_RISE_S`` seconds.
TIPTOE_HEEL_RAD = np.radians(28)
TIPTOE_WALK_RATIO_SHARE = 0.45
TIPTOE_KNEE_RAD = np.radians(24)
TIPTOE_LIFT_M = 0.04
TIPTOE_SWING_PITCH_RAD = np.radians(12)
TIPTOE_LEAN_RAD, TIPTOE_ELBOW_RAD = 0.1, 0.45
TIPTOE_RISE_S = 0.7
#: A tiptoe's swing foot stays this high (m) until it lands: the ball's marker, which sinks ~3 mm
#: below its rest height as the foot pitches over the toe base, clear of the floor while it travels.
TIPTOE_CLEARANCE_M = 0.015
#: Running (pace ~2: "runs", "jogs"): an asked speed at or above the walk-run transition (Froude
#: ``RUN_FROUDE``) runs, at most at Froude ``MAX_RUN_FROUDE``. Shaped by the wheel's
#: ``humanoid3d_run.txt`` (3.3 m/s, leg 0.83 m): a stride every ``RUN_PERIOD_S`` at that leg (longer
#: legs, slower, as sqrt(leg)), each foot on the floor ``RUN_STANCE_SHARE`` of a stride (capture:
#: 0.25; slower runs stand longer), the rest in the air with a flight between footfalls. Stance, heel
#: strike (0) .. toe-off (0.6): knee flexion and foot pitch (degrees, from the capture's flat foot;
#: its heel-off, 18 deg in the last 30 fps frame, spread over the second half so the ball's marker
#: does not slide as it rolls); swing, toe-off (0) .. strike (1): ankle rise (fraction of leg, at
#: the capture's stride per leg ``RUN_RISE_STRIDE_PER_LEG``; less for shorter strides), progress and
#: pitch. A foot lands ``RUN_LAND_AHEAD_LEG`` legs ahead of the pelvis at most (capture: 0.25).
#: Elbows bent, a wider arm swing and a forward lean (radians).
RUN_FROUDE, MAX_RUN_FROUDE = 0.5, 1.0
RUN_CLIP_LEG_M, RUN_PERIOD_S = 0.831, 0.8
RUN_STANCE_SHARE = 0.33
RUN_STANCE_PHASE = np.linspace(0.0, 0.6, 7)
RUN_STANCE_KNEE_DEG = np.array([22.0, 46.0, 53.0, 52.0, 44.0, 28.0, 13.0])
RUN_STANCE_PITCH_DEG = np.array([10.0, 2.0, 0.0, -2.0, -6.0, -13.0, -24.0])
RUN_SWING_RISE = np.array([0.08, 0.2, 0.42, 0.58, 0.5, 0.35, 0.21, 0.16, 0.16, 0.12, 0.0])
RUN_SWING_PROGRESS = np.array([0.0, 0.03, 0.08, 0.17, 0.29, 0.42, 0.58, 0.75, 0.88, 0.97, 1.0])
RUN_SWING_PITCH_DEG = np.array([-24.0, -66.0, -85.0, -75.0, -75.0, -70.0, -41.0, 1.0, 20.0, 24.0, 10.0])
RUN_RISE_STRIDE_PER_LEG = 2.85 / 0.831
RUN_LAND_AHEAD_LEG = 0.25
RUN_ARM_SWING_RAD, RUN_ELBOW_RAD, RUN_LEAN_RAD = 0.6, 1.3, 0.18
#: The fastest the hips go up or down in a run, m/s (they drop into each stance and fly between).
RUN_HIPS_MPS = 0.8
STYLES = ("walk", "tiptoe")
TOE_OUT_RAD = 0.08
BLEND_IN_FRAMES = 10


def stride_length(speed_mps, leg_length_m):
    """Return the stride length (m) of walking at ``speed_mps`` with legs ``leg_length_m`` long (hip to ankle).

    Two steps of the walk ratio's (``WALK_RATIO_PER_LEG``), higher below ``SLOW_WALK_MPS``;
    ``speed_mps`` may be an array.
    """
    speed = np.maximum(np.asarray(speed_mps, dtype=np.float64), 0.0)
    ratio = WALK_RATIO_PER_LEG * leg_length_m * np.maximum(SLOW_WALK_MPS / np.maximum(speed, 1e-3), 1.0) ** (
        SLOW_WALK_RATIO_EXPONENT)
    return 2.0 * np.sqrt(60.0 * speed * ratio)


def stride_share(style: str) -> float:
    """Return a gait's stride length over a walk's at the same speed: a tiptoe's walk ratio is
    ``TIPTOE_WALK_RATIO_SHARE`` of a walk's (strides sqrt of that), a walk's and a run's 1."""
    return float(np.sqrt(TIPTOE_WALK_RATIO_SHARE)) if style == "tiptoe" else 1.0


def cruise_cadence(style: str, speed_mps: float, leg_length_m: float) -> float:
    """Return the cadence (steps/min) :func:`plan_feet` plays at cruising speed ``speed_mps`` for legs
    ``leg_length_m`` long: a run's from :func:`run_period`, a walk's or tiptoe's from :func:`step_period`."""
    if style == "run":
        return 120.0 / run_period(leg_length_m)
    return 60.0 / (stride_share(style) * float(step_period(speed_mps, leg_length_m)))


def swing_fraction(speed_mps):
    """Return the swing's share of a step period (``SWING_FRACTION``) at cruising speed ``speed_mps``."""
    return float(np.interp(speed_mps, SWING_SPEED_MPS, SWING_FRACTION))


def reach_limits(speed_mps, leg_length_m, share: float = 1.0):
    """Return how far (m) a foot may land ahead of the pelvis and trail behind it at cruising speed
    ``speed_mps``: the larger of the leg's (``MAX_*_LEG``) and the step's (``MAX_*_STEP`` of a
    step of ``share`` x :func:`stride_length`)."""
    step = 0.5 * share * float(stride_length(speed_mps, leg_length_m))
    return (max(share * MAX_REACH_AHEAD_LEG * leg_length_m, MAX_REACH_AHEAD_STEP * step),
            max(share * MAX_TRAIL_BEHIND_LEG * leg_length_m, MAX_TRAIL_BEHIND_STEP * step))


def pace_speed(pace, ordinary_mps, leg_length_m):
    """Return the cruising speed (m/s) of a walk at ``pace`` times an ordinary one, and whether it was clamped.

    Parameters
    ----------
    pace : float or None
        Factor on the ordinary walk (None: 1).
    ordinary_mps : float
        The character's ordinary cruising speed, m/s.
    leg_length_m : float
        Hip to ankle, metres; the fastest walk is at ``MAX_WALK_FROUDE``.

    Returns
    -------
    speed : float
        Within ``MIN_WALK_MPS`` .. the fastest walk.
    clamped : bool
        Clamped by more than ``PACE_REPORT_SHARE`` of the asked speed.
    """
    wanted = ordinary_mps * (1.0 if pace is None else float(pace))
    fastest = float(np.sqrt(MAX_WALK_FROUDE * GRAVITY * leg_length_m))
    speed = min(max(wanted, MIN_WALK_MPS), fastest)
    return speed, abs(speed - wanted) > PACE_REPORT_SHARE * wanted


def paced_gait(pace, ordinary_mps, leg_length_m, style: str = "walk"):
    """Return ``(style, speed m/s, clamped)`` of a locomotion at ``pace`` times an ordinary walk.

    A walk asked at or past the walk-run transition (Froude ``RUN_FROUDE``) becomes a run, up to
    Froude ``MAX_RUN_FROUDE``; otherwise :func:`pace_speed`. ``clamped``: by more than
    ``PACE_REPORT_SHARE`` of the asked speed.
    """
    wanted = ordinary_mps * (1.0 if pace is None else float(pace))
    if style == "walk" and wanted ** 2 >= RUN_FROUDE * GRAVITY * leg_length_m:
        speed = min(wanted, float(np.sqrt(MAX_RUN_FROUDE * GRAVITY * leg_length_m)))
        return "run", speed, abs(speed - wanted) > PACE_REPORT_SHARE * wanted
    return (style, *pace_speed(pace, ordinary_mps, leg_length_m))


def step_period(speed_mps, leg_length_m):
    """Return the time between successive footfalls (s): half a stride at ``speed_mps``."""
    speed = np.maximum(np.asarray(speed_mps, dtype=np.float64), 1e-3)
    return stride_length(speed, leg_length_m) / (2 * speed)


def wrap(angle):
    """Return angles wrapped to (-pi, pi]."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def arc_length(path) -> np.ndarray:
    """Return the distance along waypoints (k, 2) from the first to each, (k,) metres, non-decreasing."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])


def point_at(path, cumulative, s) -> np.ndarray:
    """Return the points (n, 2) metres at distances ``s`` (n,) along waypoints ``path`` (k, 2),
    ``cumulative`` its :func:`arc_length`; ``s`` is held to the path's ends."""
    s = np.clip(s, 0.0, cumulative[-1])
    return np.column_stack([np.interp(s, cumulative, path[:, 0]), np.interp(s, cumulative, path[:, 1])])


def _turn_duration(angle):
    """Return the seconds a standing turn of ``angle`` radians takes: a step each ``TURN_STEP_S``
    turning at most ``TURN_STEP_RAD``."""
    return TURN_STEP_S * max(1, int(np.ceil(abs(float(angle)) / TURN_STEP_RAD - 1e-6)))


def _standing_turn(xy, yaw_from, turn, fps):
    frames = int(np.ceil(_turn_duration(turn) * fps))
    u = smoothstep(np.arange(1, frames + 1) / frames)
    return np.repeat(np.asarray(xy, dtype=np.float64)[None], frames, axis=0), yaw_from + turn * u


def rounded_path(path, step_m: float = 0.02):
    """Return the path resampled every ``step_m`` and rounded at its corners, (n, 2) metres.

    A Gaussian of ``CORNER_SIGMA_M`` along the path; the two ends stay where they are.
    """
    cumulative = arc_length(path)
    s = np.linspace(0.0, cumulative[-1], max(2, int(np.ceil(cumulative[-1] / step_m)) + 1))
    xy = point_at(path, cumulative, s)
    rounded = gaussian_filter1d(xy, CORNER_SIGMA_M / (s[1] - s[0]), axis=0, mode="nearest")
    ends = smoothstep(np.minimum(s, s[-1] - s) / (2 * CORNER_SIGMA_M))[:, None]
    return xy + ends * (rounded - xy)


def hurry_ramp(cruise_mps) -> float:
    """Return how much harder than an ordinary walker one cruising at ``cruise_mps`` (m/s) speeds up,
    brakes and takes bends: 1 up to the fastest ordinary speed, in proportion above it, at most
    ``HURRY_RAMP_MAX``."""
    return float(np.clip(cruise_mps / ORDINARY_SPEED_MPS[1], 1.0, HURRY_RAMP_MAX))


def speed_along(xy, cruise_mps):
    """Return the fastest speed (n,) m/s at each point of a rounded path (n, 2): no faster than
    ``cruise_mps``, slow enough in curves (``CURVE_ACCELERATION_MPS2``), and able to stop at the end
    (``STOP_DECELERATION_MPS2``; both times :func:`hurry_ramp`)."""
    ramp = hurry_ramp(cruise_mps)
    step = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(step)])
    heading = np.unwrap(np.arctan2(*np.diff(xy, axis=0).T[::-1]))
    heading = np.concatenate([heading[:1], heading])
    curvature = np.abs(np.gradient(heading, s, edge_order=1)) if len(s) > 2 else np.zeros(len(s))
    curvature = gaussian_filter1d(curvature, 0.1 / max(step.mean(), 1e-6), mode="nearest")
    limit = np.minimum(cruise_mps, np.sqrt(ramp * CURVE_ACCELERATION_MPS2 / np.maximum(curvature, 1e-6)))
    braking = np.array(limit)
    braking[-1] = 0.0
    for i in range(len(s) - 2, -1, -1):
        braking[i] = min(braking[i], np.sqrt(braking[i + 1] ** 2 + 2 * ramp * STOP_DECELERATION_MPS2 * step[i]))
    return s, braking


def timed_path(xy, cruise_mps, fps):
    """Return arc length per frame (T,) along a rounded path (n, 2): speeding up from standing at
    ``START_ACCELERATION_MPS2`` (times :func:`hurry_ramp`), never faster than :func:`speed_along`
    allows, smoothed over ``SPEED_SMOOTHING_S`` (no jerk)."""
    s_grid, allowed = speed_along(xy, cruise_mps)
    length, dt = s_grid[-1], 1.0 / fps
    start_mps2 = hurry_ramp(cruise_mps) * START_ACCELERATION_MPS2
    speeds, s, v = [], 0.0, 0.0
    while s < length - 1e-4 and len(speeds) < 600 * fps:
        v = min(v + start_mps2 * dt, float(np.interp(s + v * dt, s_grid, allowed)))
        v = max(v, 0.02)
        s = min(length, s + v * dt)
        speeds.append(v)
    pad = int(np.ceil(3 * SPEED_SMOOTHING_S * fps))
    smooth = gaussian_filter1d(np.concatenate([np.zeros(pad), speeds, np.zeros(pad)]), SPEED_SMOOTHING_S * fps,
                               mode="constant")
    smooth = np.trim_zeros(np.where(smooth > 1e-3, smooth, 0.0))
    arc = np.cumsum(smooth)
    return arc / arc[-1] * length


def _pelvis_plan(start_xy, start_yaw, path, fps, speed, final_yaw, longest_step_s, turn_walking=False,
                 sideways=False):
    """Return per-frame pelvis xy (T,2), yaw (T,), speed fraction (T,), and the frame it stops.

    A start that leaves at more than ``WALKING_TURN_RAD`` to the facing turns the rest first,
    standing (stepping round); the last ``WALKING_TURN_RAD`` of it, and as much of a final
    turn, happen while walking (the first and last steps turn). With ``turn_walking`` the whole
    final turn happens over the last steps, at ``WALKING_TURN_RATE`` (the last steps back onto
    the spot). With ``sideways`` the body keeps ``start_yaw`` along the path (side steps: no turn
    to it and back), turning to ``final_yaw`` over the last steps. ``longest_step_s`` sizes the
    still tail in which the last steps settle.
    """
    xy_parts, yaw_parts, speed_parts = [], [], []
    yaw_now = start_yaw
    cumulative = arc_length(path)
    if cumulative[-1] > MIN_WALK_M:
        rounded = rounded_path(path)
        arc = timed_path(rounded, speed, fps)
        cumulative = arc_length(rounded)
        xy = point_at(rounded, cumulative, arc)
        velocity = np.gradient(xy, axis=0) * fps
        heading = yaw_of(point_at(rounded, cumulative, arc + HEADING_AHEAD_M) - xy)
        moving = np.linalg.norm(point_at(rounded, cumulative, arc + HEADING_AHEAD_M) - xy, axis=1) > 0.02
        last = np.flatnonzero(moving)[-1] if moving.any() else 0
        heading[last + 1:] = heading[last]
        if sideways:
            heading[:] = yaw_now
        turn = wrap(heading[0] - yaw_now)
        if abs(turn) > WALKING_TURN_RAD:
            standing = turn - np.sign(turn) * WALKING_TURN_RAD
            part_xy, part_yaw = _standing_turn(start_xy, yaw_now, standing, fps)
            xy_parts.append(part_xy)
            yaw_parts.append(part_yaw)
            speed_parts.append(np.zeros(len(part_xy)))
            yaw_now = part_yaw[-1]
        heading = yaw_now + np.unwrap(np.concatenate([[0.0], wrap(heading - yaw_now)]))[1:]
        # The rest of the start turn over the first steps.
        t = np.arange(1, len(xy) + 1) / fps
        heading = heading + (yaw_now - heading[0]) * (1 - smoothstep(t / TURN_WHILE_WALKING_S))
        if final_yaw is not None:
            # The final turn begins over the last steps.
            end_turn = wrap(final_yaw - heading[-1])
            ahead = end_turn if turn_walking else np.clip(end_turn, -WALKING_TURN_RAD, WALKING_TURN_RAD)
            window = max(TURN_WHILE_WALKING_S, abs(float(ahead)) / WALKING_TURN_RATE) if turn_walking \
                else TURN_WHILE_WALKING_S
            heading = heading + ahead * smoothstep((t - (t[-1] - window)) / window)
        xy_parts.append(xy)
        yaw_parts.append(heading)
        speed_parts.append(np.linalg.norm(velocity, axis=1) / speed)
        yaw_now = heading[-1]
    if final_yaw is not None:
        turn = wrap(final_yaw - yaw_now)
        if abs(turn) > np.radians(3):
            last_xy = xy_parts[-1][-1] if xy_parts else start_xy
            part_xy, part_yaw = _standing_turn(last_xy, yaw_now, turn, fps)
            xy_parts.append(part_xy)
            yaw_parts.append(part_yaw)
            speed_parts.append(np.zeros(len(part_xy)))
    stop = 1 + sum(len(p) for p in xy_parts)
    tail = int(np.ceil((2.4 * longest_step_s + 0.4) * fps))
    last_xy = xy_parts[-1][-1] if xy_parts else start_xy
    last_yaw = yaw_parts[-1][-1] if yaw_parts else start_yaw
    xy = np.vstack([start_xy[None]] + xy_parts + [np.repeat(last_xy[None], tail, axis=0)])
    yaw = np.concatenate([[start_yaw]] + yaw_parts + [np.full(tail, last_yaw)])
    speed_fraction = np.concatenate([[0.0]] + speed_parts + [np.zeros(tail)])
    yaw = gaussian_filter1d(yaw, 0.08 * fps, mode="nearest")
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


@dataclass
class FootPlan:
    """One foot's footsteps over a walk, per frame (T frames).

    Attributes
    ----------
    anchor : (T, 3) float
        ``(x, y, yaw)``: the ankle's xy when the foot is flat (metres) and the foot's yaw.
    pitch : (T,) float
        Radians; > 0 toes up on the heel, < 0 heel up on the ball (``Rig.foot_world``).
    lift : (T,) float
        Extra height in swing, metres.
    stance : (T,) bool
        On the floor.
    phase : (T,) float
        Stride fraction since the foot's last heel strike; inf in swing and before the first.
    final : (T,) bool
        From the foot's last heel strike on (it will not lift again).
    toe : (T,) float
        The toes' world pitch, radians (``Rig.foot_world``'s ``toe_pitch``).
    knee : (T,) float or None
        The stance knee flexion (radians) a gait sets itself (tiptoe, run); None: the walk's
        :func:`stance_knee`.
    """

    anchor: np.ndarray
    pitch: np.ndarray
    lift: np.ndarray
    stance: np.ndarray
    phase: np.ndarray
    final: np.ndarray
    toe: np.ndarray
    knee: np.ndarray | None = None

    def world(self, rig, side, pitch=None):
        """Return ``Rig.foot_world`` of this plan (with another ``pitch`` (T,) if given)."""
        return rig.foot_world(side, self.anchor, self.pitch if pitch is None else pitch, self.lift, self.toe)


def stance_toe(pitch):
    """Return the toes' world pitch (radians) of a foot on the floor at ``pitch`` (radians): with it
    on its heel, ``STANCE_TOE_SHARE`` of it under a raised heel (rolling onto the toe tips)."""
    pitch = np.asarray(pitch, dtype=np.float64)
    return np.where(pitch > 0, pitch, STANCE_TOE_SHARE * pitch)


def run_period(leg_length_m):
    """Return a running stride's period (s) for legs ``leg_length_m`` long: the capture's, scaled by
    sqrt(leg) (dynamic similarity)."""
    return RUN_PERIOD_S * float(np.sqrt(leg_length_m / RUN_CLIP_LEG_M))


def _run_pitch(phase):
    """Return the capture run's stance foot pitch (radians) at stride ``phase`` since heel strike."""
    return np.radians(np.interp(phase, RUN_STANCE_PHASE, RUN_STANCE_PITCH_DEG))


def _heel_off_pitch(phase, running: bool):
    """Return a stance foot's pitch (radians) as its heel rises, at stride ``phase`` (>= 0.3): the
    walk's mocap roll from its flat foot at 0.3, or the run's (no higher than flat)."""
    if running:
        return np.minimum(_run_pitch(phase), 0.0)
    return _stance_pitch(phase) - _stance_pitch(0.3)


def _stance_pitch(phase):
    """Return the mocap stance foot pitch (radians) at stride ``phase`` since heel strike."""
    return np.radians(np.interp(phase, STANCE_PHASE, STANCE_PITCH_DEG))


def _stance_phase(t, land, other_lands, next_lift, stride):
    """Return the stride phase (k,) of a foot planted at frame ``land`` at frames ``t`` (k,).

    Gait events set it, so that irregular steps (speeding up, slowing down, turning) keep the
    stance curves in step with the legs: 0 at the foot's heel strike, 0.5 at the other foot's
    next heel strike (``other_lands``, frames), 0.6 at its own toe-off ``next_lift``
    (None: it stays planted); beyond them at the last rate, or one ``stride`` (frames) a stride.
    """
    later = other_lands[other_lands > land + 1]
    times, phases = [land], [0.0]
    if len(later) and (next_lift is None or later[0] < next_lift):
        times.append(float(later[0]))
        phases.append(0.5)
    if next_lift is not None and next_lift > times[-1]:
        times.append(float(next_lift))
        phases.append(0.6)
    rate = phases[-1] / (times[-1] - land) if len(times) > 1 else 1.0 / stride
    return np.where(t <= times[-1], np.interp(t, times, phases), phases[-1] + (t - times[-1]) * rate)


def plan_feet(rig, start_feet, xy, yaw, speed_fraction, stop, fps, speed_mps, style: str = "walk",
              sideways: bool = False):
    """Return per-frame foot anchors, pitch, lift and stance phase for both feet, and the clip length.

    Parameters
    ----------
    rig : Rig
    start_feet : (2, 3) float
        Left and right anchors ``(x, y, yaw)`` planted at frame 0.
    xy, yaw, speed_fraction : (T,) arrays from the pelvis plan
    stop : int
        Frame after which the pelvis no longer moves.
    fps : float
    speed_mps : float
        Cruising speed; sets the cadence (``step_period``), never slower than at
        ``MIN_CADENCE_SPEED_FRACTION`` of it, the swing's share of a step (``swing_fraction``)
        and how far the feet reach (``reach_limits``).
    style : {"walk", "tiptoe", "run"}
        ``tiptoe``: on the balls of the feet (``TIPTOE_*``), shorter strides, no heel strike or roll;
        ``run``: a running stride (``RUN_*``), a flight between footfalls.
    sideways : bool
        Side steps: a step every ``TURN_STEP_S``, as turning on the spot, and no foot lands within
        ``MIN_STEP_WIDTH_M`` of the other's line or across it.

    Returns
    -------
    feet : dict of str to FootPlan
    frames : int
        T' (the plan ends once both feet stand at the final pose).
    """
    total = len(xy)
    leg = rig.leg_length
    tiptoe, running = style == "tiptoe", style == "run"
    swing_share = 2.0 * (1.0 - RUN_STANCE_SHARE) if running else swing_fraction(speed_mps)
    share = stride_share(style)
    reach_ahead, trail_behind = reach_limits(speed_mps, leg, share)
    land_ahead = LAND_AHEAD_STEPS
    if running:
        # The trailing foot is off before the other lands: no reach behind to keep; a foot lands
        # where the pelvis will be at mid-stance (half a stance: RUN_STANCE_SHARE of a step).
        reach_ahead, trail_behind, land_ahead = RUN_LAND_AHEAD_LEG * leg, np.inf, RUN_STANCE_SHARE

    # Turning, a step at least every TURN_STEP_RAD of the turn (standing: every TURN_STEP_S).
    # (the rate over the coming TURN_RATE_WINDOW_S: a step that starts as a turn begins is sized for it).
    unwrapped = np.unwrap(yaw)
    ahead = np.minimum(np.arange(total) + int(round(TURN_RATE_WINDOW_S * fps)), total - 1)
    turn_rate = np.abs(unwrapped[ahead] - unwrapped) / TURN_RATE_WINDOW_S
    standing_turn = (np.asarray(speed_fraction) < 1e-3) & (turn_rate > np.radians(5))

    def period_at(frame):
        if running:
            return 0.5 * run_period(leg) * fps
        at = int(min(total - 1, max(0, frame)))
        if standing_turn[at] or sideways:
            return share * TURN_STEP_S * fps
        fraction = max(float(speed_fraction[at]), MIN_CADENCE_SPEED_FRACTION)
        walking = share * float(step_period(fraction * speed_mps, leg))
        return min(walking, max(MIN_TURN_STEP_S, TURN_STEP_RAD / max(float(turn_rate[at]), 1e-6))) * fps

    speed = np.linalg.norm(np.gradient(xy, axis=0), axis=1)
    acceleration = np.gradient(speed) * fps * fps
    plants = {side: [(np.asarray(start_feet[k], dtype=np.float64), -np.inf, None, None)]
              for k, side in enumerate(SIDES)}
    finals = {side: foot_target(side, xy[-1], yaw[-1], 0.0) for side in SIDES}

    def target(side, land, period):
        at = int(min(total - 1, round(land + land_ahead * period)))
        anchor = foot_target(side, xy[at], yaw[at], speed_fraction[at])
        # Never further ahead of the pelvis at heel strike than the leg reaches comfortably, nor
        # than LAND_AHEAD_STEPS of a step at the pelvis's speed then (speeding up, the pelvis's
        # later position would ask for an overreach).
        now = int(min(total - 1, round(land)))
        forward = facing_of(yaw[now])
        ahead = float((anchor[:2] - xy[now]) @ forward)
        carried = land_ahead * 0.5 * share * float(stride_length(speed[now] * fps, leg))
        if running:
            carried = land_ahead * speed[now] * period
        # A body speeding up lands its foot less far ahead (an inverted pendulum accelerates
        # with the centre of mass ahead of the foot), one slowing down further.
        carried -= ACCELERATION_PLACEMENT * float(acceleration[now]) * leg / GRAVITY
        reach = min(reach_ahead, max(carried, 0.0))
        if ahead > reach:
            anchor[:2] -= (ahead - reach) * forward
        if sideways:
            outward = (1.0 if side == "Left" else -1.0) * np.array([-forward[1], forward[0]])
            width = float((anchor[:2] - plants[SIDES[1 - SIDES.index(side)]][-1][0][:2]) @ outward)
            anchor[:2] += max(MIN_STEP_WIDTH_M - width, 0.0) * outward
        return anchor

    # The first foot lands when the pelvis has left the trailing foot as far behind as in
    # cruising (half a step): a full first step, not an overreach of the second; it lifts
    # earlier where the body turns enough to need a step.
    swing = swing_share * period_at(0)
    cruise_stride = speed_mps * run_period(leg) if running else share * stride_length(speed_mps, leg)
    travelled = np.flatnonzero(np.linalg.norm(xy - xy[0], axis=1) >= 0.25 * cruise_stride)
    turned = np.flatnonzero(np.abs(wrap(yaw - yaw[0])) > np.radians(5))
    candidates = [float(travelled[0]) - swing] if len(travelled) else []
    candidates += [float(turned[0])] if len(turned) else []
    # (A tiptoe rises onto the balls of its feet first.)
    first_lift = max((TIPTOE_RISE_S if tiptoe else 0.1) * fps, min(candidates, default=0.0))
    period = period_at(first_lift)
    land = first_lift + swing_share * period
    gaps = [np.linalg.norm(target(side, land, period)[:2] - plants[side][-1][0][:2]) for side in SIDES]
    order = (0, 1) if gaps[0] >= gaps[1] else (1, 0)
    step, end = 0, 0
    while True:
        side = SIDES[order[step % 2]]
        lift = land - swing_share * period
        if land >= total - 1:
            break
        # Land sooner where the pelvis would otherwise leave the stance foot further behind than
        # the leg reaches (speeding up, starting after a turn).
        trailing = plants[SIDES[order[(step + 1) % 2]]][-1][0]
        frames_left = np.arange(int(np.ceil(lift + 0.5 * swing_share * period)), int(land) + 1)
        behind = np.sum((xy[frames_left] - trailing[:2]) * facing_of(yaw[frames_left]), axis=1)
        over = np.flatnonzero(behind > trail_behind)
        if len(over):
            land = float(frames_left[over[0]])
        anchor = target(side, land, period)
        if _moved(anchor, plants[side][-1][0]):
            plants[side].append((anchor, land, lift, 2 * period))
            end = land
        step += 1
        settled = all(not _moved(plants[s][-1][0], finals[s]) for s in SIDES)
        if lift > stop and settled:
            break
        # The cadence of the speed halfway through the coming step (it changes while speeding up).
        period = period_at(land + 0.5 * period_at(land))
        land += period
    frames = int(min(total, np.ceil(max(end, stop) + 0.4 * fps)))
    t = np.arange(frames, dtype=np.float64)
    # A tiptoe's heels rise before its first step and settle after its last.
    rising = TIPTOE_RISE_S * fps
    envelope = smoothstep(t / rising) * smoothstep((frames - 1 - t) / rising)
    feet = {}
    for side in SIDES:
        anchor = np.zeros((frames, 3))
        pitch = np.zeros(frames)
        rise = np.full(frames, np.nan)
        clearance = np.zeros(frames)
        toe = np.zeros(frames)
        phase = np.full(frames, np.inf)
        stance = np.ones(frames, dtype=bool)
        final = np.zeros(frames, dtype=bool)
        chain = plants[side]
        anchor[:] = chain[0][0]
        other_lands = np.array([plant[1] for plant in plants[SIDES[1 - SIDES.index(side)]][1:]])
        next_lifts = [plant[2] for plant in chain[2:]] + [None]
        # Short steps (starting, stopping, turning) play the mocap swing smaller (square root: a
        # slower walk still lifts the foot nearly as high); a foot's heel-off is its next step's.
        scales = [max(0.25, min(1.0, np.linalg.norm(b[0][:2] - a[0][:2]) / (FULL_SWING_STRIDE_PER_LEG * leg)) ** 0.5)
                  for a, b in zip(chain[:-1], chain[1:])] + [None]
        for (previous, _, _, _), (current, land, lift, stride), next_lift, scale, next_scale in zip(
                chain[:-1], chain[1:], next_lifts, scales[:-1], scales[1:]):
            swing = (t >= lift) & (t < land)
            u = (t[swing] - lift) / (land - lift)
            progress = np.interp(u, SWING_PHASE, RUN_SWING_PROGRESS if running else SWING_PROGRESS)
            anchor[swing, :2] = previous[:2] + progress[:, None] * (current[:2] - previous[:2])
            # The foot turns in the air, not while its ball or heel is still on the floor.
            anchor[swing, 2] = previous[2] + smoothstep((u - 0.15) / 0.7) * wrap(current[2] - previous[2])
            # A stride longer than ``FULL_SWING_STRIDE_PER_LEG`` lifts the ankle less and points the
            # toes down less at each phase: its thigh swings through a longer arc, and the same foot
            # path would bend the knee past the capture's peak.
            step_length = float(np.linalg.norm(current[:2] - previous[:2]))
            longer = min(1.0, FULL_SWING_STRIDE_PER_LEG * leg / max(step_length, 1e-6))
            pitch[swing] = scale * np.radians(np.interp(u, SWING_PHASE, SWING_PITCH_DEG))
            pitch[swing] = np.where(pitch[swing] < 0, np.sqrt(longer) * pitch[swing], pitch[swing])
            rise[swing] = scale * longer * leg * np.interp(u, SWING_PHASE, SWING_RISE)
            if running:
                reach = step_length / (RUN_RISE_STRIDE_PER_LEG * leg)
                kick = scale * min(1.0, reach)
                pitch[swing] = scale * np.radians(np.interp(u, SWING_PHASE, RUN_SWING_PITCH_DEG))
                rise[swing] = kick * leg * np.interp(u, SWING_PHASE, RUN_SWING_RISE)
            # The foot leaves the floor and comes down on it steeply, not skimming it; the toes
            # stay flat as it peels off, then follow the foot.
            off = np.maximum(SWING_CLEARANCE_SLOPE * step_length * progress, SWING_LIFT_OFF_M)
            toes_down = np.clip(-pitch[swing] / SWING_TOES_DOWN_RAD, 0.0, 1.0)
            clearance[swing] = np.minimum(off, SWING_CLEARANCE_M) * toes_down
            toe[swing] = pitch[swing] * (STANCE_TOE_SHARE + (SWING_TOE_SHARE - STANCE_TOE_SHARE)
                                         * smoothstep(u / SWING_TOE_PEEL))
            if tiptoe:
                # Lifted a little above the balls' height, toes flat, clear of the floor until they land.
                arch = np.sin(np.pi * u)
                pitch[swing] = -TIPTOE_HEEL_RAD - TIPTOE_SWING_PITCH_RAD * arch
                pivoted = rig.foot_world(side, np.zeros((len(u), 3)), pitch[swing])[0][:, 2]
                rise[swing] = pivoted - rig.foot[side]["ankle_height"] + TIPTOE_LIFT_M * arch
                clearance[swing] = TIPTOE_CLEARANCE_M
                toe[swing] = 0.0
            stance[swing] = False
            phase[swing] = np.inf
            after = t >= land
            anchor[after] = current
            phase[after] = _stance_phase(t[after], land, other_lands, next_lift, stride)
            pitch[after] = 0.0
            rocker = after & (phase < 0.2)
            pitch[rocker] = scale * np.maximum(_stance_pitch(phase[rocker]) - _stance_pitch(0.2), 0.0)
            if running:
                pitch[rocker] = scale * np.maximum(np.radians(np.interp(phase[rocker], RUN_STANCE_PHASE,
                                                                        RUN_STANCE_PITCH_DEG)), 0.0)
            # Heel-off from stride phase 0.3 up to toe-off at the next lift; the standing foot
            # a walk starts from over the last 0.3 of a stride before its first lift.
            if next_lift is not None:
                heel = after & (phase >= 0.3) & (t < next_lift)
                pitch[heel] = next_scale * _heel_off_pitch(phase[heel], running)
            if previous is chain[0][0]:
                before = (t >= lift - 0.3 * stride) & (t < lift)
                heel = 0.6 - (lift - t[before]) / stride
                pitch[before] = np.minimum(pitch[before], scale * np.minimum(_heel_off_pitch(heel, running), 0.0))
        lift_height = np.zeros(frames)
        swinging = ~stance
        if swinging.any():
            # The mocap ankle rise, less what the pitch about heel or ball already raises.
            pivoted = rig.foot_world(side, anchor[swinging], pitch[swinging])[0][:, 2] - rig.foot[side]["ankle_height"]
            excess = rise[swinging] - pivoted
            lift_height[swinging] = excess
            # Remove the mismatch at the ends of each swing so the lift starts and ends at 0.
            edges = np.flatnonzero(np.diff(np.concatenate([[0], swinging.astype(np.int8), [0]])))
            for a, b in zip(edges[::2], edges[1::2]):
                u = np.linspace(0.0, 1.0, b - a)
                lift_height[a:b] -= lift_height[a] * (1 - u) + lift_height[b - 1] * u
            # The toes tipped down about their tips raise the ankle by themselves: the same path.
            on_tips = rig.foot_world(side, anchor[swinging], pitch[swinging], None, toe[swinging])[0][:, 2]
            lift_height[swinging] -= on_tips - rig.foot[side]["ankle_height"] - pivoted
            # ... at the toe tips (the foot turns about them) and at the heel as it comes down.
            lift_height = np.maximum(lift_height, np.where(swinging, clearance, 0.0))
            heel = rig.heel_height(side, pitch, toe) + lift_height
            lift_height = np.where(swinging, lift_height + np.maximum(LANDING_HEEL_CLEARANCE_M - heel, 0.0), 0.0)
        if len(chain) > 1:
            final[t >= chain[-1][1]] = True
        knee = stance_knee(phase, final, RUN_STANCE_PHASE, RUN_STANCE_KNEE_DEG) if running else None
        if tiptoe:
            pitch[stance] = -TIPTOE_HEEL_RAD * envelope[stance]
            knee = STAND_KNEE_RAD + envelope * (TIPTOE_KNEE_RAD - STAND_KNEE_RAD)
        # Standing, toes follow a foot tipped back on its heel and tip down under a raised heel
        # (flat on a tiptoe's balls).
        toe[stance] = 0.0 if tiptoe else stance_toe(pitch[stance])
        feet[side] = FootPlan(anchor, pitch, lift_height, stance, phase, final, toe, knee)
    return feet, frames


def between_feet(yaw, plan, standing, fps):
    """Return the body yaw (T,) radians facing between the feet where ``standing`` (T,) bool.

    Turning on the spot, the pelvis turns with the steps, never over planted feet: it faces the mean
    of the two feet's yaws (toe-out removed; a swinging foot's as it turns in the air), smoothed and
    eased in and out at the ``standing`` frames' edges over ``BETWEEN_FEET_SMOOTHING_S``. ``yaw`` (T,) is the
    pelvis plan's, ``plan`` from :func:`plan_feet`.
    """
    left, right = (plan[side].anchor[:, 2] - sign * TOE_OUT_RAD for side, sign in zip(SIDES, (1.0, -1.0)))
    between = yaw + wrap(left + 0.5 * wrap(right - left) - yaw)
    # Smoothed: the pelvis turns through each step, not in a burst as the swinging foot turns.
    between = gaussian_filter1d(between, BETWEEN_FEET_SMOOTHING_S * fps, mode="nearest")
    weight = gaussian_filter1d(standing.astype(np.float64), BETWEEN_FEET_SMOOTHING_S * fps, mode="nearest")
    return yaw + weight * wrap(between - yaw)


def walk(body, start: State, path, fps: float, rng: np.random.Generator, final_yaw: float | None = None,
         speed_mps: float | None = None, pace: float | None = None, style: str = "walk",
         turn_walking: bool = False, sideways: bool = False) -> Motion:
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
        Draws the ordinary cruising speed (``ORDINARY_SPEED_MPS``) unless ``speed_mps`` is given.
    final_yaw : float, optional
        Facing at the end (turns on the spot after arriving), radians.
    speed_mps : float, optional
        Cruising speed, m/s; stride and cadence follow it (``stride_length``).
    pace : float, optional
        The plot's walking speed relative to an ordinary walk (``Order.pace``; None: 1), applied
        to the drawn speed (:func:`paced_gait`): a walk asked past the walk-run transition runs.
    style : {"walk", "tiptoe"}
        ``"tiptoe"``: on the balls of the feet, short steps, soft knees (``TIPTOE_*``).
    turn_walking : bool
        Make the whole turn to ``final_yaw`` over the last steps (``WALKING_TURN_RATE``), not
        partly standing after arriving: backing onto a seat.
    sideways : bool
        Side steps: keep the start's facing along the path, turning to ``final_yaw`` over the last
        steps, a step every ``TURN_STEP_S``, the feet never crossing (``plan_feet``).

    Returns
    -------
    Motion
        ``end_state`` set; no segments (the caller records them). A pace faster or slower than
        this walker can go adds a ``pace`` check (asked and played speeds, ``gait`` walk or run) at
        frame 0.
    """
    if style not in STYLES:
        raise MotionError(f"unknown walking style {style!r}; use one of {STYLES}")
    rig = rig_for(body)
    ordinary = float(speed_mps if speed_mps is not None else rng.uniform(*ORDINARY_SPEED_MPS))
    style, speed, clamped = paced_gait(pace, ordinary, rig.leg_length, style)
    path = np.vstack([start.xy[None], np.asarray(path, dtype=np.float64).reshape(-1, 2)])
    keep = np.concatenate([[True], np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-6])
    path = path[keep]
    start_yaw = float(yaw_of(start.facing))
    longest_step = float(step_period(MIN_CADENCE_SPEED_FRACTION * speed, rig.leg_length))
    xy, yaw, speed_fraction, stop = _pelvis_plan(start.xy, start_yaw, path, fps, speed, final_yaw, longest_step,
                                                 turn_walking, sideways)
    start_feet = start.feet if start.feet is not None else np.stack(
        [foot_target(side, start.xy, start_yaw, 0.0) for side in SIDES])
    plan, frames = plan_feet(rig, start_feet, xy, yaw, speed_fraction, stop, fps, speed, style, sideways)
    xy, speed_fraction = xy[:frames], speed_fraction[:frames]
    yaw = between_feet(yaw[:frames], plan, speed_fraction < BETWEEN_FEET_SPEED_FRACTION, fps)
    rotations, root = animate_body(rig, xy, yaw, speed_fraction, plan, fps, start, speed, style)
    end_feet = np.stack([plan[side].anchor[-1] for side in SIDES])
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), facing_of(yaw[-1]), end_feet)
    checks = [{"kind": "goal", "frame": frames - 1, "xy": path[-1].copy()}]
    if clamped:
        checks.insert(0, {"kind": "pace", "frame": 0, "pace": 1.0 if pace is None else float(pace),
                          "asked_mps": round(ordinary * (1.0 if pace is None else pace), 3),
                          "played_mps": round(speed, 3), "gait": "run" if style == "run" else "walk"})
    return Motion(fps, root, rotations, end_state=end, checks=checks)


def stance_knee(phase, final, table_phase=STANCE_PHASE, table_deg=STANCE_KNEE_DEG):
    """Return the knee flexion (radians) a stance leg is given at stride ``phase`` since heel strike.

    The mocap curve (``table_phase``, ``table_deg``: the walk's by default); a ``final`` footfall
    (the walk stops on it) straightens to the relaxed stance over 0.3 of a stride after
    mid-stance. ``inf`` (never landed in this walk): the relaxed stance.

    Parameters
    ----------
    phase : (T,) float
    final : (T,) bool
    table_phase, table_deg : (k,) float
    """
    phase = np.asarray(phase, dtype=np.float64)
    held = np.where(np.isfinite(phase), phase, 10.0)
    walking = np.radians(np.interp(np.where(final, np.minimum(held, 0.45), held), table_phase, table_deg))
    settle = np.where(final | ~np.isfinite(phase), smoothstep((held - 0.45) / 0.3), 0.0)
    return walking + settle * (STAND_KNEE_RAD - walking)


def hips_heights(rig, root_xy, hips_rotation, feet, plan):
    """Return the hips height (T,) a walk asks for and the legs' reach limit (T,), metres.

    The leading stance leg (the one that struck last) sets the height so its knee follows
    :func:`stance_knee` (or the plan's own ``knee``); the trailing leg straightens and its heel rises
    as far as it must (:func:`push_off`), never higher than either leg reaches at
    ``MAX_LEG_STRETCH``: that is the second value (the caller takes the lower).

    Parameters
    ----------
    root_xy : (T, 2) float
    hips_rotation : (T, 4) float
    feet : dict
        ``{side: (ankle (T, 3), foot_rotation, toe_rotation)}``.
    plan : dict of str to FootPlan
    """
    phases = np.stack([plan[side].phase for side in SIDES], axis=1)
    knees = [stance_knee(phases[:, k], plan[side].final) if plan[side].knee is None else plan[side].knee
             for k, side in enumerate(SIDES)]
    wanted = np.stack([rig.hips_z_reaching(side, root_xy, hips_rotation, feet[side][0], rig.knee_reach(knees[k]))
                       for k, side in enumerate(SIDES)], axis=1)
    cap = np.min([rig.max_hip_height(side, root_xy, hips_rotation, feet[side][0]) for side in SIDES], axis=0)
    # The leg that struck last; the trailing one pushes off within its reach (``push_off``, the cap).
    gait = wanted[np.arange(len(phases)), np.argmin(phases, axis=1)]
    # Neither foot has struck yet: stand on the lower of the two.
    gait = np.where(np.isfinite(phases).any(axis=1), gait, wanted.min(axis=1))
    return gait, cap


def flown(height, cap, plan, fps):
    """Return a run's hips height (T,): ``height`` (T,) where a foot stands, a ballistic arc between
    the take-off and landing heights where none does (a flight), never above ``cap`` (T,), then
    rate-limited (``RUN_HIPS_MPS``). ``plan`` gives each foot's stance."""
    height = np.array(height, dtype=np.float64)
    standing = np.any([plan[side].stance for side in SIDES], axis=0)
    edges = np.flatnonzero(np.diff(np.concatenate([[1], standing.astype(np.int8), [1]])))
    for a, b in zip(edges[::2], edges[1::2]):
        if a == 0 or b >= len(height):
            continue
        tau = np.arange(a, b) - (a - 1.0)
        span = b - (a - 1.0)
        height[a:b] = (height[a - 1] + (height[b] - height[a - 1]) * tau / span
                       + 0.5 * GRAVITY * tau * (span - tau) / fps ** 2)
    return np.minimum(anticipated(np.minimum(height, cap), RUN_HIPS_MPS / fps), cap)


def anticipated(cap, per_frame):
    """Return the highest curve under ``cap`` (T,) that changes by at most ``per_frame`` a frame.

    The hips start down before a leg's reach demands it (a foot about to land far ahead)
    instead of dropping in a frame or two.
    """
    envelope = np.array(cap, dtype=np.float64)
    for t in range(1, len(envelope)):
        envelope[t] = min(envelope[t], envelope[t - 1] + per_frame)
    for t in range(len(envelope) - 2, -1, -1):
        envelope[t] = min(envelope[t], envelope[t + 1] + per_frame)
    return envelope


def hip_offset(rig, side, hips_rotation) -> np.ndarray:
    """Return the ``side`` hip joint's offset (T, 3) metres from the hips joint turned by ``hips_rotation`` (T, 4)."""
    return np.einsum("tij,j->ti", quat_to_matrix(hips_rotation) @ rig.body.bind_transforms[0, :3, :3].T,
                     rig.foot[side]["hip"])


def push_off(rig, side, foot_plan, root_xy, height, hips_rotation, iterations: int = 12):
    """Return a foot's world placement with the heel raised further where the leg cannot reach it.

    A trailing foot that the hips at ``height`` would over-stretch pushes off harder: its heel
    rises (pitch about the planted ball, up to ``MAX_PUSH_OFF_RAD``) until the ankle is within
    ``MAX_LEG_STRETCH`` of the leg, so the pelvis need not drop for it.

    Parameters
    ----------
    foot_plan : FootPlan
    root_xy : (T, 2) float
    height : (T,) float
        Hips height the gait asks for, metres.
    hips_rotation : (T, 4) float

    Returns
    -------
    tuple
        ``(ankle (T, 3), foot_rotation (T, 3, 3), toe_rotation (T, 3, 3))`` as ``Rig.foot_world``.
    """
    anchor, pitch, lift, stance, toe = (foot_plan.anchor, foot_plan.pitch, foot_plan.lift, foot_plan.stance,
                                        foot_plan.toe)
    hip = np.column_stack([root_xy, height]) + hip_offset(rig, side, hips_rotation)
    reach = MAX_LEG_STRETCH * rig.leg_length
    ankle = rig.foot_world(side, anchor, pitch, lift, toe)[0]
    short = stance & (pitch <= 0) & (np.linalg.norm(ankle - hip, axis=1) > reach)
    if short.any():
        low, high = pitch[short].copy(), np.full(short.sum(), -MAX_PUSH_OFF_RAD)
        for _ in range(iterations):
            middle = 0.5 * (low + high)
            ankle = rig.foot_world(side, anchor[short], middle, lift[short], stance_toe(middle))[0]
            far = np.linalg.norm(ankle - hip[short], axis=1) > reach
            low, high = np.where(far, middle, low), np.where(far, high, middle)
        pitch, toe = pitch.copy(), toe.copy()
        pitch[short] = np.minimum(pitch[short], high)
        toe[short] = stance_toe(pitch[short])
    return rig.foot_world(side, anchor, pitch, lift, toe)


def animate_body(rig, xy, yaw, speed_fraction, plan, fps, start: State | None = None, cruise_mps: float = 1.2,
                 style: str = "walk"):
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
    plan : dict of str to FootPlan
        From :func:`plan_feet`.
    start : State, optional
        Blended in over the first ``BLEND_IN_FRAMES`` frames (upper body and hips height).
    cruise_mps : float
        Cruising speed, m/s: sets arm swing, trunk rotation, elbow flexion and lean (``STYLE_SPEED_MPS``).
    style : {"walk", "tiptoe", "run"}
        A tiptoe's upper body leans further, bends the elbows, swings the arms half as much
        (``TIPTOE_*``); a run's bends the elbows, swings wider and leans (``RUN_*``), and its hips
        fly between footfalls.
    """
    frames = len(xy)
    feet = {side: plan[side].world(rig, side) for side in SIDES}
    forward = np.column_stack([facing_of(yaw), np.zeros(frames)])
    left_vector = np.column_stack([np.cos(yaw), np.sin(yaw)])
    ankle_left, ankle_right = feet["Left"][0], feet["Right"][0]
    stride = np.sum((ankle_left - ankle_right) * forward, axis=1)
    walking = gaussian_filter1d(speed_fraction, 0.1 * fps, mode="nearest")
    # The feet's separation over a cruising step: -1..1 over a stride, the beat arms and trunk follow
    # (a run's feet are furthest apart in the air, well short of a step: its own widest separation).
    walk_step = 0.5 * float(stride_length(cruise_mps, rig.leg_length))
    gait_step = stride_share(style) * walk_step
    if style == "run" and (walking > 0.9).any():
        gait_step = max(float(np.percentile(np.abs(stride[walking > 0.9]), 95)), 0.05)
    beat = stride / gait_step
    arm_swing, pelvis_twist, elbow, lean = (float(np.interp(cruise_mps, STYLE_SPEED_MPS, table))
                                            for table in (ARM_SWING_RAD, PELVIS_TWIST_PER_M, ELBOW_FLEXION_RAD,
                                                          LEAN_RAD))
    if style == "tiptoe":
        arm_swing, elbow, lean = 0.5 * arm_swing, elbow + TIPTOE_ELBOW_RAD, lean + TIPTOE_LEAN_RAD
    if style == "run":
        arm_swing, elbow, lean = RUN_ARM_SWING_RAD, RUN_ELBOW_RAD, RUN_LEAN_RAD

    # Sway the pelvis over the stance foot.
    weights = np.column_stack([plan[s].stance for s in SIDES]).astype(np.float64)
    weights = gaussian_filter1d(weights, 0.06 * fps, axis=0, mode="nearest") + 1e-3
    support = (weights[:, :1] * ankle_left[:, :2] + weights[:, 1:] * ankle_right[:, :2]) / weights.sum(axis=1, keepdims=True)
    lateral = np.clip(np.sum((support - xy) * left_vector, axis=1), -0.12, 0.12)
    sway = gaussian_filter1d(0.3 * lateral, 0.08 * fps, mode="nearest")
    root_xy = xy + sway[:, None] * left_vector

    yaw_rate = np.gradient(np.unwrap(yaw)) * fps
    # The pelvis turns with the beat as far as a walk's feet separation at this speed would turn it.
    twist = -pelvis_twist * walk_step * beat
    # The pelvis drops on the swing side (``LIST_PER_SWAY``).
    hips_rotation = rig.root_rotation(yaw + twist, pitch=lean * walking, roll=(style != "run") * LIST_PER_SWAY * sway)
    wanted, _ = hips_heights(rig, root_xy, hips_rotation, feet, plan)
    feet = {side: push_off(rig, side, plan[side], root_xy, wanted, hips_rotation) for side in SIDES}
    wanted, cap = hips_heights(rig, root_xy, hips_rotation, feet, plan)
    if style == "run":
        height = flown(np.minimum(wanted, cap), cap, plan, fps)
    else:
        rate = MAX_HIPS_DROP_LEG_PER_STEP * rig.leg_length / float(step_period(cruise_mps, rig.leg_length))
        height = np.minimum(wanted, anticipated(cap, rate / fps))
    root = np.column_stack([root_xy, height])

    rotations = rig.base(frames)
    rotations[:, 0] = hips_rotation
    for name, share in (("Spine", 0.3), ("Spine1", 0.35), ("Spine2", 0.35)):
        rig.rotate(rotations, name, Z_AXIS, -THORAX_COUNTER * twist * share)
        rig.rotate(rotations, name, Y_AXIS, np.clip(0.05 * yaw_rate * walking, -0.08, 0.08) * share)
        rig.rotate(rotations, name, X_AXIS, -0.02 * walking * share)
    breathing = 0.012 * np.sin(2 * np.pi * 0.25 * np.arange(frames) / fps)
    rig.rotate(rotations, "Spine1", X_AXIS, breathing)
    rig.rotate(rotations, "Head", X_AXIS, 0.06 * walking)
    for side, sign in (("Left", -1.0), ("Right", 1.0)):
        swing = arm_swing * np.clip(sign * beat / 0.86, -1.0, 1.0)
        rig.rotate(rotations, f"{side}Arm", X_AXIS, -swing)
        rig.rotate(rotations, f"{side}ForeArm", X_AXIS, -(elbow * walking + np.maximum(swing, 0)))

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
