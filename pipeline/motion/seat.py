"""Reference sit / lie / stand (paper: DIMOS), from the seat's ``CrafterAffordanceAPI``.

Sit: locomotion walks up to a point 0.3-0.5 m from the stand spot before the seat's front
edge (in front, at an angle or beside it, whichever walk is shortest; upstream drew it
1.0-1.2 m in front within ±30°), steps onto the stand spot and turns to face away from it;
the body sits down with its feet planted (hips back and down, trunk leaning forward then
upright), hips on the seat, thighs on the surface, hands resting on the thighs, then holds
with breathing and slow head motion. Where the legs or the back find no room (a coffee
table before part of a bench, a stool's backrest) the sitter moves along the seat or
forward on it. Lie: sit on the mattress's long edge, swing the legs up while turning a
quarter turn and reclining, and lie along the long axis with the head at the pillow end
(the end nearer the headboard); a sofa or bench is lain on along its length between its
arms, head at one end (shorter than the body: knees bent or the legs over an arm,
:func:`pipeline.motion.lying.lying_pose`). Standing up is its own motion: lean forward over
the knees, hands pushing on the thighs, weight onto the feet, then rise (from a bed: sit
up on the edge first, the lie-down backwards and quicker). The seated height is the lowest
at which no marker above the feet is inside the scene (SDF ≥ ``SEAT_CLEARANCE_M``).
"""

from __future__ import annotations

import functools

import numpy as np

from pipeline.errors import MotionError
from pipeline.metrics.report import pelvis_positions
from pipeline.motion.locomotion import foot_target, walk
from pipeline.motion.lying import (LYING_HEAD_RAD, get_up, head_yaw, lie_down, lying_pose, support_height,
                                   surface_below)
from pipeline.motion.pose import (SIDES, STANCE_HALF_WIDTH_M, X_AXIS, Y_AXIS, Z_AXIS, facing_of, rig_for, rot_axis,
                                  rot_z, yaw_of)
from pipeline.scene.affordance import _footprint_axes as footprint_axes
from pipeline.motion.seat_top import SEAT_CELL_M, band_depths, band_front, seat_top_cells
from pipeline.motion.types import Motion, Seated, State
from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.quaternion import matrix_to_quat, quat_to_matrix, slerp, smoothstep
from pipeline.body.skinning import skin

SIT_DOWN_S = 1.7
#: Rising from a seat, seconds.
STAND_UP_S = 1.7
#: Rising's (feet draw-back m, peak lean rad of the curve ``_seated_frames`` takes), tried in turn
#: until the body keeps out of the scene (sitting down peaks at 0.75).
RISE_OPTIONS = ((0.14, 1.0), (0.1, 0.9), (0.06, 0.8), (0.0, 0.7), (0.0, 0.55))
#: Drawn back, an ankle ends at most this far behind its knee, metres.
ANKLE_BEHIND_KNEE_M = 0.03
#: Rising, (begin, end) of each foot's step back in the rise's time (0-1), left then right.
RISE_STEPS = ((0.0, 0.24), (0.1, 0.34))
#: Rising blends from the seated pose over this many frames.
RISE_BLEND_FRAMES = 8
#: Rising options are checked against the scene on every this many frames.
RISE_CHECK_STRIDE = 3
#: A stepping foot lifts this high, metres; it travels only while 0.74 of that up or more
#: (:func:`step_profile`), clear of the 2 cm a foot in floor contact may rise.
FOOT_LIFT_M = 0.04
#: Of a step's time, the share the lift-off (and the set-down) takes, and the share the foot
#: travels: lift-off and travel overlap by ``STEP_LIFT_SHARE - (1 - STEP_TRAVEL_SHARE) / 2``.
STEP_LIFT_SHARE = 0.3
STEP_TRAVEL_SHARE = 0.6
#: Hands push this far beside the hips (from the mid-line, searched outwards) and ahead of them, metres.
PUSH_REACH_M = (0.22, 0.44)
PUSH_AHEAD_M = 0.05
#: The wrists lift this high on their way from the thighs to the push spots, metres.
PUSH_ARC_M = 0.06
#: Hand markers (fingers, thumb, wrist) and their clearance above the surface they press on, metres.
HAND_MARKERS = ("LFIN", "LTHMB", "LIWR", "LOWR", "RFIN", "RTHMB", "ROWR")
PALM_CLEARANCE_M = 0.006
HOLD_S = 1.2
#: A person walks up to a point this far from the stand spot (metres), turns there and sits: the
#: close approach (upstream drew it 1.0-1.2 m in front of the seat, so a character coming from
#: the side walked out in front and back, ~2 m more than needed).
APPROACH_RANGE_M = (0.3, 0.4, 0.5)
#: ... in these directions from the seat's facing, radians (front, angles, sides; never from behind).
APPROACH_ANGLES_RAD = np.radians(np.arange(-90.0, 91.0, 15.0))
#: Of the close approach points, the one costs least: the walk's length there from the start (straight
#: line, metres) and on to the stand spot, plus this many metres per radian off the seat's front.
APPROACH_ANGLE_COST_M = 0.25
#: How far in front of the seat's front edge the pelvis stands before sitting down, metres: far enough
#: that the feet turning on the spot there keep out of the seat's front (0.13 let the toes in).
STAND_GAP_M = 0.2
SEAT_CLEARANCE_M = 0.008
#: The seated height search poses every this many candidates first, then the ones just below.
CLEAR_SEARCH_STRIDE = 4
#: Seated buttocks rest at most this far below the seat's height (a cushion's dip), metres.
SEAT_SAG_M = 0.04
#: The seated hips are searched up to this far above the seat height (a duvet on a bed), metres.
SEAT_SEARCH_M = 0.3
#: Hips joint to the top of the head of an adult when no body is given, metres.
ADULT_HEAD_ABOVE_HIPS_M = 0.78
#: Places along a wide seat (as :func:`_sit_spot` offsets) tried when the drawn one has no floor in front
#: or no room for the legs.
SLIDE_OFFSETS = np.linspace(-1.0, 1.0, 9)
#: A backless seat at least this deep for its width is also sat on from its sides.
SQUARE_SEAT_RATIO = 0.7
#: Sitting on a bed's edge, the hips are this far from its middle towards the foot end, metres.
BED_SIT_FOOTWARD_M = 0.15
#: ... and when the legs find no room there, this much further towards the foot end (or the head), metres.
BED_SIT_ALONG_M = (0.0, 0.2, 0.4, 0.6, -0.2)
#: A bed side with less free floor than this behind its stand spot (m) is a slot (by a wall, a
#: wardrobe): got onto from there only when every side is one (a walk into it puts the arms in the
#: wall: a walking body needs 0.6 m across at arm height; round the bed is a few metres more).
SLOT_ROOM_M = 0.6
#: Perched on a high seat: hip joints above the seat top (m), the steepest thigh slope that still puts
#: the feet on the floor (rad), a rung under the front (m behind the knee, lowest, least below the
#: seat), hanging shins (forward of vertical) and toes (down), rad.
PERCH_HIP_ABOVE_SEAT_M = 0.1
PERCH_THIGH_SLOPE_RAD = np.radians(35.0)
RUNG_BEHIND_KNEE_M = 0.08
RUNG_MIN_M = 0.12
RUNG_BELOW_SEAT_M = 0.15
#: A rung lies at most this far outside the seat's own footprint, metres.
RUNG_REACH_M = 0.1
HANG_SHIN_RAD = np.radians(15.0)
HANG_TOES_RAD = -0.35
#: Hanging feet move forward in steps of this (m), at most this many, to clear a seat's base.
HANG_FORWARD_STEP_M = 0.03
HANG_FORWARD_STEPS = 8
#: Perched, the stand spot is this far in front of the seat's front edge, metres.
PERCH_GAP_M = 0.12
#: A lying head's top stays this far from the pillow end's edge, metres.
HEAD_GAP_M = 0.1
#: Lying along a sofa or bench, the body's middle is at least this far in front of the seat's back edge
#: (the shoulders and arms clear of the backrest) and this far behind its front edge, metres.
LIE_FROM_BACK_M = 0.3
LIE_FROM_FRONT_M = 0.15
#: Lying along a sofa or bench, its front edge is taken over the body from this far past the hips
#: (the thighs) to the head, metres.
LIE_THIGHS_M = 0.4
#: Lying on a sofa shorter than the body, the back and buttocks rest within this of the cushion
#: (:func:`~pipeline.motion.lying.lying_pose`'s gap) or the order is refused, metres.
SHORT_LIE_GAP_M = 0.05
#: With no clear seated height, the pelvis is tried this much further forward (m), staying at least
#: this far behind the seat's front edge (m).
SEAT_FORWARD_M = (0.0, 0.04, 0.08, 0.12)
PELVIS_FRONT_MARGIN_M = 0.05
#: Seated buttocks this far or less above the surface under them rest on it (m); higher, the pelvis is
#: tried further forward (``SEAT_FORWARD_M``): the thighs, not the seat, were holding it up.
SEAT_REST_GAP_M = 0.02
#: A surface this far above the seat's height (m) under the buttocks is not the seat (a duvet is less).
SEAT_TOP_ABOVE_M = 0.08
#: A character standing this close to a plan's stand spot (m) sits down without an approach walk.
AT_STAND_M = 0.02
#: The seated pelvis sits at most this fraction of the thigh's length behind the seat's front edge.
KNEE_REACH = 0.8
#: A way of sitting is refused when sitting down puts more than this many markers in the scene beyond
#: what the seated pose has (:func:`_down_through`), posed on this many frames a second.
DOWN_MARKERS_ALLOWED = 2
DOWN_CHECK_FPS = 10.0


class SeatUnusable(MotionError):
    """A seat this body cannot sit or lie on from where it is: no free approach, no way down or no
    seated pose that keeps the body out of the scene, or too short to lie on. ``reason`` is the
    message without the order's name (the order may take another seat of the kind instead)."""

    def __init__(self, message: str, where: str | None = None):
        self.reason = message
        super().__init__(message, where=where)


def seat_repair(seat, instead, kind: str, reason: str) -> dict:
    """Return the ``repair`` check of a sit or lie (``kind``) taken on the ObjectInfo ``seat`` because
    this body cannot use ``instead`` (``reason``: :class:`SeatUnusable`'s), frame 0 of the clip."""
    return {"kind": "repair", "frame": 0, "prim_path": seat.prim_path,
            "repair": f"{seat.prim_path} instead of {instead.prim_path}, the nearest free {instead.label} this "
                      f"body can {kind} on: {reason}"}


def _axes(facing):
    forward = np.asarray(facing[:2], dtype=np.float64)
    forward = forward / np.linalg.norm(forward)
    return forward, np.array([-forward[1], forward[0]])


def seat_layout(obj, scene, kind: str, rng: np.random.Generator,
                head_above_hips_m: float = ADULT_HEAD_ABOVE_HIPS_M) -> dict:
    """Return where to sit or lie on ``obj``: seated pelvis xy, facing, stand spot, lying spot.

    Parameters
    ----------
    obj : ObjectInfo
        With an affordance listing ``kind``.
    scene : SceneGrid
    kind : {"sit", "lie"}
    rng : numpy.random.Generator
        Draws the place along a wide seat.
    head_above_hips_m : float
        Hips joint to the top of the head standing, metres: where a lying body's hips go, its
        head ``HEAD_GAP_M`` from the pillow end (``seat_motion`` passes the body's own).

    Returns
    -------
    dict
        ``seat_xy`` (2,), ``facing`` (2,), ``stand_xy`` (2,), ``height_m``, ``surface`` (k, 3), ``footprint``
        (2, 2) the seat's xy box,
        ``candidates`` (the ways of sitting, first first) and for ``lie`` also ``head`` (2,) the
        unit long-axis direction towards the pillow end (on a sofa: one end, drawn) and
        ``lie_xy`` (2,) the lying pelvis.
    """
    affordance = obj.affordance
    surface = np.asarray(affordance["surface"], dtype=np.float64)
    points = surface[:, :2]
    height = float(affordance["seat_height_m"])
    layout = {"height_m": height, "surface": surface, "footprint": np.asarray(obj.bounds, dtype=np.float64)[:, :2]}
    # A bed is sat on at its long side's edge, as it is lain on: not 0.2 m from its far side.
    if kind == "sit" and "lie" not in affordance.get("kinds", ()):
        forward, lateral = _axes(affordance["facing"])
        facings = [forward]
        if not _has_backrest(scene, points, forward, height):
            # A stool or bench is sat on from whichever side is free: its own facing first.
            depth = np.ptp(points @ forward)
            square = depth >= SQUARE_SEAT_RATIO * np.ptp(points @ lateral)
            facings += [-forward] + ([lateral, -lateral] if square else [])
        offset = rng.uniform(-1.0, 1.0)
        cells = seat_top_cells(scene, points, height)
        layout["candidates"] = [spot for facing in facings for spot in _sit_spots(scene, points, facing, offset, cells)]
        layout.update(layout["candidates"][0])
        return layout
    if "lie" not in affordance.get("kinds", ()):
        return {**layout, **_lie_along_seat(obj, scene, rng, head_above_hips_m)}
    centre = points.mean(axis=0)
    # The long side of the surface's minimum-area rectangle (the hull's vertices are too uneven for an SVD).
    long_axis = footprint_axes(points)[0]
    extent = (points - centre) @ long_axis
    # The pillow end is the one nearer to tall geometry (the headboard) above the mattress.
    probe_z = height + 0.35
    ends = [centre + sign * (np.abs(extent).max() - 0.05) * long_axis for sign in (1.0, -1.0)]
    nearness = scene.sdf.query(np.array([[*e, probe_z] for e in ends]))
    head = long_axis if nearness[0] <= nearness[1] else -long_axis
    head_edge = float(np.max((points - centre) @ head))
    lie_along = head_edge - HEAD_GAP_M - head_above_hips_m
    lie_xy = centre + lie_along * head
    side_axis = np.array([-head[1], head[0]])
    facing_hint = np.asarray(affordance["facing"][:2], dtype=np.float64)
    sides = sorted((side_axis, -side_axis), key=lambda s: -float(s @ facing_hint))
    layout.update(head=head, lie_xy=lie_xy, candidates=[])
    # Sitting on a bed: beside its middle, a little towards the foot end (clear of the pillows), or
    # further along the edge where a nightstand by the head leaves the legs no room.
    alongs = [lie_xy] if kind == "lie" else [centre - (BED_SIT_FOOTWARD_M + k) * head for k in BED_SIT_ALONG_M]
    for outward in sides:
        edge = float(np.max((points - centre) @ outward))
        for along in alongs:
            seat_xy = along + (edge - 0.24) * outward
            stand_xy = along + (edge + STAND_GAP_M) * outward
            layout["candidates"].append({"seat_xy": seat_xy, "facing": outward, "stand_xy": stand_xy})
    layout.update(layout["candidates"][0])
    return layout


def lie_span(obj, scene) -> tuple[float, float] | None:
    """Return the stretch (low, high) along a sofa's or bench's lateral axis (metres) a body lies in:
    between its armrests (:func:`~pipeline.scene.seat_sharing.sittable_span`); None for a bed
    (lain on along its own long axis) or a seat with no ``sit`` affordance."""
    from pipeline.scene.seat_sharing import sittable_span

    affordance = obj.affordance
    if affordance is None or "lie" in affordance.get("kinds", ()) or "sit" not in affordance.get("kinds", ()):
        return None
    return sittable_span(obj, scene.sdf)


def _lie_along_seat(obj, scene, rng, head_above_hips_m) -> dict:
    """Return the lie layout keys (``head``, ``lie_xy``, ``candidates`` and the first one's) of lying
    along a sofa or bench: head towards one end of its :func:`lie_span` (drawn by ``rng``), the
    body's middle clear of the backrest, sat on from the front.

    The front edge is the seat top's (:func:`~pipeline.motion.seat_top.band_front`), not the
    polygon's: sitting down, across the hips' band; lying, the nearest to the back of the bands
    from the thighs (``LIE_THIGHS_M`` past the hips) to the head. Where that lies behind the
    polygon's front, the body lies on the middle of those bands' seat top (their cells' back edge
    nearest the front to that front edge): an L-shaped sofa's polygon (the convex hull) runs over
    its inner corner's floor, and a body laid by it lay half off the cushions.
    """
    affordance = obj.affordance
    forward, lateral = _axes(affordance["facing"])
    points = np.asarray(affordance["surface"], dtype=np.float64)[:, :2]
    depth = points @ forward
    low, high = lie_span(obj, scene)
    sign = 1.0 if rng.random() < 0.5 else -1.0
    along = (high if sign > 0 else low) - sign * (HEAD_GAP_M + head_above_hips_m)
    cells = seat_top_cells(scene, points, float(affordance["seat_height_m"]))
    places = np.clip(np.linspace(along - sign * LIE_THIGHS_M, along + sign * head_above_hips_m, 7), low, high)
    bands = [(band_front(cells, points, forward, place), band_depths(cells, forward, place)) for place in places]
    bands = [(front, depths) for front, depths in bands if front is not None]
    body_front = min((front for front, _ in bands), default=float(depth.max()))
    if body_front < float(depth.max()):
        # The seat top is shallower than the polygon along the body (an L-shaped sofa's long part):
        # the body lies on the middle of its cushions, between their back and front edges.
        back = max(float(depths.min()) - 0.5 * SEAT_CELL_M for _, depths in bands)
        middle = min(0.5 * (back + body_front), body_front - LIE_FROM_FRONT_M)
    else:
        middle = min(max(0.5 * (depth.min() + body_front), depth.min() + LIE_FROM_BACK_M),
                     body_front - LIE_FROM_FRONT_M)
    front = band_front(cells, points, forward, along)
    front = float(depth.max()) if front is None else front
    spot = {"seat_xy": along * lateral + (front - 0.24) * forward, "facing": forward,
            "stand_xy": along * lateral + (front + STAND_GAP_M) * forward}
    return {"head": sign * lateral, "lie_xy": along * lateral + middle * forward, "candidates": [spot], **spot}


def _sit_spots(scene, points, forward, offset, cells) -> list[dict]:
    """Return the ways of sitting on the seat top ``points`` (k, 2) facing ``forward``, first first:
    :func:`_sit_spot` at the drawn ``offset``, then at the other ``SLIDE_OFFSETS`` nearest it first,
    those whose stand spot is on walkable floor before those whose is not (a coffee table before
    part of a long bench: the sitter moves along it); one spot on a seat too narrow to slide on.
    Places where the polygon holds no seat top (``cells``, :func:`seat_top_cells`: an L-shaped
    sofa's inner corner) are left out while others remain."""
    offsets = [offset, *sorted(SLIDE_OFFSETS, key=lambda o: abs(o - offset))]
    spots = [spot for spot in (_sit_spot(points, forward, o, cells) for o in offsets) if spot is not None] \
        or [_sit_spot(points, forward, o) for o in offsets]
    free = scene.walkable.is_walkable(np.array([spot["stand_xy"] for spot in spots]))
    ordered, seen = [], []
    for k in sorted(range(len(spots)), key=lambda k: (not free[k], k)):
        if not any(np.allclose(spots[k]["seat_xy"], other, atol=0.02) for other in seen):
            ordered.append(spots[k])
            seen.append(spots[k]["seat_xy"])
    return ordered


def _sit_spot(points, forward, offset, cells=None) -> dict | None:
    """Return ``seat_xy``, ``facing``, ``front_m`` and ``stand_xy`` sitting on the seat top ``points``
    (k, 2) facing ``forward``.

    ``offset`` in [-1, 1] places the hips along a seat wider than 0.8 m (a sofa, a bench).
    ``front_m`` is the seat's front edge along ``forward``, metres: across the hips' band of
    ``cells`` (:func:`~pipeline.motion.seat_top.band_front`; None returned where that band holds
    no seat top), or the polygon's when no ``cells`` are given. The stand spot lies
    ``STAND_GAP_M`` before it.
    """
    forward = np.asarray(forward, dtype=np.float64)
    lateral = np.array([-forward[1], forward[0]])
    depth = points @ forward
    across = points @ lateral
    spare = max(0.0, 0.5 * (across.max() - across.min()) - 0.4)
    along = 0.5 * (across.max() + across.min()) + offset * spare
    back = depth.min() + min(0.2, 0.45 * (depth.max() - depth.min()))
    front = float(depth.max()) if cells is None else band_front(cells, points, forward, along)
    if front is None:
        return None
    return {"seat_xy": along * lateral + back * forward, "facing": forward, "front_m": front,
            "stand_xy": along * lateral + (front + STAND_GAP_M) * forward}


def _front(layout) -> float:
    """Return the seat's front edge along the layout's facing, metres: its ``front_m`` (the hips'
    band, :func:`_sit_spot`), else the seat-top polygon's."""
    front = layout.get("front_m")
    return float(np.max(layout["surface"][:, :2] @ layout["facing"])) if front is None else float(front)


def _has_backrest(scene, points, forward, height) -> bool:
    """Return whether geometry rises 0.2-0.45 m above the seat along any of its edges (a backrest,
    arms, or a wall it stands against): then the seat is sat on only its own way."""
    probes = []
    for axis in (np.asarray(forward, dtype=np.float64), np.array([-forward[1], forward[0]])):
        lateral = np.array([-axis[1], axis[0]])
        depth, across = points @ axis, points @ lateral
        samples = np.linspace(across.min() + 0.05, across.max() - 0.05, 5)
        for edge in (depth.min() + 0.04, depth.max() - 0.04):
            probes += [[*(a * lateral + edge * axis), height + z] for a in samples for z in (0.2, 0.3, 0.45)]
    return bool(np.any(scene.sdf.query(np.array(probes)) < 0.02))


def _room_behind(scene, layout) -> float:
    """Return the free floor (m) behind a stand spot, away from the seat along its facing, up to 1 m:
    where the body stands and turns before sitting (shins, hips and hands' heights clear by 5 cm)."""
    facing = np.asarray(layout["facing"], dtype=np.float64)
    steps = np.arange(0.0, 1.0001, 0.05)
    line = np.asarray(layout["stand_xy"], dtype=np.float64) + steps[:, None] * facing
    points = np.concatenate([np.column_stack([line, np.full(len(line), z)]) for z in (0.3, 0.6, 0.9)])
    blocked = (scene.sdf.query(points) < 0.05).reshape(3, -1).any(axis=0)
    return float(steps[np.argmax(blocked)]) if blocked.any() else float(steps[-1])


def _forward_variants(layout) -> list[dict]:
    """Return a sit layout and its variants with the pelvis ``SEAT_FORWARD_M`` further forward, as
    far as ``PELVIS_FRONT_MARGIN_M`` behind the seat's front edge (a body deeper than the seat
    allows in front of its backrest sits forward on it)."""
    facing = np.asarray(layout["facing"], dtype=np.float64)
    room = _front(layout) - PELVIS_FRONT_MARGIN_M - float(layout["seat_xy"] @ facing)
    # A seat shallower than the next step still offers all the room it has (a stool 0.16 m deep: 0.038 m).
    steps = [step for step in SEAT_FORWARD_M if step < room - 0.005] or [0.0]
    if room - steps[-1] >= 0.005 and steps[-1] < SEAT_FORWARD_M[-1]:
        steps.append(min(room, SEAT_FORWARD_M[-1]))
    return [{**layout, "seat_xy": layout["seat_xy"] + step * facing} for step in steps]


def _sit_adjusted(layout, rig) -> dict:
    """Return a sit layout with the knees past the seat's edge and, on a high seat, the stand spot
    ``PERCH_GAP_M`` from its front edge (backing onto it)."""
    layout = knees_past_edge(layout, rig)
    if not perches(rig, layout["height_m"]):
        return layout
    facing = layout["facing"]
    front = _front(layout)
    return {**layout, "stand_xy": layout["stand_xy"] + (front + PERCH_GAP_M - float(layout["stand_xy"] @ facing)) * facing}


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
    front = _front(layout)
    behind = front - KNEE_REACH * thigh - float(layout["seat_xy"] @ forward)
    if behind <= 0:
        return layout
    return {**layout, "seat_xy": layout["seat_xy"] + behind * forward}


def approach_point(scene, layout, rng, where, start_xy=None, seat_path=None):
    """Return a walkable approach point for the seat, (2,) metres.

    First the close approach (:func:`close_approach`): 0.3-0.5 m from the stand spot, in front,
    at an angle or beside it, whichever makes the shortest walk from ``start_xy``. When none is
    free (a chair pushed in at a table, a sofa behind a coffee table), the free floor from which
    the stand spot is reached straight from the front, at an angle or from the side, farther out
    (:func:`pipeline.scene.targets.seat_approach`).

    Parameters
    ----------
    start_xy : (2,) float, optional
        The character's position: the point must be reachable from it.
    seat_path : str, optional
        The seat's prim path, kept out of the "what blocks it" answer.

    Raises
    ------
    SeatUnusable
        No walkable point reaches the stand spot in a straight line; names the object
        nearest to the stand spot (what blocks it).
    """
    from pipeline.scene.targets import blocking_object, seat_approach

    point = close_approach(scene, layout, start_xy, rng)
    if point is None:
        point = seat_approach(scene, layout["stand_xy"], layout["facing"], start_xy, rng)
    if point is None:
        blocker = blocking_object(scene, layout["stand_xy"], exclude=(seat_path,) if seat_path else ())
        raise SeatUnusable(f"the seat {seat_path or ''} has no free approach: no reachable floor leads straight to "
                          f"its front edge from the front, an angle or a side; {blocker} stands in the way "
                          "(move it, or pull the seat out)", where=where)
    return point


def close_approach(scene, layout, start_xy, rng):
    """Return the close approach point (2,) metres, or None when none is free.

    Candidates lie ``APPROACH_RANGE_M`` from the stand spot at ``APPROACH_ANGLES_RAD`` from the
    seat's facing; each must be walkable, reachable from ``start_xy`` and see the stand spot along
    a clear straight line. The cheapest wins: straight-line distance from the start, plus the last
    steps, plus ``APPROACH_ANGLE_COST_M`` per radian off the front (a tie, ``rng``'s draw).
    """
    from pipeline.scene.targets import clear_line, reachable_cells

    stand = np.asarray(layout["stand_xy"], dtype=np.float64)
    forward = np.asarray(layout["facing"], dtype=np.float64)[:2]
    angle, radius = (grid.ravel() for grid in np.meshgrid(APPROACH_ANGLES_RAD, APPROACH_RANGE_M, indexing="ij"))
    c, s = np.cos(angle), np.sin(angle)
    directions = np.column_stack([c * forward[0] - s * forward[1], s * forward[0] + c * forward[1]])
    points = stand + radius[:, None] * directions
    grid = scene.walkable
    free = grid.is_walkable(points)
    cells = grid.world_to_cell(points[free])
    free[free] = reachable_cells(grid, start_xy)[cells[:, 0], cells[:, 1]]
    walked = radius + (0.0 if start_xy is None else np.linalg.norm(points - np.asarray(start_xy), axis=1))
    cost = walked + APPROACH_ANGLE_COST_M * np.abs(angle) + 1e-3 * rng.random(len(angle))
    for index in np.argsort(cost, kind="stable"):
        if free[index] and _clear_line(scene, points[index], stand) and clear_line(scene.sdf, points[index], stand):
            return points[index]
    return None


def _clear_line(scene, a, b):
    """Return whether the straight line from ``a`` to ``b`` (2,) keeps 0.1 m from the scene at the
    shins, knees and hips (0.15, 0.35, 0.6 m up)."""
    samples = np.linspace(0.0, 1.0, 12)[:, None]
    line = a + samples * (b - a)
    heights = [0.15, 0.35, 0.6]
    points = np.concatenate([np.column_stack([line, np.full(len(line), z)]) for z in heights])
    return bool(np.all(scene.sdf.query(points) > 0.1))


def _arms_to(rig, rotations, root, targets, palms_down_yaw=None):
    """Return rotations with the wrists reaching ``targets`` {side: (T, 3)} world metres, elbows out and down.

    With ``palms_down_yaw`` (T,) body yaw, radians, the hands lie flat, palms down, fingers
    pointing the body's way (pressing on a seat or an armrest).
    """
    body = rig.body
    world = forward_kinematics(body, rotations, root)
    for side in SIDES:
        shoulder = world[:, rig.joint(f"{side}Arm"), :3, 3]
        outward = shoulder - world[:, rig.joint("Spine2"), :3, 3]
        outward[:, 2] = 0
        pole = shoulder + np.array([0, 0, -0.3]) + 0.6 * outward
        rotations = two_bone_ik(body, rotations, root, f"{side.lower()}_arm", targets[side], pole,
                                keep_end_orientation=False)
    if palms_down_yaw is not None:
        world = forward_kinematics(body, rotations, root)
        for side, sign in zip(SIDES, (-1.0, 1.0)):
            # Hanging fingers turned forward (about the lateral axis), then the palm from facing the
            # thigh to facing down (about the forward axis).
            flat = rot_axis(Y_AXIS, sign * np.pi / 2) @ rot_axis(X_AXIS, -np.pi / 2) \
                @ quat_to_matrix(rig.standing_world[rig.joint(f"{side}Hand")])
            desired = rot_z(palms_down_yaw) @ flat
            forearm = world[:, rig.joint(f"{side}ForeArm"), :3, :3]
            rotations[:, rig.joint(f"{side}Hand")] = matrix_to_quat(np.swapaxes(forearm, 1, 2) @ desired)
    return rotations


def _thigh_targets(rig, rotations, root):
    """Return {side: (T, 3)} wrist targets resting on the thighs, world metres."""
    world = forward_kinematics(rig.body, rotations, root)
    targets = {}
    for side in SIDES:
        hip = world[:, rig.joint(f"{side}UpLeg"), :3, 3]
        knee = world[:, rig.joint(f"{side}Leg"), :3, 3]
        targets[side] = hip + 0.55 * (knee - hip) + np.array([0.0, 0.0, 0.11])
    return targets


def _seated_frames(rig, seat_xy, yaw, hips_z, lean, feet, arms_weight, push=None):
    """Return (rotations, root) of seated frames: hips at ``seat_xy``/``hips_z``, feet planted.

    Parameters
    ----------
    seat_xy : (T, 2) float
    yaw, hips_z, lean, arms_weight : (T,) float
        Body yaw, hips height, trunk lean (forward +, radians), hands-on-thighs weight.
    feet : dict
        Foot world placements as from ``Rig.foot_world``.
    push : tuple, optional
        ``({side: (3,) wrist target}, (T,) weight)``: hands pushing on the seat or armrests,
        blended over the hands on the thighs.
    """
    frames = len(seat_xy)
    root = np.column_stack([seat_xy, hips_z])
    rotations = rig.base(frames)
    rotations[:, 0] = rig.root_rotation(yaw, pitch=0.6 * lean)
    for name, share in (("Spine", 0.3), ("Spine1", 0.4), ("Spine2", 0.3)):
        rig.rotate(rotations, name, X_AXIS, 0.4 * lean * share)
    rotations = rig.solve_legs(rotations, root, feet)
    arms = [rig.joint(f"{s}{p}") for s in SIDES for p in ("Arm", "ForeArm", "Hand")]
    thighs = _thigh_targets(rig, rotations, root)
    resting = _arms_to(rig, rotations.copy(), root, thighs)
    weight = np.broadcast_to(smoothstep(arms_weight)[:, None], (frames, len(arms)))
    posed = slerp(rotations[:, arms], resting[:, arms], weight)
    if push is not None:
        # The wrists travel from the thighs to the push spots in a low arc (never through the seat).
        targets, push_weight = push
        w = smoothstep(push_weight)[:, None]
        arc = {side: thighs[side] + w * (targets[side] - thighs[side])
               + np.array([0.0, 0.0, PUSH_ARC_M]) * np.sin(np.pi * w) for side in SIDES}
        pushing = _arms_to(rig, rotations.copy(), root, arc, palms_down_yaw=yaw)
        reaching = np.broadcast_to(np.minimum(1.0, 3.0 * w), weight.shape)
        hands = [rig.joint(f"{s}Hand") for s in SIDES]
        pushing[:, hands] = slerp(resting[:, hands], pushing[:, hands], np.broadcast_to(w, (frames, 2)))
        posed = slerp(posed, pushing[:, arms], reaching)
    rotations[:, arms] = posed
    return rotations, root


def _lowest_clear_height(rig, scene, candidates_z, pose_at, exclude, seat_height):
    """Return (height, found): the lowest of ``candidates_z`` (ascending) whose pose keeps markers out
    of the scene with the buttocks on the seat: no lower than ``SEAT_SAG_M`` under ``seat_height`` (a
    thin seat the sparse markers could pass through is sat on, not sunk into); the highest candidate
    and False when none is clear.

    Every ``CLEAR_SEARCH_STRIDE``-th candidate is posed first; then those just below the lowest
    clear one (clearance only grows with height but for a notch narrower than the stride).
    """
    coarse = np.arange(0, len(candidates_z), CLEAR_SEARCH_STRIDE)
    clear = coarse[_clear(rig, scene, candidates_z[coarse], pose_at, exclude, seat_height)]
    if not len(clear):
        return float(candidates_z[-1]), False
    below = np.arange(max(0, clear[0] - CLEAR_SEARCH_STRIDE + 1), clear[0])
    fine = below[_clear(rig, scene, candidates_z[below], pose_at, exclude, seat_height)] if len(below) else below
    return float(candidates_z[fine[0] if len(fine) else clear[0]]), True


def seated_height(rig, scene, layout, feet_anchors):
    """Return (hips height m, found, perched feet or None) of sitting on ``layout`` from ``feet_anchors`` (2, 3).

    The lowest hips height whose seated pose keeps every marker above the feet out of the
    scene (:func:`_lowest_clear_height`): sitting with the feet planted, or perched on a high
    seat with the feet on a rung or hanging (:func:`perch_feet`, returned). ``found`` is False
    when no height up to ``SEAT_SEARCH_M`` over the seat is clear (knees into a table, hanging
    feet into the next stool).
    """
    yaw = float(yaw_of(layout["facing"]))
    placed = None
    exclude = list(FOOT_MARKER_INDICES)
    if perches(rig, layout["height_m"]):
        nominal = np.array([*layout["seat_xy"], layout["height_m"] + PERCH_HIP_ABOVE_SEAT_M])
        placed = perch_feet(rig, scene, nominal, yaw, None if "head" in layout else layout["footprint"])
        lean = 0.05
        # Hanging feet count in the search (into the next stool's ring); feet on a rung rest on it.
        if any(placed[side][2] != 0.0 for side in SIDES):
            exclude = []

        def feet_for(count):
            return _moving_feet(rig, feet_anchors, placed, np.ones(count))
    else:
        lean = -0.05

        def feet_for(count):
            return rig.planted_feet(feet_anchors, count)

    def seated(z):
        count = len(z)
        return _seated_frames(rig, np.repeat(layout["seat_xy"][None], count, axis=0), np.full(count, yaw), z,
                              np.full(count, lean), feet_for(count), np.ones(count))

    candidates = layout["height_m"] + np.arange(0.03, SEAT_SEARCH_M, 0.005)
    hips_z, found = _lowest_clear_height(rig, scene, candidates, seated, exclude, layout["height_m"])
    return hips_z, found, placed


def buttocks_gap(rig, scene, layout, feet_anchors, height) -> float:
    """Return how far (m) the seated buttocks stay above the surface under them, sitting on ``layout``
    from ``feet_anchors`` (2, 3) at ``height`` (:func:`seated_height`'s answer): the higher buttock
    marker's gap to the top traced down on the SDF, or to the seat's height where that top is not the
    seat's: more than ``SEAT_SAG_M`` below it (a thin seat the SDF holds no cell of) or more than
    ``SEAT_TOP_ABOVE_M`` above it (a backrest's top the hips were lifted onto)."""
    hips_z, _, placed = height
    yaw = float(yaw_of(layout["facing"]))
    feet = rig.planted_feet(feet_anchors, 1) if placed is None else _moving_feet(rig, feet_anchors, placed, np.ones(1))
    rotations, root = _seated_frames(rig, layout["seat_xy"][None], np.array([yaw]), np.array([hips_z]),
                                     np.array([0.05 if placed is not None else -0.05]), feet, np.ones(1))
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers")[0]
    buttocks = markers[[rig.body.marker_names.index(n) for n in ("LBUM", "RBUM")]]
    below = surface_below(scene, buttocks)
    height = layout["height_m"]
    below = np.where((below < height - SEAT_SAG_M) | (below > height + SEAT_TOP_ABOVE_M), height, below)
    return float(np.max(buttocks[:, 2] - below))


def _clear(rig, scene, heights, pose_at, exclude, seat_height) -> np.ndarray:
    """Return whether the pose at each of ``heights`` (n,) keeps its markers (less ``exclude``) out of
    the scene with the buttocks no lower than ``SEAT_SAG_M`` under ``seat_height``, (n,) bool."""
    rotations, root = pose_at(heights)
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers")
    keep = np.setdiff1d(np.arange(markers.shape[1]), exclude)
    points = markers[:, keep].reshape(-1, 3)
    distance = scene.sdf.query(points).reshape(len(heights), -1)
    # Thin parts (a slatted bench, a stool's seat) hold no SDF cell centre: their fine voxels count too.
    thin = scene.sdf.inside(points).reshape(len(heights), -1).any(axis=1)
    buttocks = markers[:, [rig.body.marker_names.index(n) for n in ("LBUM", "RBUM")], 2].min(axis=1)
    return (distance.min(axis=1) >= SEAT_CLEARANCE_M) & ~thin & (buttocks >= seat_height - SEAT_SAG_M)


def sit_down(rig, scene, layout, feet_anchors, fps, known=None):
    """Return (rotations, root) of sitting down from standing at the stand spot, feet planted.

    ``known``: :func:`seated_height`'s answer for these feet when already known."""
    frames = int(round(SIT_DOWN_S * fps))
    yaw = float(yaw_of(layout["facing"]))
    feet = rig.planted_feet(feet_anchors, frames)
    start_xy = np.asarray(layout["stand_xy"], dtype=np.float64)
    hips_z = (known or seated_height(rig, scene, layout, feet_anchors))[0]
    u = np.arange(1, frames + 1) / frames
    move = smoothstep(u / 0.85)[:, None]
    xy = start_xy + move * (layout["seat_xy"] - start_xy)
    stand_z = rig.standing_hips_z
    z = stand_z + (hips_z - stand_z) * smoothstep((u - 0.1) / 0.85)
    lean = 0.75 * np.sin(np.pi * np.clip(u / 0.9, 0, 1)) ** 1.5 - 0.05 * smoothstep(u)
    rotations, root = _seated_frames(rig, xy, np.full(frames, yaw), z, lean, feet, smoothstep((u - 0.3) / 0.6))
    return rotations, root


def perches(rig, height_m) -> bool:
    """Return whether a seat ``height_m`` (m) high is perched on: the feet cannot stay flat on the floor.

    True when, seated with the hip joints ``PERCH_HIP_ABOVE_SEAT_M`` above the seat, the floor
    lies lower below the hips than the shin plus a thigh sloping down ``PERCH_THIGH_SLOPE_RAD``
    reach (a bar or counter stool; a chair, sofa or bed keeps the feet on the floor).
    """
    drop = height_m + PERCH_HIP_ABOVE_SEAT_M - rig.foot["Left"]["ankle_height"]
    return bool(drop > rig.lower_leg + rig.upper_leg * np.sin(PERCH_THIGH_SLOPE_RAD))


def feet_off_floor(rig, rotations, root) -> bool:
    """Return whether both ankles of a pose (J, 4) at ``root`` (3,) are more than ``FOOT_LIFT_M / 2``
    above their standing height: the feet hang or rest on a rung (perched), not on the floor."""
    world = forward_kinematics(rig.body, np.asarray(rotations, dtype=np.float64)[None],
                               np.asarray(root, dtype=np.float64)[None])[0]
    return all(world[rig.joint(f"{side}Foot"), 2, 3] > rig.foot[side]["ankle_height"] + FOOT_LIFT_M / 2
               for side in SIDES)


def perch_feet(rig, scene, root, yaw, rung_box=None) -> dict:
    """Return where the feet go perched on a high seat: ``{side: (anchor (3,), lift, pitch)}``.

    On a rung or foot rest when one lies below the front of the seat (a surface 0.12 m above the
    floor or higher, at least 0.15 m below the seat) within ``RUNG_REACH_M`` of the seat's own
    footprint ``rung_box`` (2, 2) (min, max xy, metres; not the next stool's foot ring), flat on it;
    else hanging in front of the seat's base, shins slightly forward, toes down. ``root`` (3,) is
    the seated hips position, metres. ``rung_box`` None: no rungs (a bed's frame under the mattress
    is no foot rest).
    """
    forward = facing_of(yaw)
    left = np.array([np.cos(yaw), np.sin(yaw)])
    seat_top = surface_below(scene, np.asarray(root, dtype=np.float64)[None])[0]
    placed = {}
    for side, sign in zip(SIDES, (1.0, -1.0)):
        knee = root[:2] + sign * STANCE_HALF_WIDTH_M * left + rig.upper_leg * forward
        rung_xy = knee - RUNG_BEHIND_KNEE_M * forward
        top = surface_below(scene, np.array([[*rung_xy, seat_top - 0.05]]))[0]
        ankle_height = rig.foot[side]["ankle_height"]
        own = rung_box is not None and bool(np.all(rung_xy >= np.asarray(rung_box)[0] - RUNG_REACH_M)
                                            and np.all(rung_xy <= np.asarray(rung_box)[1] + RUNG_REACH_M))
        if own and RUNG_MIN_M <= top <= seat_top - RUNG_BELOW_SEAT_M:
            placed[side] = (np.array([*rung_xy, yaw + sign * 0.1]), top + 0.005, 0.0)
            continue
        hang = root[2] - PERCH_HIP_ABOVE_SEAT_M + 0.02 - rig.lower_leg * np.cos(HANG_SHIN_RAD)
        ankle_xy = knee + rig.lower_leg * np.sin(HANG_SHIN_RAD) * forward
        # In front of a seat's base that reaches down (a bed, a box stool): swung forward until clear.
        heel = rig.foot[side]["heel"]
        for _ in range(HANG_FORWARD_STEPS):
            probes = np.array([[*(ankle_xy + heel[1] * -forward), hang + heel[2]], [*ankle_xy, hang],
                               [*ankle_xy, hang + 0.12]])
            if scene.sdf.query(probes).min() > 0.03:
                break
            ankle_xy = ankle_xy + HANG_FORWARD_STEP_M * forward
        placed[side] = (np.array([*ankle_xy, yaw + sign * 0.1]), max(hang - ankle_height, 0.0), HANG_TOES_RAD)
    return placed


def step_profile(progress):
    """Return (travel, lift) fractions of a foot's step at ``progress`` (T,) in [0, 1], each (T,).

    The foot rises first, travels, and comes straight down at the end: it travels only
    while its lift is above ``smoothstep(1 - (1 - STEP_TRAVEL_SHARE) / 2 / STEP_LIFT_SHARE)``
    (0.74 of the full lift), so a moving foot never grazes the floor and a foot on the
    floor never moves.
    """
    progress = np.asarray(progress, dtype=np.float64)
    lift = smoothstep(progress / STEP_LIFT_SHARE) * (1.0 - smoothstep((progress - 1.0 + STEP_LIFT_SHARE) / STEP_LIFT_SHARE))
    travel = smoothstep((progress - (1.0 - STEP_TRAVEL_SHARE) / 2) / STEP_TRAVEL_SHARE)
    return travel, lift


def _moving_feet(rig, start_anchors, placed, weight):
    """Return ``solve_legs`` feet moving from flat on ``start_anchors`` (2, 3) to ``placed`` by ``weight`` (T,).

    Each foot lifts ``FOOT_LIFT_M`` off its start before it travels (:func:`step_profile`), so
    it leaves and reaches the floor vertically.
    """
    travel, clear = step_profile(weight)
    feet = {}
    for k, side in enumerate(SIDES):
        anchor, lift, pitch = placed[side]
        start = np.asarray(start_anchors[k], dtype=np.float64)
        feet[side] = rig.foot_world(side, start + travel[:, None] * (anchor - start), travel * pitch,
                                    travel * lift + FOOT_LIFT_M * clear)
    return feet


def perch_down(rig, scene, layout, feet_anchors, fps, known=None):
    """Return (rotations, root) of sitting onto a high seat: back onto it, feet up onto a rung or hanging.

    The hips move back and onto the seat top while the feet leave the floor and go to
    :func:`perch_feet` (each in a low arc, a little after the hips set off); the hands rest
    on the thighs. ``known``: :func:`seated_height`'s answer for these feet when already known.
    """
    frames = int(round(SIT_DOWN_S * fps))
    yaw = float(yaw_of(layout["facing"]))
    hips_z, _, placed = known or seated_height(rig, scene, layout, feet_anchors)
    u = np.arange(1, frames + 1) / frames
    start_xy = np.asarray(layout["stand_xy"], dtype=np.float64)
    move = smoothstep((u - 0.05) / 0.6)
    xy = start_xy + move[:, None] * (layout["seat_xy"] - start_xy)
    z = rig.standing_hips_z + move * (hips_z - rig.standing_hips_z)
    lean = 0.3 * np.sin(np.pi * np.clip(u / 0.8, 0, 1)) + 0.05 * smoothstep(u)
    feet = _moving_feet(rig, feet_anchors, placed, smoothstep((u - 0.15) / 0.6))
    return _seated_frames(rig, xy, np.full(frames, yaw), z, lean, feet, smoothstep((u - 0.3) / 0.6))


def perch_rise(rig, seated_root, stand_xy, yaw, feet_anchors, placed, fps):
    """Return (rotations, root) of getting off a high seat: feet down to the floor first, then stand.

    The feet come down from the rung to ``feet_anchors`` (2, 3) while the hips slide forward
    off the seat over them, the trunk leaning a little, then the body straightens at ``stand_xy``.
    """
    frames = int(round(STAND_UP_S * fps))
    u = np.arange(1, frames + 1) / frames
    seated_root = np.asarray(seated_root, dtype=np.float64)
    feet = _moving_feet(rig, feet_anchors, placed, 1.0 - smoothstep(u / 0.45))
    move = smoothstep((u - 0.2) / 0.6)
    xy = seated_root[:2] + move[:, None] * (np.asarray(stand_xy, dtype=np.float64) - seated_root[:2])
    z = seated_root[2] + move * (rig.standing_hips_z - seated_root[2])
    lean = 0.35 * np.sin(np.pi * np.clip((u - 0.1) / 0.8, 0, 1))
    return _seated_frames(rig, xy, np.full(frames, yaw), z, lean, feet, 1.0 - smoothstep((u - 0.4) / 0.4))


def idle(rig, rotations, root, seconds, fps, rng, lying=False):
    """Return a hold of a pose with breathing and slow head motion, (T, J, 4) and (T, 3).

    ``lying``: on the back, breathing only lifts the chest off the surface (never into it)
    and the head turns ``LYING_HEAD_RAD`` on the pillow instead of 0.12 rad.
    """
    frames = max(1, int(round(seconds * fps)))
    t = np.arange(frames) / fps
    held = np.repeat(np.asarray(rotations, dtype=np.float64)[None], frames, axis=0)
    phase = rng.uniform(0, 2 * np.pi, 2)
    ramp = smoothstep(t / 0.5)
    breath = np.sin(2 * np.pi * 0.25 * t + phase[0])
    rig.rotate(held, "Spine1", X_AXIS, ramp * 0.015 * (0.5 + 0.5 * breath if lying else breath))
    head = LYING_HEAD_RAD if lying else 0.12
    rig.rotate(held, "Head", Z_AXIS, ramp * head * np.sin(2 * np.pi * 0.11 * t + phase[1]))
    return held, np.repeat(np.asarray(root, dtype=np.float64)[None], frames, axis=0)


def _feet_at(stand_xy, facing):
    yaw = float(yaw_of(facing))
    return np.stack([foot_target(side, np.asarray(stand_xy), yaw, 0.0) for side in SIDES])


def seat_plan(body, scene, obj, kind, start: State, rng, where, seated_start=False) -> dict:
    """Return how a sit or lie order on ``obj`` is done, before any motion: where, from where, how high.

    The way of sitting (:func:`seat_layout`'s candidates: places along the seat, facings, the
    pelvis further forward) whose stand spot an approach reaches (:func:`approach_point`) and
    whose seated body keeps out of the scene with the buttocks resting on the seat
    (:func:`seated_height`, :func:`buttocks_gap`); lying, the pose fitted on the surface first.
    A walk before the order that ends on ``layout["stand_xy"]`` facing ``layout["facing"]``
    (through ``point``) lets :func:`seat_motion` sit down at once.

    Parameters
    ----------
    body : BodyModel
    scene : SceneGrid
    obj : ObjectInfo
        The seat, its affordance listing ``kind`` (or a sofa or bench to lie along).
    kind : {"sit", "lie"}
    start : State
        Where the character is when it sets off (the side of a bed it gets onto; reachability).
    rng : numpy.random.Generator
        Draws the place along a wide seat and breaks approach ties.
    where : str
        Names the order in errors.
    seated_start : bool
        Start already seated: the first way, no approach.

    Returns
    -------
    dict
        ``prim_path``, ``kind``, ``layout`` (:func:`seat_layout`'s keys for the way chosen:
        ``stand_xy`` (2,), ``facing`` (2,), ``seat_xy`` (2,), ``height_m``, ...), ``point`` (2,) the
        approach point (None when seated at the start), ``nominal`` (2, 3) the feet anchors standing
        on the stand spot, ``height`` (:func:`seated_height`'s answer for them, None when seated at
        the start) and ``lying`` ([rotations (J, 4), root (3,)] of the fitted lying pose, or None).

    Raises
    ------
    MotionError
        The seat has no such affordance.
    SeatUnusable
        A sofa is too short to lie on, no stand spot can be approached, or no way of sitting keeps
        the body out of the scene (naming what is in the way).
    """
    rig = rig_for(body)
    span = lie_span(obj, scene) if kind == "lie" else None
    if obj.affordance is None or kind not in obj.affordance.get("kinds", ()) and span is None:
        raise MotionError(f"{obj.prim_path} cannot be used to {kind} on (affordances: "
                          f"{None if obj.affordance is None else obj.affordance.get('kinds')})", where=where)
    length = float(np.ptp(body.rest_vertices[:, 2]))
    short = span is not None and span[1] - span[0] < length + HEAD_GAP_M
    layout = seat_layout(obj, scene, kind, rng, float(body.rest_vertices[:, 2].max() - rig.hips_height))
    lying = None
    if kind == "lie":
        # Where the body ends lying does not depend on the way there: fitted first, so a sofa too short
        # even with the knees bent or the legs over an arm is refused before any walk.
        *lying, gap = lying_pose(rig, scene, layout["lie_xy"], float(yaw_of(-layout["head"])), layout["height_m"],
                                 short)
        if short and gap > SHORT_LIE_GAP_M:
            raise SeatUnusable(f"{obj.prim_path} is too short to lie on: {span[1] - span[0]:.2f} m between its ends, "
                              f"the body is {length:.2f} m tall and, knees bent or legs over an arm, its back stays "
                              f"{gap:.2f} m off the cushion (lie on a bed or a longer sofa, or sit on it)", where=where)
    options = [_sit_adjusted({**layout, **option}, rig) if kind == "sit" else {**layout, **option}
               for option in layout.get("candidates", [{}])]
    if "lie" in obj.affordance.get("kinds", ()) and not seated_start:
        # A bed is got onto from the side facing the character, not walked round, unless that side is a
        # narrow slot by a wall or a wardrobe and the other is open (along a side, its places keep their
        # order).
        slot = {id(option): _room_behind(scene, option) < SLOT_ROOM_M for option in options}
        options.sort(key=lambda option: (slot[id(option)],
                                         -float(np.asarray(option["facing"]) @ (start.xy - option["seat_xy"]))))
    plan = {"prim_path": obj.prim_path, "kind": kind, "lying": lying}
    if seated_start:
        # No way down is shown: the first way whose planted feet keep out of the scene (a low table
        # before a sofa), else the first.
        layout = next((option for option in options if _feet_clear(rig, scene, option)), options[0])
        return {**plan, "layout": layout, "point": None, "nominal": _feet_at(layout["stand_xy"], layout["facing"]),
                "height": None}
    errors, reachable, blocked, chosen = [], [], [], None
    for candidate in options:
        try:
            point = approach_point(scene, candidate, rng, where, start.xy, obj.prim_path)
        except MotionError as error:
            errors.append(error)
            continue
        # A way of sitting whose seated body cannot keep out of the scene (the back into a stool's
        # backrest: sit further forward; knees into the counter, hanging feet into the next stool: the
        # next way) gives way to the next one that can. Of the clear ones, the first whose buttocks
        # rest on the surface under them (on a high bed's edge the thighs hold the hips up until the
        # pelvis moves forward), else the one nearest to it.
        # Lying on a bed begins sitting on its edge: the same holds there.
        nominal = _feet_at(candidate["stand_xy"], candidate["facing"])
        best_gap = np.inf
        sits_first = kind == "sit" or "lie" in obj.affordance.get("kinds", ())
        for variant in _forward_variants(candidate) if sits_first else [candidate]:
            reachable.append((variant, point, nominal, seated_height(rig, scene, variant, nominal)))
            if not reachable[-1][3][1]:
                continue
            gap = buttocks_gap(rig, scene, variant, nominal, reachable[-1][3]) if sits_first else 0.0
            through = _down_through(rig, scene, variant, nominal, reachable[-1][3], obj.prim_path) \
                if sits_first else None
            if through is not None:
                blocked.append(through)
                continue
            if gap < best_gap:
                chosen, best_gap = reachable[-1], gap
            if gap <= SEAT_REST_GAP_M:
                break
        if chosen is not None:
            break
    if not reachable:
        raise errors[0]
    if chosen is None and blocked:
        raise SeatUnusable(f"no way of sitting down on {obj.prim_path} keeps the body out of the scene: on the way "
                          f"down it passes through {blocked[0]} (pull the seat out, move {blocked[0]}, or "
                          "choose another seat)", where=where)
    if chosen is None and kind == "sit":
        from pipeline.scene.targets import blocking_object

        knees = reachable[0][0]["seat_xy"] + 0.45 * np.asarray(reachable[0][0]["facing"])
        overhead = tuple(o.prim_path for o in scene.objects if o.label.lower() == "ceiling")
        raise SeatUnusable(f"no way of sitting on {obj.prim_path} keeps the seated body out of the scene: "
                          f"{blocking_object(scene, knees, exclude=(obj.prim_path,) + overhead)} is in the way "
                          "of the legs (move it, or choose another seat)", where=where)
    # Lying, the edge is only passed through on the way down: its first reachable side serves.
    layout, point, nominal, height = chosen or reachable[0]
    return {**plan, "layout": layout, "point": point, "nominal": nominal, "height": height}


def _down_through(rig, scene, layout, feet_anchors, height, seat_path) -> str | None:
    """Return the prim path of what the body passes through sitting down on ``layout`` from
    ``feet_anchors`` (2, 3) at ``height`` (:func:`seated_height`'s answer), or None when it keeps out.

    The sit-down (or perch) is posed on ``DOWN_CHECK_FPS`` frames a second; it passes through
    the scene when some frame has more than ``DOWN_MARKERS_ALLOWED`` markers inside beyond
    those the seated pose has (a chest bent over a table's edge, arms through its top: a chair
    left pushed in). What holds most of that frame's markers (their nearest object box, the seat
    ``seat_path`` aside) is named.
    """
    down = perch_down if perches(rig, layout["height_m"]) else sit_down
    rotations, root = down(rig, scene, layout, feet_anchors, DOWN_CHECK_FPS, height)
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers")
    inside = scene.sdf.inside(markers.reshape(-1, 3)).reshape(markers.shape[:2])
    counts = inside.sum(axis=1)
    if counts.max() <= counts[-1] + DOWN_MARKERS_ALLOWED:
        return None
    from pipeline.scene.targets import blocking_object

    worst = int(np.argmax(counts))
    names = [blocking_object(scene, point[:2], exclude=(seat_path,)) for point in markers[worst][inside[worst]]]
    return max(set(names), key=names.count)


def _feet_clear(rig, scene, layout) -> bool:
    """Return whether feet planted on ``layout``'s stand spot (:func:`_feet_at`) keep every foot
    marker out of the scene (toes not in a coffee table before the seat)."""
    count = 1
    rotations, root = _seated_frames(rig, layout["seat_xy"][None], np.array([float(yaw_of(layout["facing"]))]),
                                     np.array([layout["height_m"] + 0.1]), np.zeros(count),
                                     rig.planted_feet(_feet_at(layout["stand_xy"], layout["facing"]), count),
                                     np.ones(count))
    markers = skin(rig.body, forward_kinematics(rig.body, rotations, root), "markers")[0]
    return not bool(scene.sdf.inside(markers[list(FOOT_MARKER_INDICES)]).any())


def plan_holds(plan, obj, kind) -> bool:
    """Return whether a :func:`seat_plan` answer is for this seat and order: the same prim, kind and
    seat top (a sofa narrowed to its free part between the walk and the sit is another seat top)."""
    planned = np.asarray(plan["layout"]["surface"], dtype=np.float64)
    surface = np.asarray(obj.affordance["surface"], dtype=np.float64) if obj.affordance else np.zeros((0, 3))
    return (plan["prim_path"] == obj.prim_path and plan["kind"] == kind and planned.shape == surface.shape
            and bool(np.allclose(planned, surface, atol=1e-6)))


def seat_motion(body, scene, obj, kind, start: State, fps, rng, where, walk_path=None, seated_start=False,
                plan=None):
    """Return the clips of a sit or lie order: [locomotion approach, seat], or [seat] when starting seated
    or standing on the planned stand spot.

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
    plan : dict, optional
        :func:`seat_plan`'s answer made earlier (by the walk before this order, drawn with its
        rng): a ``start`` within ``AT_STAND_M`` of its stand spot sits down at once, on its own
        feet; from elsewhere the approach walks to the plan's point and stand spot first. None,
        or a plan that no longer holds for ``obj`` (:func:`plan_holds`): planned here, from ``start``.

    Returns
    -------
    list of (generator name, Motion)
    """
    rig = rig_for(body)
    if plan is None or not plan_holds(plan, obj, kind):
        plan = seat_plan(body, scene, obj, kind, start, rng, where, seated_start)
    layout, nominal, lying = plan["layout"], plan["nominal"], plan["lying"]
    clips = []
    if seated_start:
        feet, known = nominal, None
    else:
        known = plan["height"]
        if np.linalg.norm(np.asarray(start.xy) - layout["stand_xy"]) <= AT_STAND_M and start.feet is not None:
            feet = np.asarray(start.feet, dtype=np.float64)
        else:
            path = walk_path(start.xy, plan["point"])
            approach = walk(body, start, np.vstack([path, layout["stand_xy"]]), fps, rng,
                            final_yaw=float(yaw_of(layout["facing"])))
            clips.append(("locomotion", approach))
            feet = approach.end_state.feet
        # The walk ends on the stand spot's footprints, as the search assumed: its height holds. Elsewhere
        # the feet's own search decides, unless it finds no clear height where the assumed feet had one.
        if not np.allclose(feet, nominal, atol=1e-6):
            actual = seated_height(rig, scene, layout, feet)
            known = actual if actual[1] or not known[1] else known
    perched = perches(rig, layout["height_m"])
    down_r, down_t = (perch_down if perched else sit_down)(rig, scene, layout, feet, fps, known)
    if kind == "lie":
        lie_r, lie_t = lie_down(rig, scene, layout, down_r[-1], down_t[-1], None if perched else feet, fps, lying)
        down_r, down_t = np.concatenate([down_r, lie_r]), np.concatenate([down_t, lie_t])
    hold_r, hold_t = idle(rig, down_r[-1], down_t[-1], HOLD_S, fps, rng, lying=kind == "lie")
    if seated_start:
        rotations, root = hold_r, hold_t
    else:
        rotations, root = np.concatenate([down_r, hold_r]), np.concatenate([down_t, hold_t])
    seated = Seated(kind, obj.prim_path, np.asarray(layout["stand_xy"]), np.asarray(layout["facing"]), feet,
                    down_r.astype(np.float32), down_t.astype(np.float32))
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(layout["facing"]),
                None if kind == "lie" else feet, seated)
    height = layout["height_m"]
    if kind == "lie" or "lie" in obj.affordance.get("kinds", ()):
        # On a bed the pelvis rests on the duvet or pillows: the check compares it with the top
        # of what lies under it, not with the mattress.
        end_world = forward_kinematics(body, rotations[-1:], root[-1:])
        height = support_height(scene, pelvis_positions(body, end_world)[0])
    check = {"kind": "seat", "frame": len(root) - 1, "prim_path": obj.prim_path, "seat": kind,
             "height_m": height, "surface": layout["surface"]}
    clips.append(("seat", Motion(fps, root, rotations, end_state=end, checks=[check])))
    return clips


def _push_targets(rig, scene, root, yaw):
    """Return {side: (3,)} wrist targets pushing on armrests or the seat beside the hips, or None.

    Traced down on the SDF beside the seated hips (``root`` (3,), body ``yaw``): a surface
    0.1-0.4 m above the seat top is an armrest (hands on it); one level with the seat top is
    the seat (hands beside the thighs). None when either side has neither (a narrow stool):
    then the hands push on the thighs.
    """
    forward = facing_of(yaw)
    left = np.array([np.cos(yaw), np.sin(yaw)])
    seat_top = surface_below(scene, root[None])[0]
    targets = {}
    for side, sign in zip(SIDES, (1.0, -1.0)):
        offsets = np.arange(*PUSH_REACH_M, 0.04)
        points = root[:2] + sign * offsets[:, None] * left + PUSH_AHEAD_M * forward
        tops = surface_below(scene, np.column_stack([points, np.full(len(points), seat_top + 0.45)]))
        rise_above = tops - seat_top
        armrest = np.flatnonzero((rise_above > 0.1) & (rise_above < 0.4))
        level = np.flatnonzero(np.abs(rise_above) < 0.05)
        if len(armrest):
            k = armrest[0]
        elif len(level):
            k = level[0]
        else:
            return None
        # The hand covers the wrist's spot to the fingertips ahead and the thumb inwards.
        cover = points[k] + np.array([[0.0, 0.0], *(0.1 * forward, 0.1 * forward - sign * 0.08 * left,
                                                    -sign * 0.08 * left)])
        top = surface_below(scene, np.column_stack([cover, np.full(len(cover), seat_top + 0.45)])).max()
        targets[side] = np.array([*points[k], top + _palm_depth(rig.body) + PALM_CLEARANCE_M])
    return targets


@functools.lru_cache(maxsize=16)
def _palm_depth(body) -> float:
    """Return how far the lowest hand marker lies below the wrist joint with the hand flat, palm down, metres."""
    rig = rig_for(body)
    root = body.bind_transforms[None, 0, :3, 3]
    world = forward_kinematics(body, rig.base(1), root)
    # Hands reaching forward and down from the shoulders, well within reach.
    targets = {side: world[:, rig.joint(f"{side}Arm"), :3, 3] + np.array([0.0, -0.25, -0.3]) for side in SIDES}
    rotations = _arms_to(rig, rig.base(1), root, targets, palms_down_yaw=np.zeros(1))
    world = forward_kinematics(body, rotations, root)
    markers = skin(body, world, "markers")[0]
    lowest = markers[[body.marker_names.index(n) for n in HAND_MARKERS], 2].min()
    return float(world[0, [rig.joint("LeftHand"), rig.joint("RightHand")], 2, 3].mean() - lowest)


def _swing_feet(rig, start, end, u, timing):
    """Return ``solve_legs`` feet stepping each foot from ``start`` to ``end`` anchors (2, 3) (:func:`step_profile`).

    ``timing`` gives (begin, finish) in ``u`` (T,) for the left and the right foot.
    """
    anchors = np.empty((len(u), 2, 3))
    lift = np.empty((len(u), 2))
    for k, (begin, finish) in enumerate(timing):
        travel, clear = step_profile(np.clip((u - begin) / (finish - begin), 0.0, 1.0))
        anchors[:, k] = start[k] + travel[:, None] * (end[k] - start[k])
        lift[:, k] = FOOT_LIFT_M * clear
    return rig.flat_feet(anchors, lift)


def _rise_frames(rig, seated_root, stand_xy, yaw, feet_anchors, draw_back, lean_peak, push, u):
    """Return (rotations, root, end feet anchors, ``solve_legs`` feet) of one rise for a feet draw-back (m)
    and peak lean (rad)."""
    forward = facing_of(yaw)
    drawn = np.array(feet_anchors, dtype=np.float64)
    drawn[:, :2] -= draw_back * forward
    feet = _swing_feet(rig, np.asarray(feet_anchors, dtype=np.float64), drawn, u, RISE_STEPS)
    lean = lean_peak * np.sin(np.pi * np.clip((u - 0.1) / 0.8, 0.0, 1.0)) ** 1.3
    end_xy = np.asarray(stand_xy, dtype=np.float64) - draw_back * forward
    xy = seated_root[:2] + smoothstep((u - 0.3) / 0.45)[:, None] * (end_xy - seated_root[:2])
    z = seated_root[2] + smoothstep((u - 0.4) / 0.5) * (rig.standing_hips_z - seated_root[2])
    thighs = 1.0 - smoothstep((u - 0.1) / 0.25) if push is not None else 1.0 - smoothstep((u - 0.5) / 0.3)
    push_arg = None if push is None else (push, smoothstep((u - 0.1) / 0.25) * (1.0 - smoothstep((u - 0.55) / 0.25)))
    rotations, root = _seated_frames(rig, xy, np.full(len(u), yaw), z, lean, feet, thighs, push_arg)
    return rotations, root, drawn, feet


def rise(rig, scene, seated_rotations, seated_root, stand_xy, yaw, feet_anchors, fps):
    """Return (rotations, root, feet anchors (2, 3)) of rising from a seat to standing, feet drawn back.

    Not the sit-down played backwards: the feet first step back under the seat's front one
    after the other, the hands go to the armrests or the seat beside the hips (else the
    thighs) and push, the trunk leans forward over the knees, the hips slide forward over the
    feet (weight onto them), and only then do the hips rise, the trunk straightening on the
    way up. The draw-back and the lean are the largest of ``RISE_OPTIONS`` that keep the body
    out of the scene (no more markers inside than seated): a seat against a wall or a bed
    facing a wardrobe gets a shorter lean.

    Parameters
    ----------
    seated_rotations : (J, 4) float
        The seated pose it starts from (blended in over the first frames).
    seated_root : (3,) float
        Seated hips position, metres.
    stand_xy : (2,) float
        Where the hips stood before sitting down.
    yaw : float
    feet_anchors : (2, 3) float
        Planted (left, right) anchors ``(x, y, yaw)`` while seated.

    Returns
    -------
    rotations : (T, J, 4) float64
    root : (T, 3) float64
    feet : (2, 3) float64
        The anchors the body ends standing on.
    """
    frames = int(round(STAND_UP_S * fps))
    u = np.arange(1, frames + 1) / frames
    seated_root = np.asarray(seated_root, dtype=np.float64)
    push = _push_targets(rig, scene, seated_root, yaw)
    seated_markers = skin(rig.body, forward_kinematics(rig.body, np.asarray(seated_rotations)[None],
                                                       seated_root[None]), "markers")[0]
    allowed = int(np.sum(scene.sdf.inside(seated_markers)))
    # The ankles come back at most to just behind the knees.
    seated_world = forward_kinematics(rig.body, np.asarray(seated_rotations)[None], seated_root[None])[0]
    forward = facing_of(yaw)
    room = min(float((seated_world[rig.joint(f"{side}Foot"), :2, 3] - seated_world[rig.joint(f"{side}Leg"), :2, 3])
                     @ forward) for side in SIDES) + ANKLE_BEHIND_KNEE_M
    # Options are judged on every RISE_CHECK_STRIDE-th frame. The first (which most seats allow) is
    # posed in full at once; a later one only once it is chosen.
    sampled = u[::RISE_CHECK_STRIDE]
    for k, (draw_back, lean_peak) in enumerate(RISE_OPTIONS):
        draw_back = float(np.clip(room, 0.0, draw_back))
        posed = _rise_frames(rig, seated_root, stand_xy, yaw, feet_anchors, draw_back, lean_peak, push,
                             u if k == 0 else sampled)
        stride = slice(None, None, RISE_CHECK_STRIDE) if k == 0 else slice(None)
        markers = skin(rig.body, forward_kinematics(rig.body, posed[0][stride], posed[1][stride]), "markers")
        inside = scene.sdf.inside(markers.reshape(-1, 3)).reshape(markers.shape[:2]).sum(axis=1)
        if inside.max() <= allowed:
            break
    if k > 0:
        posed = _rise_frames(rig, seated_root, stand_xy, yaw, feet_anchors, draw_back, lean_peak, push, u)
    rotations, root, drawn, feet = posed
    blend = smoothstep(np.arange(1, RISE_BLEND_FRAMES + 1) / RISE_BLEND_FRAMES)
    first = slice(0, RISE_BLEND_FRAMES)
    rotations[first] = slerp(np.broadcast_to(seated_rotations, (RISE_BLEND_FRAMES,) + rotations.shape[1:]),
                             rotations[first], np.broadcast_to(blend[:, None], (RISE_BLEND_FRAMES, rotations.shape[1])))
    # The legs reach the feet again under the blended hips: a blend of two leg poses leaves them off their spots.
    rotations[first] = rig.solve_legs(rotations[first], root[first], {side: tuple(part[first] for part in feet[side])
                                                                      for side in SIDES})
    return rotations, root, drawn


def stand_up(body, scene, start: State, fps, rng, where) -> Motion:
    """Return standing up from a seat or bed, then a short hold.

    From a seat: :func:`rise`. From a bed: sitting up and swinging the legs off the edge
    (:func:`pipeline.motion.lying.get_up`), then :func:`rise`.
    """
    if start.seated is None:
        raise MotionError("a stand order needs the character to be sitting or lying first", where=where)
    rig = rig_for(body)
    seated = start.seated
    yaw = float(yaw_of(seated.facing))
    parts_r, parts_t = [], []
    sit_rotations, sit_root = np.asarray(start.rotations, dtype=np.float64), np.asarray(start.root, dtype=np.float64)
    if seated.kind == "lie":
        sat = int(round(SIT_DOWN_S * fps)) - 1
        edge_r = seated.down_rotations[sat].astype(np.float64)
        edge_t = seated.down_translation[sat].astype(np.float64)
        perched = feet_off_floor(rig, edge_r, edge_t)
        lying_yaw = head_yaw(rig, sit_rotations, sit_root)
        up_r, up_t = get_up(rig, scene, sit_rotations, sit_root, edge_r, edge_t, lying_yaw, yaw,
                            None if perched else seated.feet, fps)
        parts_r.append(up_r)
        parts_t.append(up_t)
        sit_rotations, sit_root = up_r[-1], up_t[-1]
    else:
        perched = feet_off_floor(rig, sit_rotations, sit_root)
    if perched:
        seat = next(o for o in scene.objects if o.prim_path == seated.prim_path)
        placed = perch_feet(rig, scene, sit_root, yaw,
                            None if "lie" in seat.affordance["kinds"] else np.asarray(seat.bounds)[:, :2])
        rise_r, rise_t = perch_rise(rig, sit_root, seated.stand_xy, yaw, seated.feet, placed, fps)
        feet = np.asarray(seated.feet)
    else:
        rise_r, rise_t, feet = rise(rig, scene, sit_rotations, sit_root, seated.stand_xy, yaw, seated.feet, fps)
    hold_r, hold_t = idle(rig, rise_r[-1], rise_t[-1], 0.3, fps, rng)
    rotations = np.concatenate(parts_r + [rise_r, hold_r])
    root = np.concatenate(parts_t + [rise_t, hold_t])
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(seated.facing), feet, None)
    return Motion(fps, root, rotations, end_state=end)
