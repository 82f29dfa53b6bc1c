"""Plot fidelity on a composed shot (issue 13): does what plays on screen do what the plot says?

One job: read a built shot's composed stage (every override layer applied, as a viewer sees it)
and answer the acceptance questions of issue 13 — who reaches whom in an interaction (or, where
nothing touches, who makes the gesture: a wave, a bow, being helped up), who walks up to whom, whether
an act done at someone or something faces it, whether a character is seen at the first frame, where each character is
at the first and last frame and at the end of a walk, whether a character stays by a place (the
whole shot or one order), in what order places are visited, whether a character sits or lies on
the place it was told to (and stands when told to get up), how far a character walks beyond the
straight line to a seat, how fast a walk goes against the ordinary walk ("rushes", "tiptoes"),
what interaction the motion matched, whether one order starts after another ends, and whether a
reply is made only after what it answers and a "while" pair is seen done at the same time (on the bodies).
Each answer is a ``Finding``: passed or not, the measured value, and one line saying what was
measured against what.

Positions are the pelvis (midpoint of the hips, ``pipeline.metrics.report.pelvis_positions``);
distances to a place are horizontal (xy) distances to the nearest world bounding box of any
object with that label (0 inside it), in metres.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pxr import Usd, UsdGeom

#: "within / by / at a place": pelvis within this of the place's bounds, metres (issue 13).
NEAR_M = 1.2
#: "two characters who each just sit walk <= 2 m more than the straight distance" (issue 13).
DETOUR_M = 2.0
#: One who walks to a seat and stops there (the pelvis slower than ``STOPPED_MPS`` after faster than
#: ``WALKING_MPS``, over ``PATH_SAMPLE_S``) is sitting or lying within ``SIT_DELAY_S`` seconds: the
#: turn onto it and going down (the demo's dithering, a walk along the sofa and a standing turn, took 7).
WALKING_MPS, STOPPED_MPS = 0.5, 0.25
SIT_DELAY_S = 3.5
#: "Walks over to Amy": the two pelvises within this of each other, metres (an interaction's
#: partners stand 0.5-1.2 m apart); the walker walks at least ``WALKED_M`` to get there.
PERSON_NEAR_M = 1.5
WALKED_M = 0.5
#: ... counted from the walker's last standstill before that: at least this long slower than ``STOPPED_MPS``, seconds.
STANDSTILL_S = 1.0
#: "Nods at Jack": the body faces the aim within this, degrees, over the order from this share on.
FACING_DEG = 35.0
FACING_FROM = 0.4
#: Walk paths are measured on the pelvis sampled this often, so hip sway is not counted as walking.
PATH_SAMPLE_S = 0.5
#: Per one-way interaction: (actor's effector joints, receiver's target joints, contact distance m).
#: Joint positions are joint centres (wrist, head base), so contact distances allow for flesh.
REACH = {
    "slap": (("LeftHand", "RightHand"), ("Head",), 0.35),
    "punch": (("LeftHand", "RightHand"), ("Head", "Spine2"), 0.40),
    "push": (("LeftHand", "RightHand"), ("Spine2", "LeftShoulder", "RightShoulder"), 0.40),
    "pat_shoulder": (("LeftHand", "RightHand"), ("LeftShoulder", "RightShoulder"), 0.30),
    "tickle": (("LeftHand", "RightHand"), ("Spine", "Spine1", "Spine2"), 0.40),
    "kick": (("LeftFoot", "RightFoot", "LeftLeg", "RightLeg"), ("Hips", "LeftLeg", "RightLeg"), 0.45),
    "kiss": (("Head",), ("Head",), 0.30),
    "twirl": (("LeftHand", "RightHand"), ("Head",), 0.45),
}
#: Side hug: the actor's arm goes round the receiver's shoulders (the receiver's arms stay down).
REACH["side_hug"] = (("LeftHand", "RightHand"), ("LeftShoulder", "RightShoulder"), 0.30)
#: A rule whose effectors are its targets (a kiss: head to head) measures the same distance both
#: ways, so direction is who closes it: the actor's effector must move towards the receiver's at
#: least this much more than the receiver's moves towards the actor's (metres, horizontal).
APPROACH_MARGIN_M = 0.02


#: Symmetric interactions: (each side's effector joints, the other's target joints, contact
#: distance m): both sides must reach. A hug's hands go round the other's back (the spine joints
#: lie near the back), a handshake's right hands and a high five's or held hands' palms meet.
MEET = {
    "hug": (("LeftHand", "RightHand"), ("Spine1", "Spine2"), 0.35),
    "handshake": (("RightHand",), ("RightHand",), 0.15),
    "high_five": (("LeftHand", "RightHand"), ("LeftHand", "RightHand"), 0.20),
    "hold_hands": (("LeftHand", "RightHand"), ("LeftHand", "RightHand"), 0.15),
    "kiss": (("Head",), ("Head",), 0.30),
}
#: One-way interactions without a contact that decides them: the direction is who moves more.
#: Per action: (what is measured, the least it must be, metres, and who must move: the actor, or
#: for being helped up the receiver). ``hand_lift``: the higher hand's height over the chest
#: (Spine2) at its highest (arms down about -0.5 m, a wave about +0.2 m); ``head_drop``: how far
#: the head sinks towards the pelvis from the first frame (a bow); ``rise``: how far the pelvis
#: rises from its lowest (helped up from the floor or a seat). The mover's must exceed the other's
#: by ``GESTURE_MARGIN_M``.
GESTURES = {"wave": ("hand_lift", 0.0, "actor"), "bow": ("head_drop", 0.10, "actor"),
            "help_up": ("rise", 0.20, "receiver")}
GESTURE_MARGIN_M = 0.05
#: Pelvis height over the floor, as a share of body height, below which a character is not
#: standing (standing about 0.53, seated on a 0.45 m seat about 0.30).
LOW_PELVIS_FRACTION = 0.42
#: Both thighs (hip to knee joint) tilted this far from hanging straight down is sitting too, on a
#: seat high enough to keep the pelvis above that share (a 0.65 m bed: about 0.43), degrees; a
#: walking thigh swings about 30 deg, a sitter's is near level.
SIT_THIGH_DEG = 55.0
#: Trunk (pelvis to head) tilt from the vertical beyond which a character lies, degrees.
LYING_TILT_DEG = 60.0
#: "sits / lies on" a place: the pelvis over the place's bounds, within this horizontally, metres
#: (a character squatting in front of a sofa is farther).
ON_PLACE_M = 0.15
#: Single-person actions a viewer can tell apart by one measure of the body over the act order
#: (metres unless said): (measure, "<=" or ">=", threshold). ``hand_meetings``: how many separate
#: times the wrists come within ``HANDS_MEET_M`` (a clap claps more than once; crossed arms bring
#: them together once); ``hands_over_head``: the lower hand's height over the head at its
#: highest (cheer, stretch); ``jump_height``: the pelvis's highest over both where it took off
#: and where it lands;
#: ``pelvis_share``: the lowest pelvis as a share of body height (crouch); ``knee_floor``: the
#: lower knee's height over the floor (kneel); ``hand_to_surface``: a wrist's least distance to the
#: top of the act's place while over it, when its top is higher than ``SURFACE_MIN_M`` (a table),
#: else the lower wrist's least height over the floor (pick up, put down); ``shoulder_rise``: how far
#: the shoulder joints rise against the neck at most (a shrug); ``hand_at_head_s``: seconds a hand is within ``HAND_AT_HEAD_M`` of the
#: head (phone, drink); ``arm_out``: a hand's horizontal reach from its shoulder as a share of the
#: arm's length (pointing: the arm held out level); ``hands_on_forearms``: the farther hand from
#: the opposite forearm at their closest (cross arms); ``hand_lift``/``head_drop`` as in
#: ``GESTURES`` (waving, bowing alone). Thresholds sit between what the library's clips measure
#: and what the other clips do (a built shot of each, 2026-12-17).
ACT_SIGNS = {
    "clap": ("hand_meetings", ">=", 2),
    "cheer": ("hands_over_head", ">=", 0.10),
    "stretch": ("hands_over_head", ">=", 0.10),
    "jump": ("jump_height", ">=", 0.10),
    "crouch": ("pelvis_share", "<=", 0.38),
    "kneel": ("knee_floor", "<=", 0.12),
    "pick_up": ("hand_to_surface", "<=", 0.30),
    "put_down": ("hand_to_surface", "<=", 0.30),
    "shrug": ("shoulder_rise", ">=", 0.05),
    "phone": ("hand_at_head_s", ">=", 1.0),
    "drink": ("hand_at_head_s", ">=", 0.2),
    "point": ("arm_out", ">=", 0.80),
    "cross_arms": ("hands_on_forearms", "<=", 0.25),
    "wave": ("hand_lift", ">=", 0.0),
    "bow": ("head_drop", ">=", 0.10),
}
#: Wrists this near each other are together (a clap's contact), metres.
HANDS_MEET_M = 0.15
#: A place whose top is higher than this is a surface things are put on or picked up from, metres; a wrist
#: within this of its box (horizontally) is over it.
SURFACE_MIN_M = 0.3
OVER_SURFACE_M = 0.05
#: A place taller than this is reached into at a shelf (a bookshelf, a wardrobe): a wrist between
#: ``SHELF_LOW_M`` (over a hanging hand) and its top counts by its horizontal gap to the box, metres.
SHELF_FROM_M = 1.3
SHELF_LOW_M = 0.9
#: A hand this near the head is at the ear or mouth, metres (wrist joint to head joint).
HAND_AT_HEAD_M = 0.2
#: "While" / "meanwhile": two orders overlap for at least this share of the shorter one.
OVERLAP_SHARE = 0.5
#: A pose is one a viewer sees when it is held this long, seconds.
POSE_HOLD_S = 0.5
#: No pelvis moves farther than this between two frames (a sprint at 3 m/s moves 0.1 m per frame
#: at 30 fps): more is a jump cut in the motion, metres.
JUMP_M = 0.2
#: The ordinary walk's cruising speeds, m/s (``pipeline.motion.locomotion.walk`` draws one in this
#: range when no speed is given). A "fast" walk (rushes, runs) must peak above the top of it by
#: ``PACE_MARGIN``, a "slow" one (tiptoes, strolls) stay below its bottom by as much, an
#: ordinary one peak inside it widened by as much.
ORDINARY_WALK_MPS = (1.05, 1.3)
PACE_MARGIN = 0.05


@dataclass(frozen=True)
class Finding:
    """One answer about a composed shot.

    Attributes
    ----------
    passed : bool
    measured : float or str or None
        The value the verdict rests on (metres, a frame, a clip name); None when nothing could be measured.
    detail : str
        One line: what was measured, against what.
    """

    passed: bool
    measured: float | str | None
    detail: str


@dataclass(frozen=True)
class ComposedShot:
    """What the questions need from a composed stage, read once.

    Attributes
    ----------
    stage : Usd.Stage
        The composed shot.
    orders : dict
        ``pipeline.plot.module.read_orders(stage)``: rows carry startFrame/endFrame.
    objects : list of ObjectInfo
        Labelled scene objects with world bounds (``pipeline.scene.load.object_table``).
    bodies : dict of str to BodyModel
    world : dict of str to (T, J, 4, 4) float64
        World joint transforms per authored frame, metres.
    frames : dict of str to (T,) float64
        The time code of each row of ``world``.
    """

    stage: Usd.Stage
    orders: dict
    objects: list
    bodies: dict
    world: dict
    frames: dict

    def joint(self, name: str, joint: str) -> np.ndarray:
        """Return one joint's world position per frame, (T, 3) metres."""
        return self.world[name][:, self.bodies[name].joint_index(joint), :3, 3]

    def pelvis(self, name: str) -> np.ndarray:
        """Return the pelvis per frame, (T, 3) metres."""
        from pipeline.metrics.report import pelvis_positions

        return pelvis_positions(self.bodies[name], self.world[name])

    def row(self, name: str, frame: float) -> int:
        """Return the row of ``world[name]`` at a time code (clamped to the animation)."""
        frames = self.frames[name]
        return int(np.clip(np.searchsorted(frames, frame), 0, len(frames) - 1))

    def order(self, name: str, index: int) -> dict:
        """Return one order row of ``orders`` (kind, target, startFrame, endFrame, ...)."""
        return self.orders["characters"][name][index]

    def place_distance(self, name: str, label: str) -> np.ndarray:
        """Return the pelvis's horizontal distance to the nearest object labelled ``label``, (T,) metres.

        Raises
        ------
        KeyError
            No object of the scene has that label.
        """
        boxes = [obj.bounds for obj in self.objects if obj.label == label]
        if not boxes:
            raise KeyError(f"no scene object labelled {label!r}")
        xy = self.pelvis(name)[:, :2]
        distances = []
        for box in boxes:
            outside = np.maximum(np.maximum(box[0, :2] - xy, xy - box[1, :2]), 0.0)
            distances.append(np.linalg.norm(outside, axis=1))
        return np.min(distances, axis=0)


def read_composed(stage: Usd.Stage) -> ComposedShot:
    """Return a ComposedShot of a composed stage whose orders, cast and motion are built.

    Bodies are the composed cast's (``pipeline.usdio.skel.read_bodies``), as ``crafter-stage check`` reads them.
    """
    from pipeline.body.kinematics import forward_kinematics
    from pipeline.plot.module import read_orders
    from pipeline.scene.load import object_table
    from pipeline.usdio.skel import read_animation, read_bodies

    bodies = read_bodies(stage)
    world, frames = {}, {}
    for name, body in bodies.items():
        rotations, root, times = read_animation(stage, name)
        world[name] = forward_kinematics(body, rotations, root)
        frames[name] = times
    return ComposedShot(stage, read_orders(stage), object_table(stage), bodies, world, frames)


def read_shot(path: Path | str) -> ComposedShot:
    """Return the ComposedShot of a built shot file (``crafter-stage build`` done)."""
    from pipeline.usdio.open import open_stage

    return read_composed(open_stage(Path(path)))


def starts_at(shot: ComposedShot, name: str, label: str, radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` is within ``radius_m`` of ``label`` at its first frame."""
    distance = float(shot.place_distance(name, label)[0])
    return Finding(distance <= radius_m, round(distance, 3),
                   f"{name} at frame {shot.frames[name][0]:g}: {distance:.2f} m from {label} (<= {radius_m} m)")


def ends_at(shot: ComposedShot, name: str, label: str, radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` is within ``radius_m`` of ``label``, or hidden, at its last frame."""
    distance = float(shot.place_distance(name, label)[-1])
    last = float(shot.frames[name][-1])
    prim = shot.stage.GetPrimAtPath(f"/Shot/Cast/{name}")
    hidden = bool(prim) and UsdGeom.Imageable(prim).ComputeVisibility(Usd.TimeCode(last)) == UsdGeom.Tokens.invisible
    return Finding(distance <= radius_m or hidden, round(distance, 3),
                   f"{name} at frame {last:g}: {distance:.2f} m from {label} (<= {radius_m} m)"
                   + (", hidden" if hidden else ""))


def stays_at(shot: ComposedShot, name: str, label: str, radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` never leaves ``radius_m`` of ``label`` over the whole shot."""
    distances = shot.place_distance(name, label)
    worst = int(np.argmax(distances))
    return Finding(bool(distances[worst] <= radius_m), round(float(distances[worst]), 3),
                   f"{name}: farthest {distances[worst]:.2f} m from {label} at frame "
                   f"{shot.frames[name][worst]:g} (<= {radius_m} m every frame)")


def visits_in_order(shot: ComposedShot, name: str, labels: list[str], radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` comes within ``radius_m`` of each label, in the order given."""
    row, reached = 0, []
    for label in labels:
        near = np.flatnonzero(shot.place_distance(name, label)[row:] <= radius_m)
        if not len(near):
            return Finding(False, label, f"{name} never comes within {radius_m} m of {label} "
                           f"after visiting {reached or 'nothing'}")
        row += int(near[0])
        reached.append(f"{label}@{shot.frames[name][row]:g}")
    return Finding(True, None, f"{name} visits {', '.join(reached)} in order")


def reaches_person(shot: ComposedShot, name: str, partner: str, radius_m: float = PERSON_NEAR_M) -> Finding:
    """Return whether ``name`` walks up to ``partner`` ("Jack walks over to Amy"), wherever she is.

    An approach ends at a frame the two pelvises come within ``radius_m`` after they were farther
    apart (two who come in by one door start close: she walks off, he walks over to her); any
    approach may be his (stage probe s116: Tom, walking in to the counter, passed 0.6 m from seated
    Lisa before she got up and walked over to him). Each is counted from ``name``'s last standstill
    before its end (at least ``STANDSTILL_S`` slower than ``STOPPED_MPS``; else the first frame) on to
    where the two are nearest before ``name`` next stops (:func:`_approach`): what
    ``partner`` walked before ``name`` set off is not coming to him (stage probe s91: Mara walked in to
    the desk, 4.0 -> 2.3 m, while Hugo lay on the bed; then he got up and went to her). Over it, how
    much each side closes the gap (the pelvises sampled every ``PATH_SAMPLE_S``; one side's step at a
    time, the other held) must be at least ``WALKED_M`` for ``name`` and more than ``partner``'s: one who
    stays put while the other comes, one who never gets near, or a pair that never stands apart (no
    walk over to see) fails. The finding tells of the first approach that passes, else of the one
    ``name`` closed most of.
    """
    rows = np.array([shot.row(partner, frame) for frame in shot.frames[name]])
    mine, theirs = shot.pelvis(name)[:, :2], shot.pelvis(partner)[rows, :2]
    apart = np.linalg.norm(mine - theirs, axis=1)
    far = np.flatnonzero(apart > radius_m)
    if not len(far):
        return Finding(False, round(float(apart.max()), 3), f"{name} is never farther than {apart.max():.2f} m from "
                       f"{partner} (> {radius_m} m): no walk over to see")
    ends = np.flatnonzero((apart[1:] <= radius_m) & (apart[:-1] > radius_m)) + 1
    if not len(ends):
        return Finding(False, round(float(apart[far[0]:].min()), 3), f"{name} comes no nearer than "
                       f"{apart[far[0]:].min():.2f} m to {partner} (<= {radius_m} m)")
    approaches = [_approach(shot, name, mine, theirs, int(end)) for end in ends]
    passing = [(end, closed) for end, closed in zip(ends, approaches)
               if closed[0] >= WALKED_M and closed[0] > closed[1]]
    end, (closed_mine, closed_theirs) = (passing or [max(zip(ends, approaches), key=lambda e: e[1][0])])[0]
    return Finding(bool(passing), round(closed_mine, 3),
                   f"{name} is within {radius_m} m of {partner} at frame {shot.frames[name][end]:g}; walking closed "
                   f"{closed_mine:.2f} m of the gap, {partner} {closed_theirs:.2f} m ({name}'s >= {WALKED_M} m and more)")


def _approach(shot: ComposedShot, name: str, mine: np.ndarray, theirs: np.ndarray, end: int) -> tuple[float, float]:
    """Return how many metres of the gap ``name`` and the partner each closed on the walk that brings
    ``name`` within reach at row ``end``.

    ``mine``, ``theirs`` : (T, 2) pelvis xy per row of ``name``, metres. Counted from ``name``'s last
    standstill before ``end`` (:func:`_last_standstill`) on to where the two are nearest before ``name``
    next stops (slower than ``STOPPED_MPS``; stage probe s116: Lisa set off 1.89 m from Tom and walked up
    to 0.9 m of him, 0.39 m of it before the 1.5 m), sampled every ``PATH_SAMPLE_S``: each of ``name``'s
    steps with the partner held where she was, then hers with him held.
    """
    step = max(1, int(round(PATH_SAMPLE_S * shot.stage.GetTimeCodesPerSecond())))
    seconds = shot.frames[name] / shot.stage.GetTimeCodesPerSecond()
    samples = np.append(np.arange(0, end, step), end)
    samples = samples[_last_standstill(mine[samples], seconds[samples]):]
    later = np.arange(end, len(mine), step)
    if len(later) > 1:
        moving = np.linalg.norm(np.diff(mine[later], axis=0), axis=1) >= STOPPED_MPS * np.diff(seconds[later])
        stop = int(np.argmin(moving)) if not moving.all() else len(moving)
        later = later[:stop + 1]
        nearest = int(np.argmin(np.linalg.norm(mine[later] - theirs[later], axis=1)))
        samples = np.append(samples, later[1:nearest + 1])
    a, b = mine[samples], theirs[samples]
    closed_mine = float(np.sum(np.linalg.norm(a[:-1] - b[:-1], axis=1) - np.linalg.norm(a[1:] - b[:-1], axis=1)))
    closed_theirs = float(np.sum(np.linalg.norm(a[1:] - b[:-1], axis=1) - np.linalg.norm(a[1:] - b[1:], axis=1)))
    return closed_mine, closed_theirs


def _last_standstill(xy: np.ndarray, seconds: np.ndarray) -> int:
    """Return the index into ``xy`` (n, 2) metres, sampled at ``seconds`` (n,), where the last run of at
    least ``STANDSTILL_S`` slower than ``STOPPED_MPS`` ends (0 when there is none)."""
    spans = np.diff(seconds)
    still = np.linalg.norm(np.diff(xy, axis=0), axis=1) < STOPPED_MPS * spans
    run_s, end = 0.0, 0
    for i, (slow, span) in enumerate(zip(still, spans)):
        run_s = run_s + span if slow else 0.0
        if run_s >= STANDSTILL_S - 1e-9:
            end = i + 1
    return end


def body_forward(shot: ComposedShot, name: str) -> np.ndarray:
    """Return where the body faces per frame, (T, 2) unit horizontal vectors.

    Square to the line from the right to the left hip and shoulder joints (their sum), so a
    turned head or a pointing arm does not count as facing.
    """
    across = sum(shot.joint(name, f"Left{part}") - shot.joint(name, f"Right{part}") for part in ("UpLeg", "Arm"))
    forward = np.column_stack([across[:, 1], -across[:, 0]])  # (left - right) x up
    return forward / np.maximum(np.linalg.norm(forward, axis=1, keepdims=True), 1e-9)


def upper_forward(shot: ComposedShot, name: str) -> np.ndarray:
    """Return where the chest and the face look per frame, (T, 2) unit horizontal vectors.

    The sum of the shoulders' square (as :func:`body_forward`) and the face's forward: the Head
    joint's own +Z axis, which points out of the face in the rig (standing, within 2 deg of the
    body's facing).
    """
    across = shot.joint(name, "LeftArm") - shot.joint(name, "RightArm")
    chest = np.column_stack([across[:, 1], -across[:, 0]])
    chest /= np.maximum(np.linalg.norm(chest, axis=1, keepdims=True), 1e-9)
    face = shot.world[name][:, shot.bodies[name].joint_index("Head"), :2, 2]
    face = face / np.maximum(np.linalg.norm(face, axis=1, keepdims=True), 1e-9)
    forward = chest + face
    return forward / np.maximum(np.linalg.norm(forward, axis=1, keepdims=True), 1e-9)


def faces_during(shot: ComposedShot, name: str, index: int, aim: str, limit_deg: float = FACING_DEG) -> Finding:
    """Return whether ``name`` faces ``aim`` (a character, or a place label) while doing order ``index``.

    "Nods at Jack", "points at the tv", "picks up the cup from the table": over the order's
    last ``1 - FACING_FROM`` share (after turning to it), the median angle between the body's
    facing (:func:`body_forward`) and the horizontal direction from the pelvis to the aim (the
    partner's pelvis at that frame; a place's nearest box point) must be at most ``limit_deg``.
    One who sits at the order's start ("nods at him from the sofa") cannot turn the hips, which
    face where the seat does: the chest and the face must (:func:`upper_forward`).
    """
    order = shot.order(name, index)
    first, last = shot.row(name, order["startFrame"]), shot.row(name, order["endFrame"])
    rows = np.arange(first + int(FACING_FROM * (last - first)), last + 1)
    pelvis = shot.pelvis(name)[rows, :2]
    if aim in shot.bodies:
        target = shot.pelvis(aim)[[shot.row(aim, shot.frames[name][row]) for row in rows], :2]
    else:
        boxes = [obj.bounds for obj in shot.objects if obj.label == aim]
        if not boxes:
            return Finding(False, None, f"no character or scene object called {aim!r}")
        nearest = [np.clip(pelvis, box[0, :2], box[1, :2]) for box in boxes]
        pick = np.argmin([np.linalg.norm(point - pelvis, axis=1) for point in nearest], axis=0)
        target = np.stack(nearest)[pick, np.arange(len(rows))]
        centres = np.stack([0.5 * (box[0, :2] + box[1, :2]) for box in boxes])[pick]
        inside = np.linalg.norm(target - pelvis, axis=1) < 1e-6  # standing over it: its middle
        target[inside] = centres[inside]
    toward = target - pelvis
    toward = toward / np.maximum(np.linalg.norm(toward, axis=1, keepdims=True), 1e-9)
    seated = posture_at(shot, name, order["startFrame"])[0] == "sit"
    forward = (upper_forward if seated else body_forward)(shot, name)[rows]
    angles = np.degrees(np.arccos(np.clip(np.sum(forward * toward, axis=1), -1.0, 1.0)))
    median = float(np.median(angles))
    return Finding(median <= limit_deg, round(median, 1),
                   f"{name}/Order_{index:02d} faces {aim} {median:.0f} deg off{' (chest and face: seated)' if seated else ''} "
                   f"(median over frames "
                   f"{shot.frames[name][rows[0]]:g}-{shot.frames[name][rows[-1]]:g}; <= {limit_deg} deg)")


def seen_at_start(shot: ComposedShot, name: str) -> Finding:
    """Return whether ``name`` is visible at its first frame ("stands by the door": in the room, not outside)."""
    frame = float(shot.frames[name][0])
    shown = _visible(shot, name, frame)
    return Finding(shown, frame, f"{name} is {'visible' if shown else 'hidden'} at frame {frame:g} (visible)")


def walk_detour(shot: ComposedShot, name: str, until_frame: float, limit_m: float = DETOUR_M,
                from_frame: float | None = None) -> Finding:
    """Return how much farther than the straight line ``name`` walks from ``from_frame`` (default:
    the first frame) to ``until_frame``.

    The pelvis path is sampled every ``PATH_SAMPLE_S`` seconds (hip sway is not walking).
    """
    step = max(1, int(round(PATH_SAMPLE_S * shot.stage.GetTimeCodesPerSecond())))
    end = shot.row(name, until_frame)
    begin = 0 if from_frame is None else min(shot.row(name, from_frame), end)
    xy = shot.pelvis(name)[begin: end + 1, :2]
    samples = np.vstack([xy[::step], xy[-1:]])
    walked = float(np.linalg.norm(np.diff(samples, axis=0), axis=1).sum())
    straight = float(np.linalg.norm(xy[-1] - xy[0]))
    extra = walked - straight
    return Finding(extra <= limit_m, round(extra, 3),
                   f"{name} walks {walked:.2f} m for a straight {straight:.2f} m from frame "
                   f"{shot.frames[name][begin]:g} to {until_frame:g} "
                   f"(+{extra:.2f} m, <= {limit_m} m)")


def sit_delay(shot: ComposedShot, name: str, index: int, from_frame: float, limit_s: float = SIT_DELAY_S) -> Finding:
    """Return how long ``name`` takes from stopping by its seat to going down on it in order ``index`` (sit or lie).

    The clock starts when the pelvis first stops (moves slower than ``STOPPED_MPS`` over
    ``PATH_SAMPLE_S``) after walking (faster than ``WALKING_MPS``) from ``from_frame`` (where the
    way to the seat begins), or at the order's own start when that is later and the order waited
    for something (its start after the previous order's end); it stops at the first frame of the
    order whose posture (:func:`posture_at`) is no longer standing (lying down goes through
    sitting). Stopping by the seat, then walking along it and turning on the spot (the dithering
    of issue 13's demo) is slow.
    """
    rows = shot.orders["characters"][name]
    row, fps, frames = rows[index], shot.stage.GetTimeCodesPerSecond(), shot.frames[name]
    span = np.flatnonzero((frames >= from_frame) & (frames < row["endFrame"]))
    down = next((k for k in span if posture_at(shot, name, float(frames[k]))[0] != "stand"), None)
    if down is None:
        return Finding(False, None, f"{name} never sits or lies down in Order_{index:02d}")
    half = max(1, int(round(0.5 * PATH_SAMPLE_S * fps)))
    xy = shot.pelvis(name)[:, :2]
    ahead, behind = np.minimum(np.arange(len(xy)) + half, len(xy) - 1), np.maximum(np.arange(len(xy)) - half, 0)
    speed = np.linalg.norm(xy[ahead] - xy[behind], axis=1) / (2 * half / fps)
    walked = span[(span < down) & (speed[span] > WALKING_MPS)]
    start = float(frames[span[0]])
    if len(walked):
        stopped = span[(span > walked[0]) & (span <= down) & (speed[span] < STOPPED_MPS)]
        start = float(frames[stopped[0]]) if len(stopped) else float(frames[down])
    if index > 0 and row["startFrame"] > rows[index - 1]["endFrame"] + 1:
        start = max(start, float(row["startFrame"]))
    seconds = (float(frames[down]) - start) / fps
    return Finding(seconds <= limit_s, round(seconds, 2),
                   f"{name} stops at frame {start:g} and is down at {frames[down]:g}: {seconds:.1f} s "
                   f"(<= {limit_s} s)")


def partner_order(shot: ComposedShot, name: str, index: int, partner: str) -> int | None:
    """Return the index of ``partner``'s interact order with ``name`` that overlaps ``name``/``index``."""
    order = shot.order(name, index)
    return next((i for i, row in enumerate(shot.orders["characters"][partner])
                 if row["kind"] == "interact" and row["partner"] == name
                 and row["endFrame"] >= order["startFrame"] and row["startFrame"] <= order["endFrame"]), None)


def _interaction_rows(shot: ComposedShot, actor: str, receiver: str, index: int) -> tuple[int, int, int, int]:
    """Return (actor first, actor last, receiver first, receiver last) rows of an interaction's overlap."""
    order = shot.order(actor, index)
    other = partner_order(shot, actor, index, receiver)
    partner = order if other is None else shot.order(receiver, other)
    first, last = max(order["startFrame"], partner["startFrame"]), min(order["endFrame"], partner["endFrame"])
    return shot.row(actor, first), shot.row(actor, last), shot.row(receiver, first), shot.row(receiver, last)


def reach_series(shot: ComposedShot, actor: str, receiver: str, index: int, effectors: tuple[str, ...],
                 targets: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Return, per frame of the actor's interact order ``index`` (overlapping the receiver's), the
    least distance from any of the actor's effector joints to any of the receiver's target joints.

    Returns
    -------
    (ndarray, ndarray)
        Time codes (F,) and distances (F,) in metres.
    """
    a0, a1, r0, r1 = _interaction_rows(shot, actor, receiver, index)
    frames = min(a1 - a0, r1 - r0) + 1
    ends = np.stack([shot.joint(actor, joint)[a0:a0 + frames] for joint in effectors], axis=1)  # (F, E, 3)
    aims = np.stack([shot.joint(receiver, joint)[r0:r0 + frames] for joint in targets], axis=1)  # (F, A, 3)
    distances = np.linalg.norm(ends[:, :, None] - aims[:, None], axis=-1).min(axis=(1, 2))
    return shot.frames[actor][a0:a0 + frames], distances


def closest_reach_m(shot: ComposedShot, actor: str, receiver: str, index: int, effectors: tuple[str, ...],
                    targets: tuple[str, ...]) -> float:
    """Return the least distance from any of the actor's effector joints to any of the receiver's
    target joints during the actor's interact order ``index`` (overlapping the receiver's), metres."""
    return float(reach_series(shot, actor, receiver, index, effectors, targets)[1].min())


def approach_m(shot: ComposedShot, actor: str, receiver: str, index: int, joint: str) -> tuple[float, float]:
    """Return how far each side's ``joint`` moves towards the other's until they are closest.

    Over the overlap of the actor's interact order ``index`` and the receiver's, from its first
    frame to the frame where the two joints are nearest: each joint's horizontal displacement
    along the horizontal line between them at the first frame (who leans or steps in).

    Returns
    -------
    (float, float)
        (actor's approach, receiver's approach) in metres; negative = moved away.
    """
    a0, a1, r0, r1 = _interaction_rows(shot, actor, receiver, index)
    frames = min(a1 - a0, r1 - r0) + 1
    mine = shot.joint(actor, joint)[a0:a0 + frames]  # (F, 3)
    theirs = shot.joint(receiver, joint)[r0:r0 + frames]
    closest = int(np.argmin(np.linalg.norm(mine - theirs, axis=1)))
    line = theirs[0, :2] - mine[0, :2]
    line = line / max(float(np.linalg.norm(line)), 1e-9)
    return float((mine[closest, :2] - mine[0, :2]) @ line), float((theirs[0, :2] - theirs[closest, :2]) @ line)


def reaches(shot: ComposedShot, actor: str, receiver: str, index: int, action: str) -> Finding:
    """Return whether the actor reaches the receiver in a one-way interaction, and not the reverse.

    Passes when the actor's effectors (``REACH[action]``) come within the contact distance of the
    receiver's targets during the actor's interact order ``index``, and nearer than the receiver's
    effectors come to the actor's targets (the reverse of "Jack slaps Amy" is "Amy slaps Jack").
    Where the effectors are the targets (a kiss, head to head) both distances are one, so the
    actor must instead be the one who closes it (:func:`approach_m`, ``APPROACH_MARGIN_M``).
    """
    if action not in REACH:
        return Finding(False, None, f"no reach rule for {action!r} (known: {', '.join(sorted(REACH))})")
    effectors, targets, contact_m = REACH[action]
    forward = closest_reach_m(shot, actor, receiver, index, effectors, targets)
    reached = f"{action}: {actor}'s {'/'.join(effectors)} come {forward:.2f} m from {receiver}'s " \
              f"{'/'.join(targets)} (<= {contact_m} m)"
    if effectors == targets:
        mine, theirs = approach_m(shot, actor, receiver, index, effectors[0])
        return Finding(forward <= contact_m and mine >= theirs + APPROACH_MARGIN_M, round(forward, 3),
                       f"{reached}; {actor}'s {effectors[0]} moves {mine:.2f} m towards {receiver}'s, "
                       f"{receiver}'s {theirs:.2f} m towards {actor}'s (the actor's >= {APPROACH_MARGIN_M} m more)")
    partner_index = partner_order(shot, actor, index, receiver)
    backward = (closest_reach_m(shot, receiver, actor, partner_index, effectors, targets)
                if partner_index is not None else float("inf"))
    passed = forward <= contact_m and forward < backward
    return Finding(passed, round(forward, 3), f"{reached}, the reverse {backward:.2f} m")


def played_interaction(shot: ComposedShot, name: str, index: int) -> str | None:
    """Return the library interaction the motion played for an order (``crafter:interaction``), or None."""
    prim = shot.stage.GetPrimAtPath(f"/Shot/Orders/{name}/Order_{index:02d}")
    attribute = prim.GetAttribute("crafter:interaction") if prim else None
    return (attribute.Get() or None) if attribute else None


def matched_interaction(shot: ComposedShot, name: str, index: int, action: str) -> Finding:
    """Return whether the motion played ``action`` for an interact order."""
    played = played_interaction(shot, name, index)
    return Finding(played == action, played, f"{name}/Order_{index:02d} plays {played!r} (expected {action!r})")


def starts_after(shot: ComposedShot, name: str, index: int, other: str, other_index: int) -> Finding:
    """Return whether order ``name``/``index`` starts after ``other``/``other_index`` has ended."""
    start, end = shot.order(name, index)["startFrame"], shot.order(other, other_index)["endFrame"]
    return Finding(start > end, start, f"{name}/Order_{index:02d} starts at {start}, "
                   f"{other}/Order_{other_index:02d} ends at {end}")


def arrives_at(shot: ComposedShot, name: str, index: int, label: str, radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` is within ``radius_m`` of ``label`` when its order ``index`` (a walk) ends."""
    end = shot.order(name, index)["endFrame"]
    distance = float(shot.place_distance(name, label)[shot.row(name, end)])
    return Finding(distance <= radius_m, round(distance, 3),
                   f"{name} at the end of Order_{index:02d} (frame {end:g}): {distance:.2f} m from {label} "
                   f"(<= {radius_m} m)")


def stays_during(shot: ComposedShot, name: str, index: int, label: str, radius_m: float = NEAR_M) -> Finding:
    """Return whether ``name`` stays within ``radius_m`` of ``label`` for all of its order ``index``."""
    order = shot.order(name, index)
    first, last = shot.row(name, order["startFrame"]), shot.row(name, order["endFrame"])
    distances = shot.place_distance(name, label)[first:last + 1]
    worst = int(np.argmax(distances))
    return Finding(bool(distances[worst] <= radius_m), round(float(distances[worst]), 3),
                   f"{name} during Order_{index:02d}: farthest {distances[worst]:.2f} m from {label} at frame "
                   f"{shot.frames[name][first + worst]:g} (<= {radius_m} m every frame)")


def _floor_height(shot: ComposedShot) -> float:
    """Return the top of the floor (objects labelled ``floor``; 0 when there is none), metres."""
    tops = [float(obj.bounds[1, 2]) for obj in shot.objects if obj.label == "floor"]
    return max(tops) if tops else 0.0


def posture_at(shot: ComposedShot, name: str, frame: float) -> tuple[str, float, float]:
    """Return how ``name`` holds itself at a time code: ``"stand"``, ``"sit"`` or ``"lie"``.

    Lying: the trunk (pelvis to head) tilts more than ``LYING_TILT_DEG`` from the vertical; sitting
    (or any low pose): the pelvis is lower than ``LOW_PELVIS_FRACTION`` of the body's height
    over the floor, or both thighs tilt more than ``SIT_THIGH_DEG`` from hanging down (a high
    seat); standing otherwise.

    Returns
    -------
    (str, float, float)
        The posture, the pelvis height over the floor as a share of body height, the trunk tilt (degrees).
    """
    row = shot.row(name, frame)
    pelvis, head = shot.pelvis(name)[row], shot.joint(name, "Head")[row]
    height = float(pelvis[2] - _floor_height(shot)) / shot.bodies[name].height_m
    trunk = head - pelvis
    tilt = float(np.degrees(np.arccos(np.clip(trunk[2] / max(float(np.linalg.norm(trunk)), 1e-9), -1.0, 1.0))))
    thighs = [shot.joint(name, f"{side}Leg")[row] - shot.joint(name, f"{side}UpLeg")[row] for side in ("Left", "Right")]
    bent = min(float(np.degrees(np.arccos(np.clip(-thigh[2] / max(float(np.linalg.norm(thigh)), 1e-9), -1.0, 1.0))))
               for thigh in thighs)
    low = height < LOW_PELVIS_FRACTION or bent > SIT_THIGH_DEG
    posture = "lie" if tilt > LYING_TILT_DEG else "sit" if low else "stand"
    return posture, round(height, 3), round(tilt, 1)


def in_pose(shot: ComposedShot, name: str, frame: float, pose: str, label: str | None = None,
            hold_s: float = POSE_HOLD_S) -> Finding:
    """Return whether ``name`` holds ``pose`` (and, sitting or lying, stays on ``label``) for ``hold_s``.

    The pose is asked of every authored frame from ``frame`` for ``hold_s`` seconds (negative:
    the ``-hold_s`` seconds that end at ``frame``), so a pose snapped into on a shot's last frame,
    or left at once, is not a pose a viewer sees. On a place: the pelvis within ``ON_PLACE_M``
    of the place's bounds, horizontally. The verdict names the first frame that breaks it.
    """
    span = hold_s * shot.stage.GetTimeCodesPerSecond()
    first, last = shot.row(name, min(frame, frame + span)), shot.row(name, max(frame, frame + span))
    distances = shot.place_distance(name, label) if label is not None and pose in ("sit", "lie") else None
    on = f" on {label}" if distances is not None else ""
    for row in range(first, last + 1):
        at = float(shot.frames[name][row])
        posture, height, tilt = posture_at(shot, name, at)
        away = float(distances[row]) if distances is not None else 0.0
        if posture != pose or away > ON_PLACE_M:
            where = f", pelvis {away:.2f} m from {label} (<= {ON_PLACE_M} m)" if distances is not None else ""
            return Finding(False, posture, f"{name} at frame {at:g}: {posture} (pelvis {height:.2f} of height, "
                           f"trunk {tilt:.0f} deg){where}; expected {pose}{on} over frames "
                           f"{shot.frames[name][first]:g}-{shot.frames[name][last]:g}")
    return Finding(True, pose, f"{name} holds {pose}{on} over frames {shot.frames[name][first]:g}-"
                   f"{shot.frames[name][last]:g}")


def stays_down(shot: ComposedShot, name: str, until_frame: float) -> Finding:
    """Return whether ``name`` is never standing (:func:`posture_at`) from its first frame to ``until_frame``.

    "Lena (lying on the bed) sits up": she goes from lying to sitting where she is; standing up,
    walking and sitting down again passes the sit's posture but not this. The verdict names the
    first standing frame.
    """
    for at in shot.frames[name][:shot.row(name, until_frame) + 1]:
        posture, height, tilt = posture_at(shot, name, float(at))
        if posture == "stand":
            return Finding(False, float(at), f"{name} stands at frame {at:g} (pelvis {height:.2f} of height, "
                           f"trunk {tilt:.0f} deg); expected to sit or lie from frame {shot.frames[name][0]:g} "
                           f"to {until_frame:g}")
    return Finding(True, None, f"{name} sits or lies from frame {shot.frames[name][0]:g} to {until_frame:g}")


def _visible(shot: ComposedShot, name: str, frame: float) -> bool:
    prim = shot.stage.GetPrimAtPath(f"/Shot/Cast/{name}")
    return not prim or UsdGeom.Imageable(prim).ComputeVisibility(Usd.TimeCode(frame)) != UsdGeom.Tokens.invisible


def largest_step(shot: ComposedShot, name: str, limit_m: float = JUMP_M) -> Finding:
    """Return the largest pelvis move between two authored frames while the character is visible.

    Above ``limit_m`` it is a jump cut a viewer sees (a pose snapped into, a teleport); moves
    while hidden (after leaving the room) do not count. Metres.
    """
    steps = np.linalg.norm(np.diff(shot.pelvis(name), axis=0), axis=1)
    frames = shot.frames[name]
    for row in np.flatnonzero(steps > limit_m):
        if not (_visible(shot, name, frames[row]) and _visible(shot, name, frames[row + 1])):
            steps[row] = 0.0
    if not len(steps):
        return Finding(True, 0.0, f"{name} has one frame")
    worst = int(np.argmax(steps))
    return Finding(bool(steps[worst] <= limit_m), round(float(steps[worst]), 3),
                   f"{name}'s pelvis moves {steps[worst]:.2f} m from frame {shot.frames[name][worst]:g} to "
                   f"{shot.frames[name][worst + 1]:g} (<= {limit_m} m per frame)")


def walk_speed_mps(shot: ComposedShot, name: str, index: int) -> tuple[float, float]:
    """Return the peak horizontal pelvis speed during order ``index`` and the distance it covers.

    The pelvis is sampled every ``PATH_SAMPLE_S`` seconds (hip sway is not walking) and the speed
    is the fastest sampled step.

    Returns
    -------
    (float, float)
        Peak speed, m/s; path length over the order, metres.
    """
    step = max(1, int(round(PATH_SAMPLE_S * shot.stage.GetTimeCodesPerSecond())))
    order = shot.order(name, index)
    first, last = shot.row(name, order["startFrame"]), shot.row(name, order["endFrame"])
    xy = shot.pelvis(name)[first:last + 1, :2][::step]
    if len(xy) < 2:
        return 0.0, 0.0
    steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    return float(steps.max() / (step / shot.stage.GetTimeCodesPerSecond())), float(steps.sum())


def paced(shot: ComposedShot, name: str, index: int, pace: str) -> Finding:
    """Return whether a walk (or leave) order goes at ``pace`` (``fast``/``slow``/``ordinary``) on screen.

    Against the ordinary walk's cruising speeds ``ORDINARY_WALK_MPS`` widened or narrowed by
    ``PACE_MARGIN`` (:func:`walk_speed_mps`).
    """
    low, high = ORDINARY_WALK_MPS
    bands = {"fast": (high * (1 + PACE_MARGIN), np.inf), "slow": (0.0, low * (1 - PACE_MARGIN)),
             "ordinary": (low * (1 - PACE_MARGIN), high * (1 + PACE_MARGIN))}
    if pace not in bands:
        return Finding(False, None, f"unknown pace {pace!r} (known: {', '.join(bands)})")
    speed, length = walk_speed_mps(shot, name, index)
    lower, upper = bands[pace]
    return Finding(bool(lower <= speed <= upper and length > 0.0), round(speed, 3),
                   f"{name}/Order_{index:02d} peaks at {speed:.2f} m/s over {length:.2f} m "
                   f"({pace}: {lower:.2f}-{upper:.2f} m/s; ordinary walk {low}-{high} m/s)")


def _gesture_series(shot: ComposedShot, name: str, rows: tuple[int, int], measure: str) -> np.ndarray:
    """Return one side's gesture size per row ``first..last`` of its animation, (F,) metres (``GESTURES``).

    ``hand_lift``: the higher hand over the chest; ``head_drop``: how far the head has sunk towards
    the pelvis since the first row; ``rise``: how far the pelvis is above its lowest so far.
    """
    first, last = rows
    if measure == "hand_lift":
        hands = np.maximum(shot.joint(name, "LeftHand")[:, 2], shot.joint(name, "RightHand")[:, 2])
        return (hands - shot.joint(name, "Spine2")[:, 2])[first:last + 1]
    if measure == "head_drop":
        over = shot.joint(name, "Head")[first:last + 1, 2] - shot.pelvis(name)[first:last + 1, 2]
        return over[0] - over
    pelvis = shot.pelvis(name)[first:last + 1, 2]
    return pelvis - np.minimum.accumulate(pelvis)


def _gesture_m(shot: ComposedShot, name: str, rows: tuple[int, int], measure: str) -> float:
    """Return one side's gesture size over rows ``first..last`` of its animation: its largest, metres."""
    return float(_gesture_series(shot, name, rows, measure).max())


def gestures(shot: ComposedShot, actor: str, receiver: str, index: int, action: str) -> Finding:
    """Return whether a one-way interaction that touches nothing decisive goes the written way.

    ``GESTURES[action]``: over the overlap of the two sides' orders, the side that must move (the
    actor who waves or bows; the receiver who is helped up) moves at least the rule's least and
    more than the other by ``GESTURE_MARGIN_M``: "Zoe waves at Ben" played as Ben waving, or as
    nobody waving, fails; so does "David helps Anna up" played as David getting up.
    """
    if action not in GESTURES:
        return Finding(False, None, f"no gesture rule for {action!r} (known: {', '.join(sorted(GESTURES))})")
    measure, least, mover = GESTURES[action]
    a0, a1, r0, r1 = _interaction_rows(shot, actor, receiver, index)
    sizes = {actor: _gesture_m(shot, actor, (a0, a1), measure), receiver: _gesture_m(shot, receiver, (r0, r1), measure)}
    moves, other = (actor, receiver) if mover == "actor" else (receiver, actor)
    return Finding(sizes[moves] >= least and sizes[moves] >= sizes[other] + GESTURE_MARGIN_M, round(sizes[moves], 3),
                   f"{action}: {actor}'s {measure} {sizes[actor]:.2f} m, {receiver}'s {sizes[receiver]:.2f} m "
                   f"(the {mover}'s >= {least} m and >= {GESTURE_MARGIN_M} m more)")


def meets(shot: ComposedShot, name: str, partner: str, index: int, action: str) -> Finding:
    """Return whether both sides of a symmetric interaction reach each other (``MEET[action]``).

    Over the overlap of ``name``'s interact order ``index`` and the partner's: each side's
    effectors come within the contact distance of the other's targets ("they hug" played at
    arm's length, or with one side's arms hanging, fails).
    """
    if action not in MEET:
        return Finding(False, None, f"no contact rule for {action!r} (known: {', '.join(sorted(MEET))})")
    effectors, targets, contact_m = MEET[action]
    other = partner_order(shot, name, index, partner)
    if other is None:
        return Finding(False, None, f"{partner} has no interact order with {name} overlapping {name}/Order_{index:02d}")
    mine = closest_reach_m(shot, name, partner, index, effectors, targets)
    theirs = closest_reach_m(shot, partner, name, other, effectors, targets)
    return Finding(max(mine, theirs) <= contact_m, round(max(mine, theirs), 3),
                   f"{action}: {name}'s {'/'.join(effectors)} come {mine:.2f} m from {partner}'s "
                   f"{'/'.join(targets)}, {partner}'s {theirs:.2f} m from {name}'s (both <= {contact_m} m)")


def measures_acting(action: str) -> bool:
    """Return whether :func:`answers_on_screen` and :func:`overlaps_on_screen` can tell when ``action`` is
    being done (an interaction's contact or gesture, a single-person act's sign)."""
    return (action in REACH or action in MEET or (action in GESTURES and GESTURES[action][2] == "actor")
            or action in ACT_SIGNS)


def _acting_frames(shot: ComposedShot, name: str, index: int, action: str) -> np.ndarray | None:
    """Return the time codes of ``name``'s order ``index`` at which ``action`` is being done.

    An act order: the frames its sign shows (:func:`_act_shown`). An interact order: a contact
    (``REACH``, ``MEET``): the side's effectors within the contact distance of the partner's
    targets (both sides for ``MEET``); a gesture (``GESTURES``, the actor's side): its size at
    least the rule's least. None when no rule knows the action.
    """
    order = shot.order(name, index)
    if order["kind"] == "act":
        if action not in ACT_SIGNS:
            return None
        first = shot.row(name, order["startFrame"])
        shown = _act_shown(shot, name, index, action)
        return shot.frames[name][first:first + len(shown)][shown]
    partner = order["partner"]
    if action in REACH or action in MEET:
        effectors, targets, contact_m = REACH.get(action) or MEET[action]
        frames, distances = reach_series(shot, name, partner, index, effectors, targets)
        if action in MEET and action not in REACH:
            other = partner_order(shot, name, index, partner)
            if other is None:
                return frames[:0]
            theirs = reach_series(shot, partner, name, other, effectors, targets)[1]
            distances = np.maximum(distances[:len(theirs)], theirs[:len(distances)])
            frames = frames[:len(distances)]
        return frames[distances <= contact_m]
    if action in GESTURES and GESTURES[action][2] == "actor":
        measure, least, _ = GESTURES[action]
        a0, a1, _, _ = _interaction_rows(shot, name, partner, index)
        return shot.frames[name][a0:a1 + 1][_gesture_series(shot, name, (a0, a1), measure) >= least]
    return None


def answers_on_screen(shot: ComposedShot, name: str, index: int, action: str, other: str, other_index: int,
                      other_action: str) -> Finding:
    """Return whether ``name`` starts doing ``action`` (its order ``index``) only after ``other`` has
    finished doing ``other_action`` (order ``other_index``), as the motion plays it.

    A reply ("waves back", "slaps her back", "nods once she has drunk") measured on the bodies, not on
    the orders' frames: the first frame the reply's contact, gesture or sign is made
    (:func:`_acting_frames`) must come after the last frame the answered one is made. Actions no rule
    knows are not measured (fails, saying so).
    """
    reply, answered = _acting_frames(shot, name, index, action), _acting_frames(shot, other, other_index, other_action)
    for who, act, frames in ((name, action, reply), (other, other_action, answered)):
        if frames is None:
            return Finding(False, None, f"no contact or gesture rule measures {act!r} ({who})")
        if not len(frames):
            return Finding(False, None, f"{who} never does {act!r} on screen")
    return Finding(bool(reply[0] > answered[-1]), float(reply[0]),
                   f"{name}'s {action} is made from frame {reply[0]:g}, {other}'s {other_action} until frame "
                   f"{answered[-1]:g}")


def _act_series(shot: ComposedShot, name: str, index: int, measure: str) -> np.ndarray:
    """Return one ``ACT_SIGNS`` measure of ``name`` per frame of its order ``index``, (F,) metres or a share.

    ``hand_meetings``: the wrists' distance; ``hand_at_head_s``: the nearer wrist's distance to the
    head; ``hand_to_surface``: per frame as :func:`_hand_to_surface`; the others as ``ACT_SIGNS`` says,
    per frame (``jump_height`` over the higher of the order's first and last pelvis).
    """
    order = shot.order(name, index)
    first, last = shot.row(name, order["startFrame"]), shot.row(name, order["endFrame"])
    if measure in ("hand_lift", "head_drop"):
        return _gesture_series(shot, name, (first, last), measure)
    span = slice(first, last + 1)
    left, right = shot.joint(name, "LeftHand")[span], shot.joint(name, "RightHand")[span]
    pelvis, head = shot.pelvis(name)[span], shot.joint(name, "Head")[span]
    floor = _floor_height(shot)
    if measure == "hand_meetings":
        return np.linalg.norm(left - right, axis=1)
    if measure == "hands_over_head":
        return np.minimum(left[:, 2], right[:, 2]) - head[:, 2]
    if measure == "jump_height":
        return pelvis[:, 2] - max(pelvis[0, 2], pelvis[-1, 2])
    if measure == "pelvis_share":
        return (pelvis[:, 2] - floor) / shot.bodies[name].height_m
    if measure == "knee_floor":
        return np.minimum(shot.joint(name, "LeftLeg")[span, 2], shot.joint(name, "RightLeg")[span, 2]) - floor
    if measure == "hand_to_surface":
        return _hand_to_surface(shot, order, left, right, floor)
    if measure == "shoulder_rise":
        shoulders = 0.5 * (shot.joint(name, "LeftArm")[span, 2] + shot.joint(name, "RightArm")[span, 2])
        over_neck = shoulders - shot.joint(name, "Neck")[span, 2]
        return over_neck - over_neck[0]
    if measure == "hand_at_head_s":
        return np.minimum(np.linalg.norm(left - head, axis=1), np.linalg.norm(right - head, axis=1))
    if measure == "arm_out":
        shares = []
        for side, hand in (("Left", left), ("Right", right)):
            shoulder, elbow = shot.joint(name, f"{side}Arm")[span], shot.joint(name, f"{side}ForeArm")[span]
            length = np.linalg.norm(elbow - shoulder, axis=1) + np.linalg.norm(hand - elbow, axis=1)
            shares.append(np.linalg.norm((hand - shoulder)[:, :2], axis=1) / np.maximum(length, 1e-9))
        return np.max(shares, axis=0)
    if measure == "hands_on_forearms":
        return np.maximum(np.linalg.norm(left - shot.joint(name, "RightForeArm")[span], axis=1),
                          np.linalg.norm(right - shot.joint(name, "LeftForeArm")[span], axis=1))
    raise KeyError(f"unknown act measure {measure!r}")


def _act_shown(shot: ComposedShot, name: str, index: int, action: str) -> np.ndarray:
    """Return per frame of ``name``'s act order ``index`` whether ``action``'s sign shows, (F,) bool.

    A clap's wrists together (``HANDS_MEET_M``), a hand at the ear or mouth (``HAND_AT_HEAD_M``),
    else the frame's measure on the right side of the ``ACT_SIGNS`` threshold.
    """
    measure, sense, threshold = ACT_SIGNS[action]
    series = _act_series(shot, name, index, measure)
    if measure == "hand_meetings":
        return series <= HANDS_MEET_M
    if measure == "hand_at_head_s":
        return series <= HAND_AT_HEAD_M
    return series >= threshold if sense == ">=" else series <= threshold


def _act_measure(shot: ComposedShot, name: str, index: int, action: str) -> float:
    """Return ``action``'s ``ACT_SIGNS`` measure of ``name`` over its order ``index`` (metres, a share,
    a count or seconds): the largest or least per-frame value as the sign's sense asks; clap meetings
    counted; seconds of a hand at the head."""
    measure, sense, _ = ACT_SIGNS[action]
    if measure == "hand_meetings":
        together = _act_shown(shot, name, index, action).astype(int)
        return float(together[0] + np.count_nonzero(np.diff(together) == 1))
    if measure == "hand_at_head_s":
        return float(_act_shown(shot, name, index, action).sum() / shot.stage.GetTimeCodesPerSecond())
    series = _act_series(shot, name, index, measure)
    return float(series.max() if sense == ">=" else series.min())


def _hand_to_surface(shot: ComposedShot, order: dict, left: np.ndarray, right: np.ndarray, floor: float) -> np.ndarray:
    """Return per frame how near (metres) a hand is to where a thing is picked up or put down, (F,).

    On the floor: the lower wrist's height over it. On the order's place when its top is higher
    than ``SURFACE_MIN_M`` (the order's own object, else those of its label): the least height
    difference between the top and a wrist that is over the place's box (grown by
    ``OVER_SURFACE_M``), infinite on frames no wrist is over it (a hand hanging beside a table, at
    the table's height, is not putting anything on it). A place taller than ``SHELF_FROM_M`` is
    reached into at a shelf: a wrist between ``SHELF_LOW_M`` and its top, by its horizontal gap to
    the box (a hand hanging beside a bookshelf is lower). ``left``, ``right``: (F, 3) wrists.
    """
    boxes = [obj.bounds for obj in shot.objects if obj.prim_path == order.get("target_path")] or \
        [obj.bounds for obj in shot.objects if obj.label == order.get("target")]
    if not boxes or max(float(box[1, 2]) for box in boxes) <= SURFACE_MIN_M:
        return np.minimum(left[:, 2], right[:, 2]) - floor
    best = np.full(len(left), np.inf)
    for box in boxes:
        for hand in (left, right):
            if box[1, 2] > SHELF_FROM_M:
                gap = np.linalg.norm(np.maximum(0.0, np.maximum(box[0, :2] - hand[:, :2], hand[:, :2] - box[1, :2])),
                                     axis=1)
                level = (hand[:, 2] >= SHELF_LOW_M) & (hand[:, 2] <= box[1, 2])
                best = np.where(level, np.minimum(best, gap), best)
                continue
            over = np.all((hand[:, :2] >= box[0, :2] - OVER_SURFACE_M) & (hand[:, :2] <= box[1, :2] + OVER_SURFACE_M),
                          axis=1)
            best = np.where(over, np.minimum(best, np.abs(hand[:, 2] - box[1, 2])), best)
    return best


def acts_out(shot: ComposedShot, name: str, index: int, action: str) -> Finding:
    """Return whether ``name``'s act order ``index`` plays ``action`` as a viewer would tell it (``ACT_SIGNS``).

    A clap whose hands never meet, a kneel whose knee stays off the floor, a cup put down on
    the floor when told "on the table", a shrug whose shoulders stay down, or a relabelled walk
    fails. Actions without a sign (nod, look...) are not measured: the finding fails, saying so.
    """
    if action not in ACT_SIGNS:
        return Finding(False, None, f"no sign measures {action!r} (known: {', '.join(sorted(ACT_SIGNS))})")
    measure, sense, threshold = ACT_SIGNS[action]
    value = _act_measure(shot, name, index, action)
    passed = value <= threshold if sense == "<=" else value >= threshold
    return Finding(bool(passed), round(value, 3),
                   f"{name}/Order_{index:02d} {action}: {measure} {value:.2f} ({sense} {threshold})")


def overlaps_on_screen(shot: ComposedShot, name: str, index: int, action: str, other: str, other_index: int,
                       other_action: str, share: float = OVERLAP_SHARE) -> Finding:
    """Return whether two actions are seen being done at the same time ("reads while she drinks").

    The span from the first to the last frame each is being done (:func:`_acting_frames`: a sign,
    a contact, a gesture) must overlap for at least ``share`` of the shorter span: orders whose
    frame ranges overlap while one only walks up, or finishes before the other starts acting,
    fail. Actions no rule knows are not measured (fails, saying so).
    """
    spans = []
    for who, at, act in ((name, index, action), (other, other_index, other_action)):
        frames = _acting_frames(shot, who, at, act)
        if frames is None:
            return Finding(False, None, f"no sign, contact or gesture rule measures {act!r} ({who})")
        if not len(frames):
            return Finding(False, None, f"{who} never does {act!r} on screen")
        spans.append((float(frames[0]), float(frames[-1])))
    (a0, a1), (b0, b1) = spans
    common = min(a1, b1) - max(a0, b0)
    measured = max(common, 0.0) / max(min(a1 - a0, b1 - b0), 1.0)
    return Finding(bool(measured >= share), round(float(measured), 3),
                   f"{name}'s {action} is done over frames {a0:g}-{a1:g}, {other}'s {other_action} over {b0:g}-{b1:g}: "
                   f"they overlap for {100 * measured:.0f}% of the shorter (>= {100 * share:.0f}%)")


def overlaps(shot: ComposedShot, name: str, index: int, other: str, other_index: int,
             share: float = OVERLAP_SHARE) -> Finding:
    """Return whether two orders play at the same time ("while", "meanwhile"): their frame ranges
    overlap for at least ``share`` of the shorter one."""
    mine, theirs = shot.order(name, index), shot.order(other, other_index)
    common = min(mine["endFrame"], theirs["endFrame"]) - max(mine["startFrame"], theirs["startFrame"])
    shorter = min(mine["endFrame"] - mine["startFrame"], theirs["endFrame"] - theirs["startFrame"])
    measured = max(common, 0.0) / max(shorter, 1.0)
    return Finding(bool(measured >= share), round(float(measured), 3),
                   f"{name}/Order_{index:02d} [{mine['startFrame']:g}-{mine['endFrame']:g}] and {other}/Order_"
                   f"{other_index:02d} [{theirs['startFrame']:g}-{theirs['endFrame']:g}] overlap for "
                   f"{100 * measured:.0f}% of the shorter (>= {100 * share:.0f}%)")
