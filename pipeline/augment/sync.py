"""Motion synchronisation (paper §3.3, §C.2): length alignment before interactions and
slerp buffers at every seam between generator clips.

Alignment first: before each interaction the partner whose interaction clip starts
earlier lingers near its goal until the other arrives, so both start on the same frame; an
order with ``after`` links lingers until those orders end, and orders linked by ``together``
start on the same frame (motion already schedules them so; sync keeps it so).
The lingering frames are made here, not frozen: a weight shift held by leg IK, a small
step to face the partner (the locomotion generator's own stepping, as upstream's
"hovering" primitives), and the head turning to look at the partner.

Then every seam gets the paper's buffer: the first frames of the later clip are replaced
by a slerp (rotations, shortest arc) and lerp (root) from the earlier clip's last frame
to the later clip's frame ``w``, weights ``1/(w+1) .. w/(w+1)``; ``w`` is 4 (upstream's
0.2/0.4/0.6/0.8), widened only where the seam's peak joint speed would still exceed
``SEAM_SPEED_RATIO`` times the clips' own peaks.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.augment.timeline import Timeline, interactions
from pipeline.body.kinematics import forward_kinematics, heading
from pipeline.body.quaternion import slerp, smoothstep
from pipeline.motion.pose import SIDES, Z_AXIS, rig_for, yaw_of

BUFFER_FRAMES = 4
MAX_BUFFER_FRAMES = 16
SEAM_SPEED_RATIO = 1.5
#: Lingering: lateral weight shift amplitude (m), its period range (s), head turn limit (rad).
SWAY_M = 0.018
SWAY_PERIOD_S = (3.0, 4.5)
LOOK_LIMIT_RAD = np.radians(65)
#: A lingering character steps towards its partner by this much when time allows, metres.
STEP_M = 0.2
#: Hips lower than this fraction of their standing height mean the character is seated.
SEATED_FRACTION = 0.8


def angular_speed(rotations, fps: float) -> np.ndarray:
    """Return each joint's angular speed between consecutive frames, (T-1, J) rad/s.

    Parameters
    ----------
    rotations : (T, J, 4) float
        Unit quaternions (w, x, y, z).
    """
    rotations = np.asarray(rotations, dtype=np.float64)
    dot = np.abs(np.sum(rotations[1:] * rotations[:-1], axis=-1))
    return 2.0 * np.arccos(np.clip(dot, 0.0, 1.0)) * fps


def _peak(speed, start, end) -> float:
    """Peak speed over transitions ``[start, end)`` (transition k is frame k -> k+1)."""
    start, end = max(start, 0), min(end, len(speed))
    return float(speed[start:end].max()) if end > start else 0.0


@dataclass(frozen=True)
class Seam:
    """A blended seam: the later clip's first frame, buffer width and peak speed ratio."""

    frame: int
    window: int
    ratio: float

    def to_json(self) -> dict:
        return {"frame": self.frame, "window": self.window, "ratio": round(self.ratio, 4)}


def seam_ratio(rotations, fps: float, before: tuple[int, int], after: tuple[int, int], window: int) -> float:
    """Return the seam's peak joint speed over the larger of the two clips' own peaks.

    The seam covers the transitions from the earlier clip's last frame through the
    buffer into the later clip (``after[0] - 1`` .. ``after[0] + window``); each clip's
    own peak is taken over its frames outside that stretch.

    Parameters
    ----------
    rotations : (T, J, 4) float
    before, after : (int, int)
        The two clips' ``[start, end)`` frames; ``before[1] == after[0]``.
    window : int
        Buffer frames at the start of the later clip.
    """
    speed = angular_speed(rotations, fps).max(axis=1)
    seam = after[0]
    own = max(_peak(speed, before[0], seam - 1), _peak(speed, seam + window + 1, after[1] - 1))
    return _peak(speed, seam - 1, seam + window + 1) / max(own, 1e-3)


def _buffer(rotations, root, seam: int, window: int) -> tuple[np.ndarray, np.ndarray]:
    """Frames ``seam .. seam+window-1`` interpolated from ``seam-1`` to ``seam+window``."""
    weights = np.arange(1, window + 1) / (window + 1)
    rotations, root = rotations.copy(), root.copy()
    first, last = seam - 1, seam + window
    rotations[seam:last] = slerp(rotations[first][None], rotations[last][None], weights[:, None])
    root[seam:last] = root[first] + weights[:, None] * (root[last] - root[first])
    return rotations, root


def blend_seams(timeline: Timeline, fps: float) -> tuple[Timeline, list[Seam]]:
    """Return the timeline with a slerp buffer at every seam between consecutive segments."""
    rotations, root = timeline.rotations, timeline.root
    seams = []
    segments = sorted(timeline.segments, key=lambda s: s.start)
    for previous, clip in zip(segments, segments[1:]):
        longest = min(MAX_BUFFER_FRAMES, clip.end - clip.start - 1)
        if clip.start == 0 or longest < 1:
            continue
        before, after = (previous.start, previous.end), (clip.start, clip.end)
        best = None
        for window in range(min(BUFFER_FRAMES, longest), longest + 1):
            candidate = _buffer(rotations, root, clip.start, window)
            ratio = seam_ratio(candidate[0], fps, before, after, window)
            if best is None or ratio < best[2]:
                best = (candidate, window, ratio)
            if ratio <= SEAM_SPEED_RATIO:
                best = (candidate, window, ratio)
                break
        (rotations, root), window, ratio = best
        seams.append(Seam(clip.start, window, ratio))
    return Timeline(timeline.name, rotations, root, timeline.segments, timeline.orders, timeline.order_frames,
                    timeline.checks), seams


def _feet_held(body, world) -> dict:
    """Foot targets for ``Rig.solve_legs`` holding both feet where they are in ``world`` (J, 4, 4)."""
    feet = {}
    for side in SIDES:
        foot, toe = body.joint_index(f"{side}Foot"), body.joint_index(f"{side}ToeBase")
        feet[side] = (world[foot, :3, 3], world[foot, :3, :3], world[toe, :3, :3])
    return feet


def _state_of(body, rotations, root):
    """The motion ``State`` of a standing pose: facing and planted foot anchors from FK."""
    from pipeline.motion.types import State

    world = forward_kinematics(body, rotations[None], root[None])[0]
    anchors = []
    for side in SIDES:
        foot = body.joint_index(f"{side}Foot")
        forward = world[foot, :3, :3] @ body.bind_transforms[foot, :3, :3].T @ np.array([0.0, -1.0, 0.0])
        anchors.append([world[foot, 0, 3], world[foot, 1, 3], float(yaw_of(forward[:2]))])
    return State(rotations.astype(np.float32), root.astype(np.float32), heading(body, world[None])[0],
                 np.array(anchors))


def _idle(body, rotations, root, frames: int, rng, fps: float, standing: bool) -> tuple[np.ndarray, np.ndarray]:
    """Hold a pose for ``frames`` with a slow weight shift (feet kept by IK) and breathing."""
    rig = rig_for(body)
    t = np.arange(frames) / fps
    envelope = np.sin(np.pi * (np.arange(frames) + 1) / (frames + 1)) ** 2
    held = np.repeat(rotations[None], frames, axis=0).astype(np.float64)
    rig.rotate(held, "Spine1", np.array([1.0, 0.0, 0.0]), np.radians(0.8) * np.sin(2 * np.pi * t / 4.0 + rng.uniform(0, 2 * np.pi)))
    path = np.repeat(root[None], frames, axis=0).astype(np.float64)
    if not standing:
        return held, path
    world = forward_kinematics(body, rotations[None], root[None])[0]
    yaw = float(yaw_of(heading(body, world[None])[0]))
    left = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    sway = SWAY_M * envelope * np.sin(2 * np.pi * t / rng.uniform(*SWAY_PERIOD_S))
    path += sway[:, None] * left[None]
    rig.rotate(held, "Hips", np.array([0.0, 1.0, 0.0]), -1.5 * sway)
    feet = {side: tuple(np.repeat(part[None], frames, axis=0) for part in parts)
            for side, parts in _feet_held(body, world).items()}
    return rig.solve_legs(held, path, feet), path


def linger(body, rotations, root, partner_xy, frames: int, rng, fps: float, walkable=None) -> tuple[np.ndarray, np.ndarray]:
    """Return ``frames`` of lingering from a last pose, facing and looking at the partner.

    Standing: a weight shift, a small step towards the partner (ending facing them)
    when there is time and floor for it, then another weight shift. Seated: breathing.
    The head turns towards the partner throughout, easing in and out.

    Parameters
    ----------
    body : BodyModel
    rotations : (J, 4) float
        The last pose before lingering.
    root : (3,) float
        Its root position, metres.
    partner_xy : (2,) float
        Where the partner will be when the interaction starts, metres.
    frames : int
    rng : numpy.random.Generator
    fps : float
    walkable : WalkableGrid, optional
        Where the small step may go; without it the character steps on the spot.

    Returns
    -------
    rotations : (frames, J, 4) float64
    root : (frames, 3) float64
    """
    from pipeline.motion.locomotion import walk

    rig = rig_for(body)
    standing = root[2] > SEATED_FRACTION * rig.hips_height
    parts_rotations, parts_root = [], []
    step = None
    if standing and frames > 2 * fps:
        toward = np.asarray(partner_xy, dtype=np.float64) - root[:2]
        distance = np.linalg.norm(toward)
        goal = root[:2] + toward / max(distance, 1e-6) * min(STEP_M, max(distance - 0.9, 0.0))
        if walkable is not None and not walkable.is_walkable(goal[None])[0]:
            goal = root[:2].copy()
        step = walk(body, _state_of(body, rotations, root), goal[None], fps, rng,
                    final_yaw=float(yaw_of(toward)), speed_mps=0.6)
        if step.frames > frames - fps:
            step = None
    if step is None:
        parts_rotations, parts_root = _idle(body, rotations, root, frames, rng, fps, standing)
    else:
        first = (frames - step.frames) // 2
        a = _idle(body, rotations, root, first, rng, fps, True)
        end_rotations, end_root = step.joint_rotations[-1].astype(np.float64), step.root_translation[-1].astype(np.float64)
        b = _idle(body, end_rotations, end_root, frames - first - step.frames, rng, fps, True)
        parts_rotations = np.concatenate([a[0], step.joint_rotations, b[0]])
        parts_root = np.concatenate([a[1], step.root_translation, b[1]])
    return _look_at(body, parts_rotations, parts_root, partner_xy, fps), parts_root


def _look_at(body, rotations, root, target_xy, fps: float) -> np.ndarray:
    """Turn neck and head towards ``target_xy``, within ``LOOK_LIMIT_RAD``, easing in and out."""
    rig = rig_for(body)
    world = forward_kinematics(body, rotations, root)
    facing = heading(body, world)
    wanted = yaw_of(np.asarray(target_xy, dtype=np.float64)[None] - root[:, :2])
    turn = np.angle(np.exp(1j * (wanted - yaw_of(facing))))
    frames = len(root)
    ease = smoothstep(np.arange(frames) / (0.8 * fps)) * smoothstep((frames - 1 - np.arange(frames)) / (0.5 * fps))
    angle = np.clip(turn, -LOOK_LIMIT_RAD, LOOK_LIMIT_RAD) * ease
    rotations = np.array(rotations, dtype=np.float64)
    rig.rotate(rotations, "Neck", Z_AXIS, 0.4 * angle)
    rig.rotate(rotations, "Head", Z_AXIS, 0.6 * angle)
    return rotations


def _late_orders(timelines: dict[str, Timeline]):
    """Yield ``(character, order index, frames, partner, partner frame)`` for every order that starts too early.

    An order with ``after`` links must start no earlier than those orders end; two orders
    linked by ``together`` start on the same frame (the earlier waits for the later).
    ``partner``/``partner frame``: whom the waiting character looks at, and when.
    """
    for name in sorted(timelines):
        timeline = timelines[name]
        for index, row in enumerate(timeline.orders):
            start = timeline.order_frames[index][0]
            for other, other_index in row.get("after") or ():
                end = timelines[other].order_frames[other_index][1]
                if end > start:
                    yield name, index, end - start, other, end - 1
            for other, other_index in row.get("together") or ():
                other_start = timelines[other].order_frames[other_index][0]
                if other_start > start:
                    yield name, index, other_start - start, other, other_start
                elif start > other_start:
                    yield other, other_index, start - other_start, name, start


def align(timelines: dict[str, Timeline], bodies: dict, fps: float, rng_factory, walkable=None) -> tuple[dict, list[dict]]:
    """Return timelines where both partners of every interaction start it on the same frame, and where
    every order starts after the orders of its ``after`` links end and with those of its ``together`` links.

    Parameters
    ----------
    timelines : dict of str to Timeline
    bodies : dict of str to BodyModel
    fps : float
    rng_factory : callable
        ``rng_factory(character, order_index) -> numpy.random.Generator``.
    walkable : WalkableGrid, optional

    Returns
    -------
    timelines : dict of str to Timeline
    lingers : list of dict
        ``{character, order, frames, at}`` per lingering inserted.
    """
    timelines = dict(timelines)
    lingers = []
    pairs = interactions(timelines)

    def wait(name, order, at, frames, partner_xy, prolong):
        # An interaction's early partner may step towards the other; a wait for an order stays put
        # (its next clip starts where the character stands).
        timeline = timelines[name]
        last = max(at - 1, 0)
        if prolong:
            rotations, root = linger(bodies[name], timeline.rotations[last], timeline.root[last], partner_xy,
                                     frames, rng_factory(name, order), fps, walkable)
        else:
            standing = timeline.root[last, 2] > SEATED_FRACTION * rig_for(bodies[name]).hips_height
            rotations, root = _idle(bodies[name], timeline.rotations[last], timeline.root[last], frames,
                                    rng_factory(name, order), fps, standing)
            rotations = _look_at(bodies[name], rotations, root, partner_xy, fps)
        timelines[name] = timeline.insert(at, rotations, root, "linger", prolong=prolong)
        lingers.append({"character": name, "order": order, "at": at, "frames": frames})

    constrained = sum(len(row.get("after") or ()) + len(row.get("together") or ())
                      for timeline in timelines.values() for row in timeline.orders)
    for _ in range(2 * (len(pairs) + constrained) + 1):
        changed = False
        for pair in sorted(pairs, key=lambda p: max(timelines[p.a].interaction_span(p.order_a)[0],
                                                    timelines[p.b].interaction_span(p.order_b)[0])):
            start_a = timelines[pair.a].interaction_span(pair.order_a)[0]
            start_b = timelines[pair.b].interaction_span(pair.order_b)[0]
            if start_a == start_b:
                continue
            early, order, other, other_start = ((pair.a, pair.order_a, pair.b, start_b) if start_a < start_b
                                                else (pair.b, pair.order_b, pair.a, start_a))
            wait(early, order, min(start_a, start_b), abs(start_a - start_b),
                 timelines[other].root[other_start, :2], True)
            changed = True
        for name, order, frames, other, other_frame in _late_orders(timelines):
            partner = timelines[other]
            wait(name, order, timelines[name].order_frames[order][0], frames,
                 partner.root[min(other_frame, partner.frames - 1), :2], False)
            changed = True
            break
        if not changed:
            break
    return timelines, lingers


def synchronise(timelines: dict[str, Timeline], bodies: dict, fps: float, rng_factory,
                walkable=None) -> tuple[dict, dict]:
    """Return aligned, seam-blended timelines and a report ``{"lingers": [...], "seams": {char: [...]}}``."""
    aligned, lingers = align(timelines, bodies, fps, rng_factory, walkable)
    blended, seams = {}, {}
    for name, timeline in aligned.items():
        blended[name], found = blend_seams(timeline, fps)
        seams[name] = [seam.to_json() for seam in found]
    return blended, {"lingers": lingers, "seams": seams}
