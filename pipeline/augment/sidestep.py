"""A walker stepping aside: its walk laid along a path offset sideways, its feet re-planted there.

The offset is a function of where the walker is along its own path (the arc length of its
pelvis path, smoothed of the sway from foot to foot), not of time: the floor itself is
mapped, each point moved aside by the offset at its place along the path. So a foot that
stands still stays still (its place along the path does not change while it stands), each
step lands where the offset path puts it, and the body turns with the new path's heading.
The pelvis is moved and turned rigidly; each leg is solved to its mapped ankle (two-bone IK,
the knee in the plane it had) and the foot is turned by the path's turn where it stands, so
the steps themselves go aside, as a person's do, instead of the whole body sliding over
planted feet. How steeply the path may veer is the caller's (``collision.MAX_SIDESTEP_SLOPE``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from pipeline.augment.timeline import Timeline
from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.quaternion import axis_angle_to_quat, matrix_to_quat, quat_multiply, smoothstep
from pipeline.body.skinning import skin
from pipeline.metrics.physical import FOOT_MARKERS_PER_FOOT, foot_support, foot_thresholds
from pipeline.motion.locomotion import arc_length
from pipeline.motion.pose import SIDES, rot_z

#: The pelvis path is smoothed over this (a Gaussian's sigma, seconds) before the offset is laid
#: along it: the pelvis sways over each stance foot, but that is not where the walker goes.
PATH_SMOOTHING_S = 0.25
#: A foot's place along the path is the path point nearest it within this many seconds of its
#: frame (a path that comes back near itself is not confused with its other pass).
FOOT_WINDOW_S = 1.0
#: Over a swing, a foot leaves its support phase's map for the floor's map at its ankle within this many frames.
SWING_FADE_FRAMES = 4
#: A foot's target nearer than this to where it was (metres, or rotation matrix entries) has not moved.
UNMOVED_M = 1e-9
#: Tangents of a path moving less than this per frame are carried on from the last one that moved, metres.
MIN_STEP_M = 1e-5


def path_along(root_xy, fps: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the smoothed pelvis path of a walk, its unit tangents and arc length per frame.

    Parameters
    ----------
    root_xy : (n, 2) float
        The root's horizontal position per frame, metres.
    fps : float

    Returns
    -------
    path : (n, 2) float64
        Metres.
    tangent : (n, 2) float64
        Unit vectors; where the path stands still, the last moving frame's (or the first's).
    arc : (n,) float64
        Arc length from the first frame, metres, non-decreasing.
    """
    path = gaussian_filter1d(np.asarray(root_xy, dtype=np.float64), PATH_SMOOTHING_S * fps, axis=0, mode="nearest")
    arc = arc_length(path)
    gradient = np.gradient(path, axis=0) if len(path) > 1 else np.zeros_like(path)
    length = np.linalg.norm(gradient, axis=1)
    moving = length > MIN_STEP_M
    if not moving.any():
        return path, np.tile([1.0, 0.0], (len(path), 1)), arc
    carried = np.maximum.accumulate(np.where(moving, np.arange(len(path)), -1))
    carried = np.where(carried < 0, np.flatnonzero(moving)[0], carried)
    return path, gradient[carried] / length[carried][:, None], arc


def eased_share(arc, knots) -> tuple[np.ndarray, np.ndarray]:
    """Return the share (n,) of the full offset at arc lengths ``arc`` (n,) and its slope (n,) per metre.

    ``knots`` (4,) non-decreasing metres: the share eases in (``smoothstep``) from 0 at the first
    to 1 at the second, holds to the third and eases back to 0 at the fourth.
    """
    arc = np.asarray(arc, dtype=np.float64)
    s0, s1, s2, s3 = knots
    rise, fall = np.clip((arc - s0) / (s1 - s0), 0.0, 1.0), np.clip((s3 - arc) / (s3 - s2), 0.0, 1.0)
    share = np.where(arc < s1, smoothstep(rise), np.where(arc > s2, smoothstep(fall), 1.0))
    slope = np.where(arc < s1, 6 * rise * (1 - rise) / (s1 - s0),
                     np.where(arc > s2, -6 * fall * (1 - fall) / (s3 - s2), 0.0))
    return share, slope


def _turn(tangent, slope, aside) -> np.ndarray:
    """Return the signed angle (n,) radians from the path's heading ``tangent`` (n, 2) to the offset
    path's, whose offset grows by ``slope`` (n,) times ``aside`` (2,) per metre along the path."""
    new = tangent + slope[:, None] * np.asarray(aside)[None]
    return np.arctan2(tangent[:, 0] * new[:, 1] - tangent[:, 1] * new[:, 0], np.sum(tangent * new, axis=1))


def _place_along(points, frames, path, tangent, arc, window: int) -> tuple[np.ndarray, np.ndarray]:
    """Return where points (n, 2) lie along a path (m, 2): arc length (n,) metres and the nearest
    path frame (n,), searched within ``window`` frames of each point's own (``frames`` (n,) int)."""
    count = len(path)
    near = np.clip(np.asarray(frames)[:, None] + np.arange(-window, window + 1)[None], 0, count - 1)
    nearest = near[np.arange(len(near)), np.argmin(np.linalg.norm(path[near] - points[:, None], axis=2), axis=1)]
    along = arc[nearest] + np.sum((points - path[nearest]) * tangent[nearest], axis=1)
    return np.clip(along, arc[np.maximum(nearest - 1, 0)], arc[np.minimum(nearest + 1, count - 1)]), nearest


def _phase_maps(support) -> tuple[np.ndarray, np.ndarray]:
    """Return, per frame, the support phase whose map a foot takes and how much of the point map it
    blends in instead, ``(phase frame (n,) int, point share (n,) float)``.

    Inside a support phase the share is 0 (the foot is carried by its phase's one map); over a
    swing it rises to 1 within ``SWING_FADE_FRAMES`` of either phase it leaves or lands in,
    the nearer one's map carried meanwhile; with no phase at all, the point map alone.
    """
    count = len(support)
    frames = np.arange(count)
    before = np.maximum.accumulate(np.where(support, frames, -1))
    after = np.minimum.accumulate(np.where(support, frames, count)[::-1])[::-1]
    since = np.where(before >= 0, frames - before, np.inf)
    until = np.where(after < count, after - frames, np.inf)
    nearest = np.where(since <= until, before, after)
    gap = np.minimum(since, until)
    share = np.where(np.isfinite(gap), smoothstep(gap / SWING_FADE_FRAMES), 1.0)
    return np.clip(nearest, 0, count - 1), share


@dataclass(frozen=True)
class Foot:
    """One foot over a walk, placed along its path (what a sidestep's offset does not change).

    Attributes
    ----------
    ankle : (n, 4, 4) float64
        The ankle joint's world transforms.
    along, nearest : (n,) float64, (n,) int
        The ankle's place along the path (metres) and the nearest path frame.
    pivot : (n, 2) float64
        The point its map turns about: the ankle in a swing, the support phase's supporting
        markers' mean (fixed for the phase) while it stands.
    pivot_along, pivot_nearest : (n,) float64, (n,) int
        The pivot's place along the path and nearest path frame.
    phase : (n,) int
        The support frame whose map the foot is carried by (:func:`_phase_maps`).
    blend : (n,) float64
        How much of the floor's map at the ankle it takes instead, in [0, 1].
    """

    ankle: np.ndarray
    along: np.ndarray
    nearest: np.ndarray
    pivot: np.ndarray
    pivot_along: np.ndarray
    pivot_nearest: np.ndarray
    phase: np.ndarray
    blend: np.ndarray


@dataclass(frozen=True)
class Walk:
    """A walk's frames ``[first, last)`` as sidesteps along it need them (made once by :func:`walk_along`).

    Attributes
    ----------
    body : BodyModel
    timeline : Timeline
    first, last : int
    path, tangent, arc : (n, 2), (n, 2), (n,) float64
        From :func:`path_along`.
    feet : dict of str to Foot
        Per side (``SIDES``).
    """

    body: object
    timeline: Timeline
    first: int
    last: int
    path: np.ndarray
    tangent: np.ndarray
    arc: np.ndarray
    feet: dict


def walk_along(body, timeline: Timeline, first: int, last: int, fps: float) -> Walk:
    """Return the walk of ``timeline`` on frames ``[first, last)`` with its feet placed along its path."""
    path, tangent, arc = path_along(timeline.root[first:last, :2], fps)
    world = forward_kinematics(body, timeline.rotations[first:last], timeline.root[first:last])
    markers = skin(body, world, "markers")
    supporting = foot_support(markers, foot_thresholds(body))
    window = int(round(FOOT_WINDOW_S * fps))
    frames = np.arange(last - first)
    feet = {}
    for side in SIDES:
        ankle = world[:, body.joint_index(f"{side}Foot")]
        along, nearest = _place_along(ankle[:, :2, 3], frames, path, tangent, arc, window)
        columns = slice(0, FOOT_MARKERS_PER_FOOT) if side == "Right" else slice(FOOT_MARKERS_PER_FOOT, None)
        support = supporting[:, columns]
        sole = markers[:, list(FOOT_MARKER_INDICES)][:, columns, :2]
        touching = support.any(axis=1)
        pivot, pivot_along, pivot_nearest = ankle[:, :2, 3].copy(), along.copy(), nearest.copy()
        edges = np.diff(np.concatenate([[0], touching.astype(np.int8), [0]]))
        for start, end in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
            centre = sole[start:end][support[start:end]].mean(axis=0)
            place, index = _place_along(centre[None], frames[[(start + end) // 2]], path, tangent, arc, window)
            pivot[start:end], pivot_along[start:end], pivot_nearest[start:end] = centre, place[0], index[0]
        phase, blend = _phase_maps(touching)
        feet[side] = Foot(ankle, along, nearest, pivot, pivot_along, pivot_nearest, phase, blend)
    return Walk(body, timeline, first, last, path, tangent, arc, feet)


def _foot_target(walk: Walk, foot: Foot, aside, knots) -> tuple[np.ndarray, np.ndarray]:
    """Return where a foot goes on the offset path: ankle positions (n, 3) and foot world rotations (n, 3, 3).

    Each support phase is carried by one rigid map, the floor's map at the phase's supporting
    markers: turned about them by the offset path's turn there and moved by the offset there,
    so a foot planted in the walk is planted on the new path. Over a swing the foot follows the
    floor's map at its ankle, blended from and into its phases' maps.
    """
    share, slope = eased_share(foot.along, knots)
    turn = _turn(walk.tangent[foot.nearest], slope, aside)
    pivot_share, pivot_slope = eased_share(foot.pivot_along, knots)
    pivot_turn = _turn(walk.tangent[foot.pivot_nearest], pivot_slope, aside)[foot.phase]
    pivot = foot.pivot[foot.phase]
    xy = foot.ankle[:, :2, 3]
    carried = pivot + np.einsum("nij,nj->ni", rot_z(pivot_turn)[:, :2, :2], xy - pivot) \
        + pivot_share[foot.phase][:, None] * aside[None]
    blend = foot.blend[:, None]
    moved = (1 - blend) * carried + blend * (xy + share[:, None] * aside[None])
    angle = (1 - foot.blend) * pivot_turn + foot.blend * turn
    return np.column_stack([moved, foot.ankle[:, 2, 3]]), rot_z(angle) @ foot.ankle[:, :3, :3]


def root_aside(walk: Walk, aside, knots) -> np.ndarray:
    """Return the walk's root positions (n, 3) stepping aside by ``aside`` (2,) metres eased at ``knots`` (4,)."""
    share, _ = eased_share(walk.arc, knots)
    root = walk.timeline.root[walk.first:walk.last].copy()
    root[:, :2] += share[:, None] * np.asarray(aside, dtype=np.float64)[None]
    return root


def step_aside(walk: Walk, aside, knots) -> tuple[Timeline, int, int]:
    """Return the walk's timeline stepping aside along its path, and the frames it changed.

    Parameters
    ----------
    walk : Walk
        The walk's frames (between its goals); nothing outside them moves.
    aside : (2,) float
        The full offset, world xy metres.
    knots : (4,) float
        Where along the walk's smoothed pelvis path (metres from its first frame, as
        :func:`path_along`) the offset eases in, is full, starts easing back, is gone
        (:func:`eased_share`). They should lie inside the walk, away from its ends.

    Returns
    -------
    timeline : Timeline
    start, end : int
        The ``[start, end)`` shot frames that changed (``start == end`` when none did).
    """
    aside = np.asarray(aside, dtype=np.float64)
    body, timeline = walk.body, walk.timeline
    share, slope = eased_share(walk.arc, knots)
    targets = {side: _foot_target(walk, foot, aside, knots) for side, foot in walk.feet.items()}
    moved = (share > 0) | (slope != 0)
    for side, (position, orientation) in targets.items():
        ankle = walk.feet[side].ankle
        moved |= (np.abs(position - ankle[:, :3, 3]).max(axis=1) > UNMOVED_M) \
            | (np.abs(orientation - ankle[:, :3, :3]).max(axis=(1, 2)) > UNMOVED_M)
    if not moved.any():
        return timeline, walk.first, walk.first
    keep = slice(np.flatnonzero(moved)[0], np.flatnonzero(moved)[-1] + 1)
    frames = slice(walk.first + keep.start, walk.first + keep.stop)
    rotations, root = timeline.rotations.copy(), timeline.root.copy()
    root[frames] = root_aside(walk, aside, knots)[keep]
    turn = _turn(walk.tangent[keep], slope[keep], aside)
    rotations[frames, 0] = quat_multiply(axis_angle_to_quat(np.column_stack([np.zeros((len(turn), 2)), turn])),
                                         rotations[frames, 0])
    part = rotations[frames]
    for side, (position, orientation) in targets.items():
        part = two_bone_ik(body, part, root[frames], f"{side.lower()}_leg", position[keep], keep_end_orientation=False)
        leg = forward_kinematics(body, part, root[frames])[:, body.joint_index(f"{side}Leg"), :3, :3]
        part[:, body.joint_index(f"{side}Foot")] = matrix_to_quat(np.swapaxes(leg, 1, 2) @ orientation[keep])
    rotations[frames] = part
    return (Timeline(timeline.name, rotations, root, timeline.segments, timeline.orders, timeline.order_frames,
                     timeline.checks), frames.start, frames.stop)
