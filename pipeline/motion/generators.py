"""The generator plugin interface and the per-character chain (DESIGN §4, §5).

A generator is ``generate(task, start_state, scene, body, rng) -> Motion``: it animates one
order from the previous clip's last frame and returns a clip whose ``segments`` name
itself (and any generator it called, e.g. ``seat`` walking to its approach point with
``locomotion``). Generators are registered by name; ``GENERATOR_FOR_KIND`` says which
one serves each order kind, so a learned generator replaces a reference one by
registering under the same name, without touching the graph.

An ``interact`` order is shared by two partners and generated jointly by a *pair
generator* ``generate_pair(tasks, states, scene, bodies, rng) -> (clips_a, clips_b)``
(registered with :func:`register_pair`): both timelines are first rolled out up to the
matching orders (``pipeline.motion.module.animate_cast``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import slerp, smoothstep
from pipeline.body.skinning import skin
from pipeline.errors import MotionError, SceneError
from pipeline.motion.crowd import PERSON_CLEAR_M, departure_wait, without_people
from pipeline.motion.idle import standing_idle
from pipeline.motion.locomotion import arc_length, foot_target, point_at, walk, wrap
from pipeline.motion.lying import sit_up
from pipeline.motion.pose import SIDES, facing_of, rig_for, yaw_of
from pipeline.motion.seat import SeatUnusable, seat_motion, seat_plan, seat_repair, stand_up
from pipeline.motion.types import Motion, Segment, State, concatenate
from pipeline.motion.upper import shoulder_girdle
from pipeline.scene.doors import FRONT_M
from pipeline.scene.navmesh import find_path
from pipeline.scene.rooms import outside_opening, outside_room, place_middle, place_spots, room_at
from pipeline.scene.routes import sample_route_point
from pipeline.scene.targets import NEAR_BAND_M, reachable_cells, walk_target

#: Upstream: before an interaction the second partner walks to 1.0-1.2 m in front of the first, ...
INTERACT_DISTANCE_M = (1.0, 1.2)
#: ... within ±90° of the first one's facing, up to 10 draws (else see ``approach_partner``).
INTERACT_HALF_ANGLE = np.pi / 2
INTERACT_TRIES = 10
#: B's standing body keeps this horizontal gap from A's body at its approach goal, metres, ...
APPROACH_CLEARANCE_M = 0.15
#: ... and this much from the scene (its points above ``APPROACH_ANKLE_M``: the feet stand on the floor).
APPROACH_SCENE_CLEARANCE_M = 0.01
APPROACH_ANKLE_M = 0.12
#: When no upstream draw is free: rings around A searched in turn (radii, metres), every 10°.
APPROACH_RINGS_M = ((1.0, 1.05, 1.1, 1.15, 1.2), (0.9, 1.3, 1.4, 1.5), (0.8, 1.6, 1.8, 2.0))
#: Free ring points, nearest to A's facing first, tried for a walkable path from B.
APPROACH_PATH_TRIES = 8
#: B comes in to A from where its way is last this far from A (``arrival_direction``), metres, the way
#: sampled every ``ARRIVAL_STEP_M``.
ARRIVAL_M = 1.1
ARRIVAL_STEP_M = 0.05
#: An approach goal whose floor way from B passes nearer A than this is not taken, metres, pelvis to
#: pelvis (two bodies side by side; the way sampled every ``ARRIVAL_STEP_M``): at the fan's edge the way
#: could go right past A (bedroom, A at (1.42, -0.48) facing +x, B at (-0.43, 0.98): 0.18 m).
PASS_CLEAR_M = 0.5
#: With pad="upstream", a route point farther than this from its target's box does not reach it, metres.
TARGET_REACH_M = 1.5
#: A start point this far inside geometry (SDF at knee height) is inside furniture, metres.
INSIDE_TOLERANCE_M = 0.0

Generator = Callable[["Task", State, object, object, np.random.Generator], Motion]
_REGISTRY: dict[str, Generator] = {}
_PAIR_REGISTRY: dict[str, Callable] = {}
GENERATOR_FOR_KIND = {"start": "start", "walk": "locomotion", "interact": "interaction", "sit": "seat", "lie": "seat",
                      "stand": "seat", "act": "act", "stay": "idle", "leave": "leave"}
#: Stepping into place (a few steps, a turn on the spot), m/s.
STEP_SPEED_MPS = 0.8
#: A side step (:func:`step_to` ``keep_facing``): moves up to this long (metres), ending within this
#: turn of the facing, at this speed (m/s; with a step every 0.3 s the feet open to ~0.5 m and close).
SIDE_STEP_M, SIDE_STEP_TURN_RAD, SIDE_STEP_MPS = 1.0, np.radians(45), 0.4
#: A mutual interaction's partners meet on the walk between them, within this share of its
#: length either side of halfway, ...
MEET_SPAN = 0.25
#: ... where the floor is this clear (metres to the walkable edge) if it is anywhere there.
MEET_CLEARANCE_M = 0.4
#: A partner ready earlier (waiting while the other finishes, e.g. gets up) sets off sooner and walks
#: the longer share, timed at this walking speed (``locomotion.walk`` cruises at 1.05-1.3 m/s), m/s; ...
MEET_WALK_MPS = 1.15
#: ... the later one still walks at least this share of the way to meet it.
MEET_LATE_SHARE = 0.25
#: "Walks over to Amy": the walker stops this far from her pelvis (the nearest of these rings with
#: free floor), metres: near enough to talk or touch, clear of her body.
PERSON_GAP_M = (0.9, 1.0, 1.1, 1.25, 1.4)
#: A body's arms reach past the legs' room the walkable grid keeps (its agent radius, 0.15 m): at
#: these heights (hands to shoulders, metres) a walking body's markers lie up to 0.29-0.33 m
#: either side of its pelvis (measured on the cast's walks), a standing one's 0.25 m.
ARM_HEIGHTS_M = (0.65, 0.9, 1.15, 1.4)
#: Walks keep, and spots by a person give, the first of these rooms at ``ARM_HEIGHTS_M`` (the
#: scene's distance there, metres) that the floor allows (a 0.62 m gap between a table and a wall
#: gives 0.29); ...
ARM_ROOM_M = (0.33, 0.27, 0.21)
#: ... a walk may start and end this near a place without it (a stand spot at a seat), metres.
ARM_ROOM_ENDS_M = 0.4
#: A goal nearer than this to where a walker stands is where it stands (it only turns), metres.
STEP_M = 0.15
#: A standing spot "at" an object keeps this gap (metres) from its box: clear of it, within reach.
NEAR_GAP_M = (0.3, 0.9)
#: At a seat, standing spots prefer this cone in front of it (radians either side of its facing).
NEAR_SEAT_HALF_ANGLE = np.radians(45)
#: Standing spots prefer this much free floor around them (metres; arms swing, a partner steps in).
NEAR_CLEARANCE_M = 0.25
#: One standing by a person sees her along a line this high, sampled this often (metres): a wall
#: between them (the next room) does not count as by her.
SIGHT_HEIGHT_M = 1.2
SIGHT_STEP_M = 0.04
#: Two characters' opening spots lie at least this far apart (body to body with room to turn), metres.
START_APART_M = 0.8
#: A character whose first order walks to a place (or leaves by a door) starts this far from the
#: spots at it, on reachable free floor, when the room has such floor (else as far as it has): the
#: walk plays as a walk. Metres.
WALK_START_M = (2.5, 4.0)
#: Without floor that far, the start is drawn among the spots at least this share of the farthest.
WALK_START_SHARE = 0.8
#: Where the band has floor this far from walls and furniture (navmesh clearance, metres), the start
#: is drawn there: a person is seen setting off from the open room, not from against a wall or a corner.
OPEN_FLOOR_M = 0.6
#: First orders that walk the character to their target, and acts that do ("tiptoes over to the
#: wardrobe", "storms off to the door", "collapses onto the sofa": ``act.WALKS`` but pacing on the spot).
WALKING_FIRST = ("walk", "leave")
WALKING_ACTS = ("tiptoe", "storm_off", "collapse")
#: After an opening ``start`` at an open door, these orders make it an entrance: the character
#: starts outside, beyond the doorway, and walks in (an interaction next walks in to the partner;
#: any other order keeps it standing in the room).
ENTERING_NEXT = ("walk", "sit", "lie", "leave", "interact")
#: A ``start`` order's ``action`` when the writer brings the character in (the parser's mark).
ENTER_ACTION = "enter"
#: At most this many queue outside one door, one behind the other.
ENTRANCE_QUEUE = 6

#: A leave target at most this deep across its thin side is a doorway: the character walks through it, metres, ...
DOORWAY_DEPTH_M = 0.3
#: ... to this far past its far face, out of the room; it is hidden once its pelvis is this far past
#: the far face (the whole body through), metres.
LEAVE_BEYOND_M = 0.6
OUT_OF_SIGHT_M = 0.35
#: A walk without a target ("walks in") goes this far towards the middle of the floor, metres.
WALK_IN_M = 2.0
#: Of an entrance's way in, this much past the doorway's front is kept free of others' starts, metres;
#: and a first walk's way, sampled this often (:func:`first_way`).
WAY_IN_M = 1.0
WAY_STEP_M = 0.4
#: How long a ``start`` standing pose holds before the next order, seconds; one queued outside a door
#: behind others who come in by it holds this much longer per place in the queue, so it follows the
#: one ahead in about a metre behind instead of setting off with it 0.85 m behind (probe s35 'Ben
#: follows her in': the pelvises came within 0.56 m as she slowed inside the door).
START_HOLD_S = 0.5
QUEUE_LAG_S = 1.2
#: How long a ``stay`` idles (a ``hold`` stay then idles on to the shot's end), seconds.
STAY_S = 3.0
#: How long an order the library cannot play idles in its place, seconds.
UNPLAYED_S = 2.0
#: Act clips that end down in their pose and hold it into the next orders (``Seated`` of that kind):
#: idles, acts that play seated and ``stand`` keep or end it; anything else gets up first.
HELD_POSES = ("kneel", "crouch")


@dataclass
class Task:
    """One order as a generator receives it.

    Attributes
    ----------
    order : Order
        kind, target label, text, partner.
    index : int
        The order's index in its character's list.
    character : str
    target : ObjectInfo or None
        The concrete scene object the order names.
    fps : float
    first : bool
        The character's first order (a first ``sit``/``lie`` starts seated).
    pad : {"none", "upstream"}
        The shot's ``crafter:pad``: ``upstream`` walks to upstream's random route points
        and starts at a random point; ``none`` walks to the free spot near the target
        nearest to the character.
    partner_xy : (float, float) or None
        Where the order's partner stands when it starts, metres (an act done at someone:
        "kneels before Amy", "nods at Nina"; a walk to someone; set by the motion module).
    others_xy : tuple of (float, float)
        Where the other characters stand when it starts (a walk or leave: where their clip under
        way ends), metres; a walk's goal keeps ``START_APART_M`` from them where it can, and its
        path goes round them (:func:`grid_path`).
    others_paths : tuple of (n, 2) float arrays
        A walk's or leave's: each other character's root xy, metres, per frame from the order's
        start on, as far as its timeline is known (n >= 1); the walk sets off when it passes
        them clear (:func:`set_off_clear`).
    then : (str, ObjectInfo, tuple of ObjectInfo) or None
        A walk's next order when it sits or lies (``kind``) on the object walked to, and the free
        seats of its label it takes instead, nearest first, when this body cannot use that one (set by
        the motion module): the walk ends on that sit's stand spot, turned to sit (:func:`walk_to_sit`).
    keeps_place : bool
        An ``interact`` order's: the character keeps its place and the partner comes to it in a mutual
        interaction (:func:`stays_put`; set by the motion module): the plot holds it there (its last earlier
        order other than an interaction is a ``stay``: "Amy waits by the window the whole time. Jack comes in
        and hugs her"), or the partner walked over to someone on the way ("Carl walks over to them and shakes
        Ben's hand").
    leaves_next : bool
        A walking act's (``storm_off``, ``tiptoe``) to a door the character leaves through next ("storms
        out", "tiptoes out"; set by the motion module): the walk goes on through the door without stopping,
        and its part from the door's free spot on is the leave's (``act.walk_or_out``).
    """

    order: object
    index: int
    character: str
    target: object
    fps: float
    first: bool = False
    pad: str = "none"
    partner_xy: tuple | None = None
    others_xy: tuple = ()
    others_paths: tuple = ()
    then: tuple | None = None
    keeps_place: bool = False
    leaves_next: bool = False

    @property
    def where(self) -> str:
        """Return ``<character> order <index> (<kind>)``, the name errors carry."""
        return f"{self.character} order {self.index} ({self.order.kind})"


def register(name: str, generator: Generator | None = None):
    """Register ``generator`` under ``name`` (usable as a decorator); replaces any earlier one."""
    def add(function):
        _REGISTRY[name] = function
        return function
    return add(generator) if generator is not None else add


def get_generator(name: str) -> Generator:
    """Return the generator registered as ``name``."""
    if name not in _REGISTRY:
        raise MotionError(f"no generator named {name!r}; registered: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name]


def register_pair(name: str, generator: Callable | None = None):
    """Register a pair generator (for ``interact`` orders) under ``name``; usable as a decorator."""
    def add(function):
        _PAIR_REGISTRY[name] = function
        return function
    return add(generator) if generator is not None else add


def get_pair_generator(name: str) -> Callable:
    """Return the pair generator registered as ``name``."""
    if name not in _PAIR_REGISTRY:
        raise MotionError(f"no pair generator named {name!r}; registered: {', '.join(sorted(_PAIR_REGISTRY))}")
    return _PAIR_REGISTRY[name]


def room_bounds(scene) -> np.ndarray:
    """Return the walkable grid's box, (2, 3) metres (z from 0 to 2.5)."""
    grid = scene.walkable
    low = grid.origin - grid.cell / 2
    high = low + grid.cell * np.array(grid.walkable.shape)
    return np.array([[low[0], low[1], 0.0], [high[0], high[1], 2.5]])


def grid_path(scene, start_xy, goal_xy, where, around: tuple = ()) -> np.ndarray:
    """Return waypoints (k, 2) on the walkable grid (:func:`floor_path`); MotionError naming the order if none.

    ``around``: where other people stand, (2,) metres each: the path goes round them
    (:func:`pipeline.motion.crowd.without_people`, stepping away first from one it starts by),
    ``PERSON_CLEAR_M`` from them, or nearer where only that leaves a way, else as if they were not there.
    """
    start_xy = np.asarray(start_xy, dtype=np.float64)
    for clear_m in PERSON_CLEAR_M if len(around) else ():
        grid, step_out = without_people(scene.walkable, around, start_xy, goal_xy, clear_m)
        try:
            if step_out is None:
                return floor_path(scene, start_xy, goal_xy, grid)
            return np.vstack([start_xy[None], floor_path(scene, step_out, goal_xy, grid)])
        except SceneError:
            continue
    try:
        return floor_path(scene, start_xy, goal_xy)
    except SceneError as error:
        raise MotionError(str(error), where=where) from None


def floor_path(scene, start_xy, goal_xy, grid=None) -> np.ndarray:
    """Return waypoints (k, 2) metres from ``start_xy`` to ``goal_xy`` over the walkable grid
    (``grid``, a ``WalkableGrid``: the scene's, or one with cells taken out of it).

    An end outside the room beyond an open doorway (an entrance, :func:`entrance_xy`) is joined
    to the floor straight through the doorway's middle and the spot in front of it. The way
    keeps room for the arms where the floor allows (:func:`roomy_path`).

    Raises
    ------
    SceneError
        No walkable path (``pipeline.scene.navmesh.find_path``).
    """
    start_xy, goal_xy = (np.asarray(xy, dtype=np.float64) for xy in (start_xy, goal_xy))
    way_in, way_out = _way_through(scene, start_xy), _way_through(scene, goal_xy)
    inner_start = start_xy if way_in is None else way_in[-1]
    inner_goal = goal_xy if way_out is None else way_out[-1]
    path = roomy_path(scene, inner_start, inner_goal, grid)
    parts = ([] if way_in is None else [start_xy[None], way_in[:-1]]) + [path]
    if way_out is not None:
        parts += [way_out[:-1][::-1], goal_xy[None]]
    return np.vstack(parts)


def roomy_path(scene, start_xy, goal_xy, grid=None) -> np.ndarray:
    """Return waypoints (k, 2) metres over the walkable grid (``grid``: the scene's, or one with
    cells taken out of it) that keep room for a walking body's arms.

    For each room of ``ARM_ROOM_M`` in turn: the shortest clear way (``find_path``) when it keeps
    that room (:func:`path_room`); else the way over the floor that has it (:func:`roomy_floors`),
    if that floor joins the ends. When no room is kept anywhere, the shortest clear way (the legs'
    room: a gap behind pulled-out chairs may be the only way).

    Raises
    ------
    SceneError
        No walkable path.
    """
    grid = scene.walkable if grid is None else grid
    shortest = find_path(grid, start_xy, goal_xy)
    room = path_room(scene, shortest)
    if room >= ARM_ROOM_M[0]:
        return shortest
    for room_m, roomy in roomy_floors(scene, np.stack([start_xy, goal_xy])):
        if room >= room_m:
            return shortest
        try:
            return find_path(replace(roomy, walkable=roomy.walkable & grid.walkable), start_xy, goal_xy)
        except SceneError:
            continue
    return shortest


def path_room(scene, path: np.ndarray) -> float:
    """Return the least room for the arms (:func:`arm_room`) along waypoints (k, 2), metres, beyond
    ``ARM_ROOM_ENDS_M`` from its ends (sampled every walkable cell; inf when nothing is that far)."""
    path = np.asarray(path, dtype=np.float64)
    arc = arc_length(path)
    along = np.arange(ARM_ROOM_ENDS_M, arc[-1] - ARM_ROOM_ENDS_M, scene.walkable.cell)
    if not len(along):
        return float("inf")
    return float(arm_room(scene, point_at(path, arc, along)).min())


def _way_through(scene, xy) -> np.ndarray | None:
    """Return the way from ``xy`` (2,) outside the room through a doorway onto the floor: its middle
    and the spot in front of it, (2, 2) metres; None when ``xy`` is on the floor or by no open doorway."""
    if scene.walkable.is_walkable(xy[None])[0]:
        return None
    for door in scene.objects:
        way_in = entrance_xy(scene, door) if _is_door(door) else None
        if way_in is None:
            continue
        # Where an entrance starts, or behind it in the queue (opening_state).
        outward = (way_in[0] - way_in[1]) / np.linalg.norm(way_in[0] - way_in[1])
        along = float((xy - way_in[0]) @ outward)
        aside = float(np.linalg.norm(xy - way_in[0] - along * outward))
        if -LEAVE_BEYOND_M <= along <= ENTRANCE_QUEUE * START_APART_M and aside <= LEAVE_BEYOND_M:
            return np.stack([doorway_exit(scene, door)[0], way_in[1]])
    return None


def _clip(task, generator, motion):
    motion.segments = [Segment(task.index, generator, 0, motion.frames)]
    return motion


@register("locomotion")
def locomotion(task: Task, start: State, scene, body, rng) -> Motion:
    """Return a walk to the order's route point, ending still.

    To an object: of the free standing spots near it that the character can reach
    (:func:`near_spots`), those nearest the object (within ``NEAR_BAND_M`` of the nearest:
    its accessible side, a door's front), the one nearest to the character; when there is none, the reachable free
    floor nearest the object (:func:`pipeline.scene.targets.walk_target`), walked to all the
    same and reported in the ``target`` check's ``repair`` when it does not reach the object.
    Spots within ``START_APART_M`` of another character (``task.others_xy``) are left out while
    others remain. With ``pad="upstream"``, upstream's random point in the object's grown box. Without a
    target ("walks in"): ``WALK_IN_M`` towards the middle of the floor (:func:`walk_in_goal`),
    or with ``pad="upstream"`` a random walkable point. Into a room's place: one of its
    :func:`near_spots`, ending facing into the room (:func:`facing_into`). To a person (the order's
    ``partner``, standing at ``task.partner_xy``): :func:`walk_to_person`.
    """
    if task.order.partner is not None and task.partner_xy is not None:
        return _clip(task, "locomotion", set_off_clear(task, start, body, walk_to_person(task, start, scene, body, rng),
                                                       rng))
    if task.then is not None and task.pad != "upstream":
        motion = walk_to_sit(task, start, scene, body, rng)
        if motion is not None:
            return _clip(task, "locomotion", set_off_clear(task, start, body, motion, rng))
    bounds = None if task.target is None else task.target.bounds
    name = None if task.target is None else task.target.prim_path
    spots = None if task.target is None or task.pad == "upstream" else near_spots(scene, task.target, start.xy)
    repair = None
    if spots is not None and len(spots):
        goal = near_goal(spots, bounds, start.xy, task.others_xy)
    elif task.target is None and task.pad != "upstream":
        goal = walk_in_goal(scene, start.xy)
    elif task.target is not None and task.pad != "upstream":
        try:
            target = walk_target(scene.walkable, bounds, start.xy, rng, name)
        except SceneError as error:
            raise MotionError(str(error), where=task.where) from None
        goal, repair = target.xy, target.repair
    else:
        try:
            goal = sample_route_point(scene.walkable, rng, bounds, room_bounds(scene), target_name=name)
        except SceneError as error:
            raise MotionError(f"no walkable point reaches the target: {error}", where=task.where) from None
        gap = float(box_gap(goal, bounds)[0]) if bounds is not None else 0.0
        if gap > TARGET_REACH_M:
            raise MotionError(f"no walkable point lies within {TARGET_REACH_M} m of {name} (nearest found "
                              f"{gap:.2f} m away): the target is enclosed or outside the room", where=task.where)
    path = grid_path(scene, start.xy, goal, task.where, task.others_xy)
    motion = walk(body, start, path, task.fps, rng, final_yaw=facing_into(scene, task.target, goal),
                  pace=task.order.pace)
    if bounds is not None:
        # Before the walk's goal check, which callers read as the last one (act's routes).
        motion.checks.insert(0, {"kind": "target", "frame": motion.frames - 1, "prim_path": name,
                              "gap_m": round(float(box_gap(goal, bounds)[0]), 4), "repair": repair})
    return _clip(task, "locomotion", set_off_clear(task, start, body, motion, rng))


def facing_into(scene, target, goal) -> float | None:
    """Return the yaw (radians) a walk into a room's place ends facing: into the room, towards
    :func:`pipeline.scene.rooms.place_middle` from ``goal`` (2,) metres; None for any other walk (it ends
    facing the way it came) or when the goal is within ``STEP_M`` of that middle."""
    if target is None or target.place is None:
        return None
    toward = place_middle(scene, target.place) - np.asarray(goal, dtype=np.float64)
    return float(yaw_of(toward)) if np.linalg.norm(toward) > STEP_M else None


def set_off_clear(task: Task, start: State, body, motion: Motion, rng) -> Motion:
    """Return the walk ``motion``, after standing at ``start`` as long as its way is not clear of the
    others walking (:func:`pipeline.motion.crowd.departure_wait` against ``task.others_paths``)."""
    wait = departure_wait(motion.root_translation[:, :2], task.others_paths, task.fps)
    idle = linger(body, start, wait, task.fps, rng)
    return motion if idle is None else concatenate([idle, motion])


def near_goal(spots: np.ndarray, bounds, start_xy, others_xy: tuple = ()) -> np.ndarray:
    """Return where a walk to an object ends among its :func:`near_spots` (n, 2), n >= 1, (2,) metres.

    Clear of where the others stand (``others_xy``: two walking to one place do not end on one
    spot) where possible, in the ring of spots nearest the object's box ``bounds`` (2, 3)
    (``NEAR_BAND_M``: its accessible side, a door's front), the one nearest to ``start_xy``.
    """
    spots = _clear_where_possible(spots, others_xy)
    gaps = box_gap(spots, bounds)
    spots = spots[gaps <= gaps.min() + NEAR_BAND_M]
    return spots[np.argmin(np.linalg.norm(spots - np.asarray(start_xy, dtype=np.float64), axis=1))]


def met_at(scene, tasks: list[Task], state: State) -> np.ndarray:
    """Return where a character stands when someone's first walk up to it sets off, (2,) metres.

    That walk waits for it to stop ("Amy walks to the bookshelf. Jack walks over to her."), so
    a first order that walks to an object is met where that walk ends (:func:`near_goal`, as
    :func:`locomotion` goes); otherwise it is met where it stands at frame 0 (``state``).
    """
    first = next((task for task in tasks if task.order.kind != "start"), None)
    if (first is None or first.order.kind != "walk" or first.order.partner is not None or first.target is None
            or first.pad == "upstream"):
        return state.xy
    spots = near_spots(scene, first.target, state.xy)
    return near_goal(spots, first.target.bounds, state.xy) if len(spots) else state.xy


def walk_to_sit(task: Task, start: State, scene, body, rng) -> Motion | None:
    """Return the walk of an order whose next one sits or lies on the object walked to ("sits on the
    sofa"): one path through the sit's approach point onto its stand spot, ending with the back to
    the seat (:func:`pipeline.motion.seat.seat_plan`); the end state carries the plan (``ready``),
    so the sit sits down at once, on the plan's seat. When this body cannot use that seat
    (:class:`pipeline.motion.seat.SeatUnusable`), the walk goes straight to the first of the
    free seats ``task.then`` offers instead that it can use, with a ``repair`` check naming both.
    None when no seat offers a way of sitting from here (the sit order then reports why, in its place).
    """
    kind, obj, instead = task.then
    try:
        seat, plan, repair = task.target, seat_plan(body, scene, obj, kind, start, rng, task.where), None
    except SeatUnusable as error:
        seat, plan = _usable_instead(instead, body, scene, kind, start, rng, task.where)
        repair = None if plan is None else seat_repair(seat, obj, kind, error.reason)
    except MotionError:
        return None
    if plan is None:
        return None
    stand, facing = np.asarray(plan["layout"]["stand_xy"]), np.asarray(plan["layout"]["facing"])
    path = np.vstack([grid_path(scene, start.xy, plan["point"], task.where, task.others_xy), stand])
    motion = walk(body, start, path, task.fps, rng, final_yaw=float(yaw_of(facing)), pace=task.order.pace,
                  turn_walking=True)
    motion.end_state = replace(motion.end_state, ready=plan)
    motion.checks.insert(0, {"kind": "target", "frame": motion.frames - 1, "prim_path": seat.prim_path,
                             "gap_m": round(float(box_gap(stand, seat.bounds)[0]), 4), "repair": None})
    if repair is not None:
        motion.checks.append(repair)
    return motion


def _usable_instead(seats: tuple, body, scene, kind: str, start: State, rng, where: str):
    """Return ``(seat, plan)``: the first of ``seats`` (ObjectInfo) this body can ``kind`` on from
    ``start`` and its :func:`pipeline.motion.seat.seat_plan`, or ``(None, None)`` when none can be used."""
    for seat in seats:
        try:
            return seat, seat_plan(body, scene, seat, kind, start, rng, where)
        except MotionError:
            continue
    return None, None


def walk_to_person(task: Task, start: State, scene, body, rng) -> Motion:
    """Return a walk up to the order's partner, wherever it is when the walk starts ("walks over to Amy").

    To the free spot by the partner (:func:`person_spots`; clear of the others where it can be)
    on the side the walker comes from (:func:`arrival_side`), round her (:func:`grid_path`), ending turned to face the partner. The walk's ``target`` check names the
    partner and the gap from the spot to the partner's pelvis.

    Raises
    ------
    MotionError
        No free floor by the partner that the walker can reach.
    """
    partner = np.asarray(task.partner_xy, dtype=np.float64)
    spots = person_spots(scene, partner, start.xy)
    others = tuple(xy for xy in task.others_xy if np.linalg.norm(np.asarray(xy) - partner) > 1e-6)
    spots = _clear_where_possible(spots, others)
    if not len(spots):
        raise MotionError(f"no free floor within {PERSON_GAP_M[-1]} m of {task.order.partner} (at "
                          f"({partner[0]:.2f}, {partner[1]:.2f})) that the character can walk to", where=task.where)
    goal = spots[np.argmin(np.linalg.norm(spots - arrival_side(scene, start.xy, partner, spots), axis=1))]
    if np.linalg.norm(goal - start.xy) < STEP_M:  # already by the partner: turn to it
        goal = np.asarray(start.xy, dtype=np.float64)
    path = np.vstack([grid_path(scene, start.xy, goal, task.where, task.others_xy + (tuple(partner),)), goal])
    motion = walk(body, start, path, task.fps, rng, final_yaw=float(yaw_of(partner - goal)), pace=task.order.pace)
    motion.checks.insert(0, {"kind": "target", "frame": motion.frames - 1, "partner": task.order.partner,
                             "gap_m": round(float(np.linalg.norm(goal - partner)), 4), "repair": None})
    return motion


def arrival_side(scene, start_xy, partner_xy, spots: np.ndarray) -> np.ndarray:
    """Return where a walk from ``start_xy`` to a person at ``partner_xy`` (2,) comes within reach of the
    ring of ``spots`` (n, 2) about her, (2,) metres: the floor path's first point that near (round
    furniture the side it arrives from need not be the side nearest the start); ``start_xy`` when
    the floor has no path to her.
    """
    start = np.asarray(start_xy, dtype=np.float64)
    try:
        path = floor_path(scene, start, partner_xy)
    except SceneError:
        return start
    reach = float(np.linalg.norm(spots - partner_xy, axis=1).max())
    along = _sampled(path, STEP_M)
    near = np.flatnonzero(np.linalg.norm(along - partner_xy, axis=1) <= reach)
    return along[near[0]] if len(near) else start


def _sampled(path: np.ndarray, step_m: float) -> np.ndarray:
    """Return the polyline ``path`` (n, 2) sampled at most ``step_m`` apart along each leg, corners kept, (m, 2)."""
    if len(path) < 2:
        return path
    return np.concatenate([np.linspace(p, q, max(2, int(np.ceil(np.linalg.norm(q - p) / step_m)) + 1))
                           for p, q in zip(path[:-1], path[1:])])


def person_spots(scene, xy, start_xy=None) -> np.ndarray:
    """Return where one stands by a person at ``xy`` (2,), (n, 2) metres, n possibly 0.

    Points on rings ``PERSON_GAP_M`` from ``xy`` (every 10 deg), the nearest ring that has any:
    walkable, clear of furniture (:func:`free_standing`), in sight of the person (:func:`in_sight`:
    not across a wall), and, with ``start_xy``, reachable from it; with the first room for the
    arms of ``ARM_ROOM_M`` (:func:`arm_room`: one waits there, a wall beside the shoulder is no
    place to stand) that any ring has, on the nearest ring that has it, else without.
    """
    grid = scene.walkable
    reachable = None if start_xy is None else reachable_cells(grid, start_xy)
    turns = np.radians(np.arange(0, 360, 10))
    rings = [np.asarray(xy, dtype=np.float64) + radius * np.column_stack([np.cos(turns), np.sin(turns)])
             for radius in PERSON_GAP_M]
    found = []
    for points in rings:
        ok = grid.is_walkable(points) & free_standing(scene, points)
        ok[ok] = in_sight(scene, points[ok], xy)
        if reachable is not None and ok.any():
            cells = np.clip(grid.world_to_cell(points), 0, np.array(grid.walkable.shape) - 1)
            ok &= reachable[cells[:, 0], cells[:, 1]]
        found.append(points[ok])
    rooms = [arm_room(scene, points) for points in found]
    for room_m in ARM_ROOM_M:
        for points, room in zip(found, rooms):
            if (room >= room_m).any():
                return points[room >= room_m]
    return next((points for points in found if len(points)), np.zeros((0, 2)))


def in_sight(scene, points, xy) -> np.ndarray:
    """Return whether a straight line at ``SIGHT_HEIGHT_M`` from each point (n, 2) to ``xy`` (2,)
    stays out of the scene's solids (sampled every ``SIGHT_STEP_M``), (n,) bool."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not len(points):
        return np.zeros(0, dtype=bool)
    length = np.linalg.norm(points - np.asarray(xy, dtype=np.float64), axis=1).max()
    share = np.linspace(0.0, 1.0, max(2, int(np.ceil(length / SIGHT_STEP_M)) + 1))
    line = points[:, None] + share[None, :, None] * (np.asarray(xy, dtype=np.float64) - points[:, None])
    samples = np.column_stack([line.reshape(-1, 2), np.full(line.shape[0] * line.shape[1], SIGHT_HEIGHT_M)])
    return scene.sdf.query(samples).reshape(line.shape[:2]).min(axis=1) > SIGHT_STEP_M / 2


def box_gap(xy, bounds) -> np.ndarray:
    """Return the horizontal distance from points (n, 2) to a box (2, 3), (n,) metres (0 inside)."""
    bounds = np.asarray(bounds, dtype=np.float64)
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    return np.linalg.norm(np.maximum(0.0, np.maximum(bounds[0, :2] - xy, xy - bounds[1, :2])), axis=1)


def near_spots(scene, obj, start_xy=None) -> np.ndarray:
    """Return the free standing spots at an object, (n, 2) metres, n possibly 0.

    With ``start_xy`` (2,), only spots reachable from it (``pipeline.scene.targets``).

    Walkable cell centres ``NEAR_GAP_M`` from the object's box, not inside furniture at
    knee, hip or chest height; those with ``NEAR_CLEARANCE_M`` of free floor around them
    when there are any; at a seat, those in front of it (within ``NEAR_SEAT_HALF_ANGLE`` of
    its affordance's facing, from its middle, else in the half-plane it faces) when there
    are any: where one walks up to sit. In a room's place (``obj.place``): its free standing spots past
    its openings, off its walls and furniture (:func:`pipeline.scene.rooms.place_spots`).
    """
    grid = scene.walkable
    if obj.place is not None:
        cells = place_spots(scene, obj.place, start_xy)
        free = free_standing(scene, cells)
        return cells[free] if free.any() else cells
    cells = grid.cell_to_world(np.argwhere(grid.walkable))
    gap = box_gap(cells, obj.bounds)
    clearance = grid.clearance()[grid.walkable]
    keep = (gap >= NEAR_GAP_M[0]) & (gap <= NEAR_GAP_M[1]) & reachable_cells(grid, start_xy)[grid.walkable]
    cells, clearance = cells[keep], clearance[keep]
    free = free_standing(scene, cells)
    cells, clearance = cells[free], clearance[free]
    roomy = clearance >= NEAR_CLEARANCE_M
    if roomy.any():
        cells = cells[roomy]
    if obj.affordance is not None and len(cells):
        facing = np.asarray(obj.affordance["facing"][:2], dtype=np.float64)
        offset = cells - np.asarray(obj.bounds)[:, :2].mean(axis=0)
        along = offset @ facing
        for keep in (along > np.cos(NEAR_SEAT_HALF_ANGLE) * np.linalg.norm(offset, axis=1), along > 0):
            if keep.any():
                return cells[keep]
    return cells


def floor_middle(scene) -> np.ndarray:
    """Return the centroid of the walkable floor, (2,) metres."""
    grid = scene.walkable
    return grid.cell_to_world(np.argwhere(grid.walkable)).mean(axis=0)


def walk_in_goal(scene, xy) -> np.ndarray:
    """Return where a walk without a target goes from ``xy`` (2,): ``WALK_IN_M`` towards the floor's middle.

    The walkable point nearest to that (the middle itself when it is nearer), (2,) metres.
    """
    middle = floor_middle(scene)
    toward = middle - np.asarray(xy, dtype=np.float64)
    distance = float(np.linalg.norm(toward))
    goal = middle if distance <= WALK_IN_M else xy + toward / distance * WALK_IN_M
    return scene.walkable.nearest_walkable(goal[None])[0]


def into_room_yaw(scene, xy) -> float:
    """Return the body yaw (radians) at ``xy`` (2,) facing the middle of the walkable floor."""
    toward = floor_middle(scene) - np.asarray(xy, dtype=np.float64)
    return float(yaw_of(toward)) if np.linalg.norm(toward) > 1e-3 else 0.0


def opening_state(body, scene, rng, tasks: list[Task], taken: tuple = (), partner_xy=None) -> State:
    """Return where a character stands at frame 0, from its orders (DESIGN §5, issue 13).

    A ``start`` order at an open door followed by an order that moves (``ENTERING_NEXT``): an
    entrance, standing outside beyond the doorway facing in (:func:`entrance_xy`; the walk in
    goes through the doorway, :func:`floor_path`); into a room the door does not open into, in
    the next room before that room's opening (:func:`from_next_room`). Any other ``start`` at an object: a free spot
    near it (:func:`near_spots`, drawn by ``rng``; a seated ``start`` stands at the seat, its
    clip starts seated). No ``start`` and a first order that walks to a place or leaves
    (``WALKING_FIRST``, or acts that walk there, ``WALKING_ACTS``): ``WALK_START_M`` from it (:func:`walk_start_spots`;
    into a room: from outside it, :func:`pipeline.scene.rooms.outside_room`), facing it; the
    same from a person it first walks up to (:func:`first_approach`, standing at ``partner_xy``). Otherwise near the first order's target object, else a random walkable point, facing into
    the room. With ``pad="upstream"`` (no start order): a random point and facing, as upstream.

    Parameters
    ----------
    body : BodyModel
    scene : SceneGrid
    rng : numpy.random.Generator
    tasks : list of Task
        The character's orders.
    taken : tuple of (2,) float
        Where characters placed before this one stand; a spot within ``START_APART_M`` of
        one is drawn again among the spots clear of them (two people never start in one place).
    partner_xy : (2,) float, optional
        Where the person of :func:`first_approach` stands when that walk sets off (:func:`met_at`), metres.
    """
    character = tasks[0].character if tasks else "?"
    opening = tasks[0] if tasks and tasks[0].order.kind == "start" else None
    if opening is None and tasks and tasks[0].pad == "upstream":
        return initial_state(body, scene, rng, character)
    if opening is not None and entering(tasks) and (next_room := from_next_room(scene, tasks)) is not None:
        xy, middle = next_room
        return standing_state(body, xy, float(yaw_of(middle - xy)))
    if opening is not None and entering(tasks):
        outside = entrance_xy(scene, opening.target)
        if outside is not None:
            # Several coming in by one door queue outside it, START_APART_M apart, and walk in in turn.
            outward = (outside[0] - outside[1]) / np.linalg.norm(outside[0] - outside[1])
            xy = outside[0].copy()
            for _ in range(ENTRANCE_QUEUE):
                if _clear_of(xy[None], taken)[0]:
                    break
                xy = xy + (START_APART_M + 0.05) * outward
            return standing_state(body, xy, float(yaw_of(-outward)))
    to_person = partner_xy is not None and first_approach(tasks) is not None
    if opening is None and (to_person or tasks and walks_to_target(tasks[0])):
        aim = (np.asarray(partner_xy, dtype=np.float64) if to_person
               else np.asarray(tasks[0].target.bounds)[:, :2].mean(axis=0))
        spots = walk_start_spots(scene, person_spots(scene, aim) if to_person else near_spots(scene, tasks[0].target))
        if not to_person and tasks[0].target.place is not None:
            spots = outside_room(scene, spots, tasks[0].target.place)
        if len(spots):
            # Open floor clear of the others where the band has some: one sets off from the room, not a corner.
            roomy = spots[open_floor(scene, spots) & _clear_of(spots, taken)]
            xy = _draw_clear(roomy if len(roomy) else spots, taken, rng)
            check_start(scene, xy, f"{character} start")
            return standing_state(body, xy, float(yaw_of(aim - xy)))
    target = opening.target if opening is not None else None
    if target is None:
        target = next((task.target for task in tasks if task.target is not None), None)
    spots = near_spots(scene, target) if target is not None else np.zeros((0, 2))
    if len(spots):
        xy = _draw_clear(spots, taken, rng)
    else:
        xy = sample_route_point(scene.walkable, rng, None, room_bounds(scene))
        for _ in range(20):
            if _clear_of(xy[None], taken)[0]:
                break
            xy = sample_route_point(scene.walkable, rng, None, room_bounds(scene))
    check_start(scene, xy, f"{character} start")
    return standing_state(body, xy, into_room_yaw(scene, xy))


def from_next_room(scene, tasks: list[Task]) -> tuple[np.ndarray, np.ndarray] | None:
    """Return where an entrance into a room the door does not open into starts ("comes into the bedroom",
    the front door in the living room): in the next room before that room's opening, and the opening's
    middle it faces, (2,) each, metres (:func:`pipeline.scene.rooms.outside_opening`); None for any
    other entrance (the door's own room: it comes in by the door)."""
    door, goal = tasks[0].target, tasks[1].target
    if goal is None or goal.place is None or room_at(scene, door.doorway.front) == goal.place.index:
        return None
    return outside_opening(scene, goal.place)


def walks_to_target(task: Task) -> bool:
    """Return whether ``task`` walks the character to its target object (a walk, a leave, a tiptoe there)."""
    order = task.order
    return task.target is not None and (order.kind in WALKING_FIRST
                                        or order.kind == "act" and order.action in WALKING_ACTS)


def first_approach(tasks: list[Task]) -> str | None:
    """Return whom a character's first order walks up to, or None: the partner of a ``walk``, or
    the receiver of a one-way ``interact`` it does ("Jack slaps Amy": he comes to her)."""
    order = tasks[0].order if tasks else None
    if order is None or order.partner is None:
        return None
    return order.partner if order.kind == "walk" or (order.kind == "interact" and order.role == "actor") else None


def _draw_clear(spots: np.ndarray, taken: tuple, rng) -> np.ndarray:
    """Return one of ``spots`` (n, 2), n >= 1, drawn by ``rng``; redrawn among those clear of ``taken`` when it
    is not; when none is clear, the spot farthest from them (never on top of someone)."""
    xy = spots[rng.integers(len(spots))]
    if _clear_of(xy[None], taken)[0]:
        return xy
    clear = spots[_clear_of(spots, taken)]
    if len(clear):
        return clear[rng.integers(len(clear))]
    return spots[int(np.argmax(_gaps_to(spots, taken)))]


def walk_start_spots(scene, goals: np.ndarray) -> np.ndarray:
    """Return where a character whose first order walks to one of ``goals`` (n, 2) may start, (m, 2)
    metres, m possibly 0 (the goals: :func:`near_spots` at an object, :func:`person_spots` by a person).

    Free standing floor (walkable, not inside furniture, roomy as :func:`near_spots` asks)
    connected to the goals, whose straight distance to the nearest of them lies in
    ``WALK_START_M``; in a room without such floor, those at least ``WALK_START_SHARE`` of the
    farthest (the walk as long as the room allows).
    """
    if not len(goals):
        return np.zeros((0, 2))
    grid = scene.walkable
    reachable = reachable_cells(grid, goals[0])
    cells = grid.cell_to_world(np.argwhere(reachable))
    clearance = grid.clearance()[reachable]
    free = free_standing(scene, cells) & (clearance >= NEAR_CLEARANCE_M)
    cells = cells[free]
    if not len(cells):
        return cells
    distance = np.linalg.norm(cells[:, None] - goals[None], axis=-1).min(axis=1)
    keep = (distance >= WALK_START_M[0]) & (distance <= WALK_START_M[1])
    if not keep.any():
        keep = (distance >= WALK_START_SHARE * min(distance.max(), WALK_START_M[1])) & (distance <= WALK_START_M[1])
    return cells[keep]


def open_floor(scene, spots: np.ndarray) -> np.ndarray:
    """Return which spots (n, 2) stand ``OPEN_FLOOR_M`` or more from walls and furniture, (n,) bool."""
    grid = scene.walkable
    cells = np.clip(grid.world_to_cell(spots), 0, np.array(grid.walkable.shape) - 1)
    return grid.clearance()[cells[:, 0], cells[:, 1]] >= OPEN_FLOOR_M


def free_standing(scene, cells: np.ndarray) -> np.ndarray:
    """Return which cell centres (n, 2) are clear of furniture at knee, hip and chest height, (n,) bool."""
    if not len(cells):
        return np.zeros(0, dtype=bool)
    heights = np.array([0.3, 0.6, 1.0])
    inside = scene.sdf.query(np.column_stack([np.repeat(cells, len(heights), axis=0),
                                              np.tile(heights, len(cells))])).reshape(len(cells), -1)
    return inside.min(axis=1) > INSIDE_TOLERANCE_M


def arm_room(scene, points: np.ndarray) -> np.ndarray:
    """Return the scene's distance from points (n, 2) at the arms' heights (``ARM_HEIGHTS_M``),
    the least of them, (n,) metres (negative inside)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    heights = np.asarray(ARM_HEIGHTS_M)
    samples = np.column_stack([np.repeat(points, len(heights), axis=0), np.tile(heights, len(points))])
    return scene.sdf.query(samples).reshape(len(points), len(heights)).min(axis=1)


def roomy_floors(scene, ends: np.ndarray):
    """Yield ``(room_m, grid)`` for each room of ``ARM_ROOM_M`` in turn: the walkable grid narrowed to
    where a walking body's arms clear the scene by ``room_m`` metres.

    Walkable cells with that room at arm height (:func:`arm_room`, measured once for all rooms), and
    every walkable cell within ``ARM_ROOM_ENDS_M`` of one of ``ends`` (k, 2) metres (where a walk
    starts and ends: a stand spot at a seat lies nearer to it than that), as a WalkableGrid.
    """
    grid = scene.walkable
    index = np.argwhere(grid.walkable)
    cells = grid.cell_to_world(index)
    near_end = np.linalg.norm(cells[:, None] - np.asarray(ends, dtype=np.float64).reshape(1, -1, 2),
                              axis=-1).min(axis=1) <= ARM_ROOM_ENDS_M
    room = arm_room(scene, cells)
    for room_m in ARM_ROOM_M:
        keep = near_end | (room >= room_m)
        walkable = np.zeros_like(grid.walkable)
        walkable[index[keep, 0], index[keep, 1]] = True
        yield room_m, replace(grid, walkable=walkable)


def entering(tasks: list[Task]) -> bool:
    """Return whether a character's orders open with an entrance: a standing ``start`` at a door
    (an object the scene gave an open doorway: not a window) followed by an order that moves
    (``ENTERING_NEXT``), that the writer made an entrance.

    The parser marks one ("walks in from the door", "comes in", "enters") with ``action``
    ``"enter"`` and keeps the writer's words in ``text``: a start with words but no ``enter``
    ("stands by the door", "waits at the door") stands there in the room. A start with neither
    (hand-written brackets, an LLM's orders) at a door before a move is taken as an entrance.
    """
    if len(tasks) < 2 or tasks[0].order.kind != "start" or (tasks[0].order.pose or "stand") != "stand":
        return False
    opening = tasks[0].order
    said = opening.action == ENTER_ACTION or (opening.action is None and opening.text is None)
    return said and _is_door(tasks[0].target) and tasks[1].order.kind in ENTERING_NEXT


def first_way(scene, tasks: list[Task], state: State) -> tuple:
    """Return spots (2,) along a character's first walk to an object, every ``WAY_STEP_M`` from
    ``START_APART_M`` past its start to its goal (:func:`near_goal`), metres; () when its first
    order (after a ``start``) is no such walk. Nobody else starts on them (corpus 141:1: Jack,
    waiting to walk over to Amy, stood on her way to the desk and she walked through him)."""
    first = next((task for task in tasks if task.order.kind != "start"), None)
    if (first is None or first.order.kind != "walk" or first.order.partner is not None or first.target is None
            or first.pad == "upstream"):
        return ()
    spots = near_spots(scene, first.target, state.xy)
    if not len(spots):
        return ()
    try:
        path = grid_path(scene, state.xy, near_goal(spots, first.target.bounds, state.xy), first.where)
    except MotionError:
        return ()
    arc = arc_length(path)
    return tuple(point_at(path, arc, np.arange(START_APART_M, arc[-1] + 1e-9, WAY_STEP_M)))


def way_in(scene, tasks: list[Task]) -> tuple:
    """Return the spots (2,) an entrance walks through first: the doorway's front in the room and
    ``WAY_IN_M`` on towards the floor's middle, metres; () when ``tasks`` make no entrance. Nobody
    else starts on them (corpus 132:0: Jack set off 0.45 m inside the door Amy came in by)."""
    if not entering(tasks):
        return ()
    outside = entrance_xy(scene, tasks[0].target)
    if outside is None:
        return ()
    front = outside[1]
    toward = floor_middle(scene) - front
    distance = float(np.linalg.norm(toward))
    inside = front if distance < 1e-6 else front + toward / distance * min(WAY_IN_M, distance)
    return front, scene.walkable.nearest_walkable(inside[None])[0]


def _is_door(obj) -> bool:
    """Return whether ``obj`` is a door one comes in by (the scene gave it a doorway; a window's thin box is not)."""
    return obj is not None and getattr(obj, "doorway", None) is not None


def entrance_xy(scene, door) -> np.ndarray | None:
    """Return where one entering through ``door`` stands before walking in and the spot in the room
    in front of it, (2, 2) metres; None when the door is closed or is no doorway (:func:`doorway_exit`).

    Outside: ``LEAVE_BEYOND_M`` past the wall's far face, where a leave ends (out of sight).
    """
    exit_path = doorway_exit(scene, door)
    if exit_path is None:
        return None
    return np.stack([exit_path[1], doorway_front(scene, door, exit_path)])


def queue_place(scene, door, xy) -> int:
    """Return how many stand ahead of ``xy`` (2,) metres in the queue outside ``door`` that
    :func:`opening_state` lines entrants up in (``START_APART_M`` apart, straight out from
    :func:`entrance_xy`'s outside spot); 0 for the first, for a spot off that line, or a target
    that is no open door."""
    outside = entrance_xy(scene, door) if _is_door(door) else None
    if outside is None:
        return 0
    outward = (outside[0] - outside[1]) / np.linalg.norm(outside[0] - outside[1])
    offset = np.asarray(xy, dtype=np.float64) - outside[0]
    along = float(offset @ outward)
    if abs(float(offset @ np.array([-outward[1], outward[0]]))) > 0.05 or along < 0.5 * START_APART_M:
        return 0
    return min(ENTRANCE_QUEUE, int(round(along / (START_APART_M + 0.05))))


def doorway_front(scene, door, exit_path: np.ndarray) -> np.ndarray:
    """Return the walkable spot in front of a doorway on the room side, (2,) metres.

    The door's ``Doorway.front`` when it has one; else as far in front of the box's inner face.
    ``exit_path`` (2, 2) is :func:`doorway_exit`'s way out.
    """
    doorway = getattr(door, "doorway", None)
    if doorway is not None:
        front = doorway.front
    else:
        inward = exit_path[0] - exit_path[1]
        inward = inward / np.linalg.norm(inward)
        half = float(np.abs(inward) @ (0.5 * (np.asarray(door.bounds)[1, :2] - np.asarray(door.bounds)[0, :2])))
        front = exit_path[0] + (half + FRONT_M) * inward
    return scene.walkable.nearest_walkable(np.asarray(front, dtype=np.float64)[None])[0]


def out_of_sight(scene, xy) -> np.ndarray:
    """Return which points (T, 2) lie outside the room beyond an open doorway, (T,) bool.

    Beyond: off the walkable floor, past the doorway's far face by at least ``OUT_OF_SIGHT_M``
    (the whole body through, where a leave hides its character), within its width.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    hidden = np.zeros(len(xy), dtype=bool)
    off_floor = ~scene.walkable.is_walkable(xy)
    for door in scene.objects:
        exit_path = doorway_exit(scene, door)
        if exit_path is None:
            continue
        outward = exit_path[1] - exit_path[0]
        half_depth = float(np.linalg.norm(outward)) - LEAVE_BEYOND_M
        outward = outward / np.linalg.norm(outward)
        side = np.array([-outward[1], outward[0]])
        low, high = np.asarray(door.bounds, dtype=np.float64)[:, :2]
        width = float(np.abs(side) @ (high - low))
        past = (xy - exit_path[0]) @ outward - half_depth
        across = np.abs((xy - exit_path[0]) @ side)
        hidden |= off_floor & (past >= OUT_OF_SIGHT_M) & (across <= 0.5 * width + OUT_OF_SIGHT_M)
    return hidden


def _clear_where_possible(spots: np.ndarray, taken: tuple) -> np.ndarray:
    """Return those of ``spots`` (n, 2) at least ``START_APART_M`` from every ``taken`` point, or all
    of them when none is."""
    clear = _clear_of(spots, taken)
    return spots[clear] if clear.any() else spots


def _clear_of(points: np.ndarray, taken: tuple) -> np.ndarray:
    """Return which ``points`` (n, 2) lie at least ``START_APART_M`` from every ``taken`` (2,) point, (n,) bool."""
    return _gaps_to(points, taken) >= START_APART_M


def _gaps_to(points: np.ndarray, taken: tuple) -> np.ndarray:
    """Return each of ``points``' (n, 2) distance to the nearest ``taken`` (2,) point, (n,) metres (inf with none)."""
    if not len(taken):
        return np.full(len(points), np.inf)
    return np.linalg.norm(points[:, None, :] - np.asarray(taken, dtype=np.float64)[None, :, :2], axis=2).min(axis=1)


@register("start")
def start_pose(task: Task, start: State, scene, body, rng) -> Motion:
    """Return the opening clip of a ``start`` order: standing where ``start`` is, or seated/lying on the target.

    The character is already in place (:func:`opening_state`): standing holds
    ``START_HOLD_S`` (and ``QUEUE_LAG_S`` per place behind others queued outside a door:
    :func:`queue_place`); ``sit``/``lie`` begins on the seat (the sit-down is not played).
    """
    pose = task.order.pose or "stand"
    if pose == "stand":
        hold_s = START_HOLD_S + QUEUE_LAG_S * queue_place(scene, task.target, start.xy)
        return _clip(task, "start", linger(body, start, int(round(hold_s * task.fps)), task.fps, rng))
    if task.target is None:
        raise MotionError(f"a start order in pose {pose!r} needs a target object", where=task.where)
    clips = seat_motion(body, scene, task.target, pose, start, task.fps, rng, task.where, seated_start=True)
    return _clip(task, "start", concatenate([clip for _, clip in clips]))


@register("idle")
def idle_order(task: Task, start: State, scene, body, rng) -> Motion:
    """Return idling in place: ``STAY_S`` for a ``stay``, ``UNPLAYED_S`` for an order the library cannot play."""
    seconds = STAY_S if task.order.kind == "stay" else UNPLAYED_S
    return _clip(task, "idle", linger(body, start, int(round(seconds * task.fps)), task.fps, rng))


@register("leave")
def leave(task: Task, start: State, scene, body, rng) -> Motion:
    """Return walking out: to the free spot in front of the target (the door), then through it and out.

    A thin target (a door or doorway: ``DOORWAY_DEPTH_M`` at most through its thin side) is
    walked through, straight across its middle, to ``LEAVE_BEYOND_M`` past its far face, outside
    the room (:func:`doorway_exit`); any other target ends at its spot, facing it. The module
    hides the character from the end of this clip (``visibility``).
    """
    if task.target is None:
        raise MotionError("a leave order needs a door or entrance to leave by and the scene has none; label one "
                          "'door' (`--labels NAME=door`) or let the character walk to a place instead", where=task.where)
    if start.seated is not None:
        raise MotionError(f"the character is still {start.seated.kind}-ing on {start.seated.prim_path}; "
                          "add a stand order first", where=task.where)
    path, goal, exit_path = leave_route(task, start, scene)
    if exit_path is None:
        centre = np.asarray(task.target.bounds)[:, :2].mean(axis=0)
        motion = walk(body, start, path, task.fps, rng, final_yaw=float(yaw_of(centre - goal)), pace=task.order.pace)
        return _clip(task, "leave", set_off_clear(task, start, body, motion, rng))
    motion = walk(body, start, np.vstack([path, exit_path]), task.fps, rng, pace=task.order.pace)
    return _clip(task, "leave", set_off_clear(task, start, body, walked_out(motion, exit_path), rng))


def leave_route(task: Task, start: State, scene) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Return a leave's way out from ``start``: the path (k, 2) to the free spot in front of the target
    (the door), that spot (2,), and the walk through it (:func:`doorway_exit`, None when the target is
    not a door)."""
    spots = near_spots(scene, task.target, start.xy)
    if not len(spots):
        raise MotionError(f"no free floor within {NEAR_GAP_M[1]} m of {task.target.prim_path} to leave by",
                          where=task.where)
    goal = spots[np.argmin(box_gap(spots, task.target.bounds))]
    return grid_path(scene, start.xy, goal, task.where, task.others_xy), goal, doorway_exit(scene, task.target)


def walked_out(motion: Motion, exit_path: np.ndarray) -> Motion:
    """Return a walk out through a doorway (``exit_path``, :func:`doorway_exit`) ended once the body is out of
    sight past it, still walking (nothing plays after a leave; the end state keeps the feet where the walk
    would have stopped)."""
    outward = (exit_path[1] - exit_path[0]) / np.linalg.norm(exit_path[1] - exit_path[0])
    past = (motion.root_translation[:, :2] - exit_path[0]) @ outward
    out = np.flatnonzero(past >= float(np.linalg.norm(exit_path[1] - exit_path[0])) - LEAVE_BEYOND_M + OUT_OF_SIGHT_M)
    if not len(out):
        return motion
    last = int(out[0])
    end = State(motion.joint_rotations[last], motion.root_translation[last], facing_of(yaw_of(outward)),
                motion.end_state.feet)
    return Motion(motion.fps, motion.root_translation[:last + 1], motion.joint_rotations[:last + 1], end_state=end,
                  checks=[{**check, "frame": last, "xy": motion.root_translation[last, :2].copy()}
                          for check in motion.checks])


def doorway_exit(scene, door) -> np.ndarray | None:
    """Return the way through a door and out, (2, 2) metres: its middle, then ``LEAVE_BEYOND_M`` past its far face.

    A door with the scene's ``doorway`` (``pipeline.scene.doors.Doorway``) is walked through only
    when open (its ``centre``, out against ``inward``); None for a closed one (the leave ends at
    its front). A target without one is a doorway when its box is at most ``DOORWAY_DEPTH_M``
    across its thin horizontal side, walked through away from the middle of the floor; None
    otherwise.
    """
    doorway = getattr(door, "doorway", None)
    if doorway is not None:
        if not doorway.open:
            return None
        return np.stack([doorway.centre, doorway.centre - doorway.inward * (0.5 * doorway.depth_m + LEAVE_BEYOND_M)])
    low, high = np.asarray(door.bounds, dtype=np.float64)[:, :2]
    size = high - low
    thin = int(np.argmin(size))
    if size[thin] > DOORWAY_DEPTH_M:
        return None
    centre = 0.5 * (low + high)
    outward = np.zeros(2)
    outward[thin] = 1.0 if centre[thin] >= floor_middle(scene)[thin] else -1.0
    return np.stack([centre, centre + (0.5 * size[thin] + LEAVE_BEYOND_M) * outward])


def approach_partner(scene, state_a: State, state_b: State, rng, where, bodies) -> np.ndarray:
    """Return where B walks before an interaction, (2,) metres: upstream's 1.0-1.2 m in front of A.

    Upstream draws up to ``INTERACT_TRIES`` points 1.0-1.2 m from A within ±90° of A's facing
    and keeps the first free one. When none is free (A faces a wall or a door), the goal is the
    free point on rings around A (``APPROACH_RINGS_M``, every 10°) nearest to A's facing that
    B can walk to; the old fallback, the walkable point nearest to 1.1 m in front of A, could
    lie right beside A, and both would then wait there inside each other. Free is
    :func:`approach_free`: walkable, B's standing body clear of A's and of the scene.
    When B's way to A comes in from behind A (:func:`arrival_direction` outside A's front
    half-plane), "in front" is that way instead: A turns round to face B (:func:`interaction`),
    and B does not walk through A to get round it (stage probe s91: Hugo walked through Mara,
    pelvises 0.10 m apart, to hug her from the front). A draw or ring point whose floor way from B
    passes A by less than ``PASS_CLEAR_M`` (:func:`passes_clear`) is not taken (at the fan's edge
    the way can run beside A); when every ring point's way does, the first B can walk to.

    Parameters
    ----------
    state_a, state_b : State
        A's and B's last frames.
    bodies : (BodyModel, BodyModel)
        A's and B's bodies.
    """
    forward = np.asarray(state_a.facing, dtype=np.float64)
    comes_from = arrival_direction(scene, state_a, state_b)
    if forward @ comes_from < 0.0:
        forward = comes_from
    free = approach_free(scene, bodies, state_a)
    for _ in range(INTERACT_TRIES):
        radius = rng.uniform(*INTERACT_DISTANCE_M)
        angle = rng.uniform(-INTERACT_HALF_ANGLE, INTERACT_HALF_ANGLE)
        c, s = np.cos(angle), np.sin(angle)
        point = state_a.xy + radius * np.array([c * forward[0] - s * forward[1], s * forward[0] + c * forward[1]])
        if free(point[None])[0] and passes_clear(scene, state_b.xy, point, state_a.xy):
            return point
    turn = np.radians(np.arange(-180, 180, 10))
    heading = np.arctan2(forward[1], forward[0])
    reachable = None
    for radii in APPROACH_RINGS_M:
        radius, angle = (a.ravel() for a in np.meshgrid(np.asarray(radii), turn, indexing="ij"))
        points = state_a.xy + radius[:, None] * np.column_stack([np.cos(heading + angle), np.sin(heading + angle)])
        ok = free(points)
        # Nearest to A's facing first, then nearest to the middle of the upstream distances.
        cost = np.abs(angle) + np.abs(radius - np.mean(INTERACT_DISTANCE_M))
        for index in np.flatnonzero(ok)[np.argsort(cost[ok], kind="stable")][:APPROACH_PATH_TRIES]:
            clear = passes_clear(scene, state_b.xy, points[index], state_a.xy)
            if clear:
                return points[index]
            if clear is not None and reachable is None:
                reachable = points[index]
    if reachable is not None:  # every way passes by A: the first B can walk to
        return reachable
    return scene.walkable.nearest_walkable((state_a.xy + 1.1 * forward)[None])[0]


def passes_clear(scene, start_xy, goal_xy, person_xy) -> bool | None:
    """Return whether the floor way (:func:`floor_path`) from ``start_xy`` to ``goal_xy`` keeps
    ``PASS_CLEAR_M`` from a person standing at ``person_xy`` (each (2,) metres), or, starting nearer,
    comes no nearer than it starts; None when the floor has no way there."""
    person = np.asarray(person_xy, dtype=np.float64)
    try:
        path = floor_path(scene, start_xy, goal_xy)
    except SceneError:
        return None
    gaps = np.linalg.norm(_sampled(path, ARRIVAL_STEP_M) - person, axis=1)
    return bool(gaps.min() >= min(PASS_CLEAR_M, gaps[0] - 1e-6))


def arrival_direction(scene, state_a: State, state_b: State) -> np.ndarray:
    """Return the unit direction (2,) from A to where B's way over the floor to A (:func:`floor_path`)
    is last ``ARRIVAL_M`` from A: the side B comes in from (round a bed, through a doorway). Straight
    towards B when there is no such way or B is nearer than that."""
    a, b = (np.asarray(state.xy, dtype=np.float64) for state in (state_a, state_b))
    try:
        path = floor_path(scene, b, a)
    except SceneError:
        path = np.stack([b, a])
    points = np.vstack([b[None], _sampled(path, ARRIVAL_STEP_M)])
    far = np.flatnonzero(np.linalg.norm(points - a, axis=1) >= ARRIVAL_M)
    direction = (points[far[-1]] if len(far) else b) - a
    return direction / max(float(np.linalg.norm(direction)), 1e-9)


def approach_free(scene, bodies, state_a: State):
    """Return ``free(points (n, 2)) -> (n,) bool``: may B stand at each point, facing A, before an interaction?

    The point must be walkable; B's standing collision proxy must keep ``APPROACH_CLEARANCE_M``
    from A's proxy at A's last frame (horizontally, B taken as a disc as wide as its proxy);
    and B's standing markers and proxy above the ankles must be outside the scene by
    ``APPROACH_SCENE_CLEARANCE_M`` (an arm beside a wall is the usual miss).
    """
    body_a, body_b = bodies
    world = forward_kinematics(body_a, np.asarray(state_a.rotations)[None], np.asarray(state_a.root)[None])
    proxy_a = skin(body_a, world, "proxy")[0, :, :2].astype(np.float64)
    standing = standing_state(body_b, np.zeros(2), 0.0)
    world_b = forward_kinematics(body_b, np.asarray(standing.rotations)[None], np.asarray(standing.root)[None])
    body_points = np.concatenate([skin(body_b, world_b, "markers")[0], skin(body_b, world_b, "proxy")[0]]).astype(np.float64)
    body_points = body_points[body_points[:, 2] > APPROACH_ANKLE_M]
    radius_b = float(np.linalg.norm(body_points[:, :2], axis=1).max())

    def free(points):
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        ok = scene.walkable.is_walkable(points)
        ok &= np.linalg.norm(points[:, None] - proxy_a[None], axis=-1).min(axis=1) - radius_b >= APPROACH_CLEARANCE_M
        if ok.any():
            # B at yaw 0 faces -Y; turned by the yaw that faces A.
            yaw = yaw_of(state_a.xy - points[ok])
            c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
            x, y = body_points[None, :, 0], body_points[None, :, 1]
            placed = np.stack([c * x - s * y + points[ok, :1], s * x + c * y + points[ok, 1:],
                               np.broadcast_to(body_points[None, :, 2], c.shape[:1] + body_points.shape[:1])], -1)
            clear = scene.sdf.query(placed.reshape(-1, 3)).reshape(placed.shape[:2]).min(axis=1)
            ok[ok] = clear >= APPROACH_SCENE_CLEARANCE_M
        return ok
    return free


def held_rise(body, state: State, fps: float) -> Motion:
    """Return getting up from a held kneel or crouch: its way down (``state.seated``) played backwards.

    Raises
    ------
    MotionError
        When ``state`` holds no such pose.
    """
    seated = state.seated
    if seated is None or seated.kind not in HELD_POSES:
        raise MotionError(f"nothing to get up from: the character is not in a held pose ({', '.join(HELD_POSES)})")
    rotations = np.asarray(seated.down_rotations, dtype=np.float32)[::-1]
    root = np.asarray(seated.down_translation, dtype=np.float32)[::-1]
    end = State(rotations[-1], root[-1], np.asarray(seated.facing), np.asarray(seated.feet), None)
    return Motion(fps, root, rotations, end_state=end)


def needs_to_rise(task: Task, state: State) -> bool:
    """Return whether ``task`` must get up from a held kneel or crouch first (:data:`HELD_POSES`).

    Idles keep the pose (a stay, an unplayed order: "kneels down and proposes"), and so do an
    act that plays seated (upper body only), the ``stand`` order (which gets up itself) and the
    one helped up in an interaction that lets its receiver start down (``from_down``: help_up),
    and either partner of one played down (``seated_ok``: talking while kneeling).
    """
    from pipeline.motion.act import ACTIONS

    from pipeline.motion.interaction_library import BY_NAME

    if state.seated is None or state.seated.kind not in HELD_POSES:
        return False
    kind, action = task.order.kind, task.order.action
    if kind in ("stay", "stand"):
        return False
    if kind == "act":
        return not (action in ACTIONS and ACTIONS[action].seated)
    if kind == "interact" and action in BY_NAME and BY_NAME[action].from_down:
        return task.order.role == "actor"
    return not (kind == "interact" and action in BY_NAME and BY_NAME[action].seated_ok)


@register("seat")
def seat(task: Task, start: State, scene, body, rng) -> Motion:
    """Return sitting or lying down on the target (approach included), sitting up on the bed one lies on,
    or standing up (from a kneel too)."""
    if task.order.kind == "stand":
        if start.seated is not None and start.seated.kind in HELD_POSES:
            return _clip(task, "seat", held_rise(body, start, task.fps))
        if start.seated is None:
            # Already standing: a documented no-op hold of half a second.
            frames = int(round(0.5 * task.fps))
            motion = Motion(task.fps, np.repeat(start.root[None], frames, axis=0),
                            np.repeat(start.rotations[None], frames, axis=0), end_state=start)
            return _clip(task, "seat", motion)
        return _clip(task, "seat", stand_up(body, scene, start, task.fps, rng, task.where))
    if task.target is None:
        raise MotionError(f"a {task.order.kind} order needs a target object", where=task.where)
    if (task.order.kind == "sit" and start.seated is not None and start.seated.kind == "lie"
            and start.seated.prim_path == task.target.prim_path):
        return _clip(task, "seat", sit_up(body, scene, start, task.fps, rng))  # "sits up" where she lies
    if start.seated is not None:
        raise MotionError(f"the character is still {start.seated.kind}-ing on {start.seated.prim_path}; "
                          "add a stand order first", where=task.where)
    clips = seat_motion(body, scene, task.target, task.order.kind, start, task.fps, rng, task.where,
                        walk_path=lambda a, b: grid_path(scene, a, b, task.where),
                        seated_start=task.first and start.seated is None, plan=start.ready)
    for name, clip in clips:
        clip.segments = [Segment(task.index, name, 0, clip.frames)]
    return concatenate([clip for _, clip in clips])


def check_start(scene, xy, where) -> None:
    """Raise MotionError if ``xy`` (2,) is inside furniture or off the walkable floor."""
    inside = scene.sdf.query(np.array([[xy[0], xy[1], z] for z in (0.3, 0.6, 1.0)]))
    if np.any(inside < INSIDE_TOLERANCE_M):
        raise MotionError(f"the start position ({xy[0]:.2f}, {xy[1]:.2f}) is inside furniture; "
                          "start the character on open floor", where=where)
    snapped = scene.walkable.nearest_walkable(np.asarray(xy, dtype=np.float64)[None])[0]
    if np.linalg.norm(snapped - xy) > 0.3:
        raise MotionError(f"the start position ({xy[0]:.2f}, {xy[1]:.2f}) is {np.linalg.norm(snapped - xy):.2f} m "
                          "from walkable floor; start the character on open floor", where=where)


def standing_state(body, xy, yaw) -> State:
    """Return a character standing still at ``xy`` (2,) facing body ``yaw`` (radians)."""
    rig = rig_for(body)
    feet = np.stack([foot_target(side, np.asarray(xy, dtype=np.float64), yaw, 0.0) for side in SIDES])
    motion = walk(body, State(rig.standing.astype(np.float32),
                              np.array([xy[0], xy[1], rig.hips_height - 0.012], dtype=np.float32),
                              facing_of(yaw), feet), np.asarray(xy)[None], 30.0, np.random.default_rng(0))
    return State(motion.joint_rotations[-1], motion.root_translation[-1], facing_of(yaw), feet)


def initial_state(body, scene, rng, character, start=None) -> State:
    """Return where a character begins: ``start`` = (xy, yaw) if given, else a random walkable point."""
    where = f"{character} start"
    if start is None:
        xy = sample_route_point(scene.walkable, rng, None, room_bounds(scene))
        yaw = float(rng.uniform(-np.pi, np.pi))
    else:
        xy, yaw = np.asarray(start[0], dtype=np.float64), float(start[1])
    check_start(scene, xy, where)
    return standing_state(body, xy, yaw)


def chain(tasks: list[Task], body, scene, rng_factory, fps: float, start: State) -> tuple[Motion, list]:
    """Return one character's whole timeline, each order conditioned on the previous clip's last frame.

    Parameters
    ----------
    tasks : list of Task
        The character's orders, in order.
    body : BodyModel
    scene : SceneGrid
    rng_factory : callable
        ``rng_factory(character, order_index) -> numpy.random.Generator``.
    fps : float
    start : State
        The first frame's condition.

    Returns
    -------
    motion : Motion
        All clips joined; ``segments`` say which order and generator made which frames.
    order_frames : list of (int, int)
        ``[start, end)`` frame range of each order.
    """
    clips, order_frames, state, frame = [], [], start, 0
    for task in tasks:
        if task.order.kind == "interact":
            raise MotionError("interaction orders are generated jointly for both partners: use "
                              "pipeline.motion.module.animate_cast", where=task.where)
        generator = get_generator(GENERATOR_FOR_KIND[task.order.kind])
        clip = generator(task, state, scene, body, rng_factory(task.character, task.index))
        if clip.end_state is None or clip.frames == 0:
            raise MotionError("the generator returned no frames or no end state", where=task.where)
        clips.append(clip)
        order_frames.append((frame, frame + clip.frames))
        frame += clip.frames
        state = clip.end_state
    if not clips:
        raise MotionError("the character has no orders", where=start and "chain")
    return concatenate(clips), order_frames


def linger(body, state: State, frames: int, fps: float, rng) -> Motion | None:
    """Return ``frames`` frames of waiting where the character is, or None for 0: standing, weight
    shifts, breathing and glances (``idle.standing_idle``); seated or lying, breathing and glances."""
    from pipeline.motion.seat import idle

    if frames <= 0:
        return None
    if state.seated is None and state.feet is not None:
        rotations, root = standing_idle(rig_for(body), state, frames, fps, rng)
    else:
        rotations, root = idle(rig_for(body), state.rotations, state.root, frames / fps, fps, rng)
    return Motion(fps, root[:frames], rotations[:frames], end_state=state)


def step_to(body, scene, state: State, xy, yaw, fps, rng, where, speed_mps: float | None = STEP_SPEED_MPS,
            keep_facing: bool = False) -> Motion:
    """Return the walk (a few steps, or across the floor) from ``state`` to stand at ``xy`` (2,) facing body ``yaw``.

    ``speed_mps`` None: the walk's own cruising speed (``locomotion.walk``). ``keep_facing``: a move
    whose floor path is at most ``SIDE_STEP_M`` long, ending within ``SIDE_STEP_TURN_RAD`` of the
    facing and not backwards, is side-stepped at ``SIDE_STEP_MPS`` keeping the facing
    (``locomotion.walk(sideways=True)``: a step aside, not a turn, a walk and a turn back).
    """
    try:
        path = floor_path(scene, state.xy, xy)
    except SceneError:
        path = np.asarray(xy, dtype=np.float64)[None]
    path = np.vstack([path, xy])
    move = np.asarray(xy, dtype=np.float64) - state.xy
    facing = float(yaw_of(state.facing))
    if (keep_facing and arc_length(path)[-1] <= SIDE_STEP_M
            and abs(float(wrap(yaw - facing))) <= SIDE_STEP_TURN_RAD
            and abs(float(wrap(yaw_of(move) - facing))) <= SIDE_STEP_TURN_RAD + np.pi / 2):
        return walk(body, state, path, fps, rng, final_yaw=float(yaw), speed_mps=SIDE_STEP_MPS, sideways=True)
    return walk(body, state, path, fps, rng, final_yaw=float(yaw), speed_mps=speed_mps)


def _joined(parts, task, generator) -> Motion:
    motion = concatenate([p for p in parts if p is not None])
    motion.segments = [Segment(task.index, generator, 0, motion.frames)]
    return motion


def blend_in(state: State, rotations: np.ndarray, root: np.ndarray, frames: int) -> None:
    """Blend the first ``frames`` of a clip's rotations (T, J, 4) and root (T, 3) in from ``state``, in place."""
    blend = smoothstep(np.arange(1, frames + 1) / frames)
    rotations[:frames] = slerp(np.broadcast_to(state.rotations, (frames,) + rotations.shape[1:]), rotations[:frames],
                               np.broadcast_to(blend[:, None], (frames, rotations.shape[1])))
    root[:frames] = state.root + blend[:, None] * (root[:frames] - state.root)


def one_way(tasks, spec) -> bool:
    """Return whether the pair's interaction is done by one partner to the other (A, the actor, to B).

    The orders' roles say so (``actor``/``receiver``: one way; ``mutual``: both); orders
    without roles (hand-written brackets) go by the library's ``mutual`` flag.
    """
    roles = {task.order.role for task in tasks} - {None}
    if roles & {"actor", "receiver"}:
        return True
    return not roles and not spec.mutual


def meeting_point(scene, xy_a, xy_b, where, lead_s: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Return where two partners meet, (2,) metres, and the unit direction (2,) from A's side to B's.

    The point lies on the walk between them (:func:`grid_path`), near its aim: halfway when
    both set off together; when A is ready ``lead_s`` seconds before B (negative: B before
    A), the earlier one covers that head start at ``MEET_WALK_MPS`` first, and the later one
    still walks at least ``MEET_LATE_SHARE`` of the way (from outside the room: of the way from the
    doorway's front, :func:`floor_path`). Of the places within ``MEET_SPAN``
    of the path's length either side of the aim (narrower the nearer the aim is to an end),
    the one with at least ``MEET_CLEARANCE_M`` of free floor nearest the aim, else the
    clearest one. The direction is the path's there, so both arrive along their own way in.

    Parameters
    ----------
    scene : SceneGrid
    xy_a, xy_b : (2,) float
        Where A and B stand when they set off, metres.
    where : str
        Names the order in a no-path error.
    lead_s : float
        How long before B A is ready to set off, seconds.
    """
    # One entering from outside meets on the floor's share of the way: the walk through the doorway
    # comes before it (out of sight, then in the doorway).
    ends = [np.asarray(xy, dtype=np.float64) for xy in (xy_a, xy_b)]
    ends = [xy if way is None else way[-1] for xy, way in zip(ends, (_way_through(scene, xy) for xy in ends))]
    path = grid_path(scene, ends[0], ends[1], where)
    arc = arc_length(path)
    total = float(arc[-1])
    if total < 1e-6:
        return ends[0].copy(), facing_of(0.0)
    uneven = float(np.clip(MEET_WALK_MPS * lead_s / (2 * total), MEET_LATE_SHARE - 0.5, 0.5 - MEET_LATE_SHARE))
    aim = (0.5 + uneven) * total
    along = np.linspace(0.0, total, max(2, int(np.ceil(total / scene.walkable.cell)) + 1))
    points = point_at(path, arc, along)
    grid = scene.walkable
    index = np.clip(grid.world_to_cell(points), 0, np.array(grid.walkable.shape) - 1)
    clearance = grid.clearance()[index[:, 0], index[:, 1]]
    off_aim = np.abs(along - aim)
    half_width = 2 * MEET_SPAN * min(aim, total - aim)
    span = off_aim <= max(half_width, off_aim.min())  # a short path may have no sample in the span
    roomy = span & (clearance >= MEET_CLEARANCE_M)
    pick = (int(np.flatnonzero(roomy)[np.argmin(off_aim[roomy])]) if roomy.any()
            else int(np.flatnonzero(span)[np.argmax(clearance[span])]))
    ahead = points[min(pick + 3, len(points) - 1)] - points[max(pick - 3, 0)]
    direction = ahead / max(float(np.linalg.norm(ahead)), 1e-9)
    return points[pick], direction


def stays_put(tasks, one_way_pair: bool) -> int | None:
    """Return which partner (0: A, 1: B) keeps its place while the other comes to it, or None (both meet).

    One way: B, the receiver. Mutual: the one that keeps its place (``Task.keeps_place``) when the
    other does not too.
    """
    if one_way_pair:
        return 1
    held = [k for k, task in enumerate(tasks) if task.keeps_place]
    return held[0] if len(held) == 1 else None


def pair_anchors(scene, states, bodies, distance_m, stays: int | None, rng, where, lead_s: float = 0.0) -> np.ndarray:
    """Return where A and B stand for the interaction before placement, (2, 2) metres.

    ``stays`` (:func:`stays_put`): that partner stays where it is and the other comes to it, from the
    free point in front of it that :func:`approach_partner` picks. None: both meet on the way
    between them (:func:`meeting_point`, A ready ``lead_s`` seconds before B), ``distance_m`` apart.
    """
    if stays is not None:
        comes = 1 - stays
        goal = approach_partner(scene, states[stays], states[comes], rng, where, (bodies[stays], bodies[comes]))
        toward = goal - states[stays].xy
        toward = toward / max(float(np.linalg.norm(toward)), 1e-9)
        anchors = np.empty((2, 2))
        anchors[stays], anchors[comes] = states[stays].xy, states[stays].xy + distance_m * toward
        return anchors
    middle, direction = meeting_point(scene, states[0].xy, states[1].xy, where, lead_s)
    return np.stack([middle - 0.5 * distance_m * direction, middle + 0.5 * distance_m * direction])


@register_pair("interaction")
def interaction(tasks, states, frames, scene, bodies, rng, aware: bool = True):
    """Return both partners' clips of one shared ``interact`` order.

    A (the first task) is the actor (the module puts the order with role ``actor`` first).
    A one-way interaction (:func:`one_way`): A walks up to B, who stays and turns to face A; so
    does a mutual one where the plot holds one of them where it is (:func:`stays_put`). Another
    mutual one: both walk towards a meeting point between them on free floor, halfway, or
    farther along for the one ready earlier, who sets off sooner (:func:`meeting_point`). The
    library interaction the orders' ``action`` names (else the one nearest to the text) is
    choreographed for the pair, placed and refined against the scene (``aware``) around
    those spots, and both walk (or step) into their places. Whoever would arrive early
    lingers where it is before setting off, so both arrive together and both interaction
    clips start on the same shot frame.

    Parameters
    ----------
    tasks : (Task, Task)
        A's and B's matching interact orders.
    states : (State, State)
        Their last frames.
    frames : (int, int)
        How many frames each timeline holds before this order.
    scene : SceneGrid
    bodies : (BodyModel, BodyModel)
    rng : numpy.random.Generator
    aware : bool
        Optimise placement and motion against the scene (False: the scene-unaware baseline).

    Returns
    -------
    (list of Motion, list of Motion)
        Per partner, a ``locomotion`` clip (lingering, then the walk or steps into place) and
        an ``interaction`` clip; the interaction clip's check records the matched interaction,
        its similarity and the worst contact error.
    """
    from pipeline.motion.interaction import BLEND_FRAMES, choreograph, contact_errors, enforce_contacts, palm_angles
    from pipeline.motion.interaction_library import match_interaction, named_interaction
    from pipeline.motion.placement import place, placed, placed_feet

    task_a, task_b = tasks
    fps = task_a.fps
    action = task_a.order.action or task_b.order.action
    text = task_a.order.text or task_b.order.text or ""
    match = (named_interaction(action, text, where=task_a.where) if action
             else match_interaction(text, where=task_a.where))
    if match.spec.from_down and states[0].seated is None and states[1].seated is not None:
        return helped_up(tasks, states, frames, scene, bodies, rng, match)
    from pipeline.motion.seated_pair import plays_seated, seated_interaction, seen_from_afar

    if plays_seated(match.spec, states) or seen_from_afar(scene, match.spec, states):
        return seated_interaction(tasks, states, frames, scene, bodies, rng, match)
    if match.spec.seated_beside and all(state.seated is not None and state.seated.kind == "sit" for state in states):
        return _risen_first(tasks, states, frames, scene, bodies, rng, aware, match.spec)
    for task, state in zip(tasks, states):
        if state.seated is not None:
            raise MotionError(f"the character is still {state.seated.kind}-ing on {state.seated.prim_path or 'the floor'}; "
                              "add a stand order before the interaction", where=task.where)
    choreo = choreograph(match.spec, bodies, match.tempo, match.intensity, fps, rng, one_way=one_way(tasks, match.spec))
    stays = stays_put(tasks, one_way(tasks, match.spec))
    anchors = pair_anchors(scene, states, bodies, float(np.linalg.norm(choreo.xy[1] - choreo.xy[0])),
                           stays, rng, task_a.where, (frames[1] - frames[0]) / fps)
    placement = place(bodies, choreo, scene, anchors[0], anchors[1], aware=aware)
    rotations, roots, xy, yaw = placed(placement, bodies)
    # Who stays (a one-way receiver, one the plot holds) only steps round to face the partner; walkers
    # walk at their own pace.
    speeds = tuple(STEP_SPEED_MPS if k == stays else None for k in range(2))
    steps = [step_to(bodies[k], scene, states[k], xy[k], yaw[k], fps, rng, tasks[k].where, speed_mps=speeds[k])
             for k in range(2)]
    arrive = max(frames[k] + steps[k].frames for k in range(2))
    lead_in = [[linger(bodies[k], states[k], arrive - frames[k] - steps[k].frames, fps, rng), steps[k]]
               for k in range(2)]
    clips = ([], [])
    for k in range(2):
        rig, last = rig_for(bodies[k]), steps[k].end_state
        blend_in(last, rotations[k], roots[k], BLEND_FRAMES)
        feet = (rig.planted_feet(last.feet, choreo.frames) if choreo.foot_paths[k] is None
                else placed_feet(placement, bodies, k))
        # Clavicles up with raised arms before the contacts are placed: they move the partner's targets.
        rotations[k] = shoulder_girdle(bodies[k], rig.solve_legs(rotations[k], roots[k], feet), roots[k])
    rotations = enforce_contacts(bodies, rotations, roots, choreo.contacts)
    errors = contact_errors(bodies, rotations, roots, choreo.contacts)
    angles = palm_angles(bodies, rotations, roots, choreo.contacts)
    for k in range(2):
        end = State(rotations[k][-1].astype(np.float32), roots[k][-1].astype(np.float32), facing_of(yaw[k]),
                    steps[k].end_state.feet)
        check = {"kind": "interaction", "frame": choreo.key_frame, "order_index": tasks[k].index,
                 "interaction": match.spec.name, "similarity": round(match.similarity, 4),
                 "partner": tasks[1 - k].character, "role": "AB"[k], "scene_aware": aware,
                 "contact_error_m": round(max(errors), 4) if errors else 0.0,
                 "palm_angle_deg": round(max(angles), 1) if angles else 0.0}
        clips[k].append(_joined(lead_in[k], tasks[k], "locomotion"))
        clips[k].append(Motion(fps, roots[k], rotations[k], [Segment(tasks[k].index, "interaction", 0, choreo.frames)],
                               end_state=end, checks=[check]))
    return clips


def _risen_first(tasks, states, frames, scene, bodies, rng, aware, spec):
    """Return the clips of a side-by-side seated interaction (``spec.seated_beside``) whose two sitters sit out
    of each other's reach (a long sofa, two seats: ``pipeline.motion.seated_beside.sits_beside`` fails):
    the actor gets up (``seat.stand_up``), and the other too unless it takes it seated
    (``spec.seated_receiver``: a kiss); then :func:`interaction` plays it from there. Arguments and
    return as :func:`interaction`."""
    rises = [stand_up(bodies[k], scene, states[k], tasks[k].fps, rng, tasks[k].where)
             if k == 0 or not spec.seated_receiver else None for k in range(2)]
    risen = tuple(states[k] if rise is None else rise.end_state for k, rise in enumerate(rises))
    after = tuple(frames[k] + (0 if rise is None else rise.frames) for k, rise in enumerate(rises))
    clips = interaction(tasks, risen, after, scene, bodies, rng, aware)
    return tuple(([] if rise is None else [_clip(tasks[k], "seat", rise)]) + list(clips[k])
                 for k, rise in enumerate(rises))


#: Helping someone up: the helper stands this far (pelvis to pelvis) in front of where the other rises, metres,
#: turned up to this much either way when that spot is not free (radians).
HELP_DISTANCE_M = (0.55, 0.62, 0.5, 0.7)
HELP_TURNS = np.radians([0, 25, -25, 50, -50])


def helped_up(tasks, states, frames, scene, bodies, rng, match):
    """Return both partners' clips of A helping B up from sitting, lying, kneeling or crouching.

    B gets up the way it went down (``seat.stand_up``, or :func:`held_rise` from a kneel or
    crouch); A walks to the free spot in front of where B will stand, bends, takes B's hand
    and pulls as B rises (:func:`pipeline.motion.interaction.help_up_from_seat`). B waits
    where it is until A arrives. Arguments and return as :func:`interaction`.
    """
    from pipeline.motion.interaction import (BLEND_FRAMES, contact_errors, enforce_contacts, help_up_from_seat,
                                             palm_angles)

    fps, down = tasks[0].fps, states[1]
    rise = (held_rise(bodies[1], down, fps) if down.seated.kind in HELD_POSES
            else stand_up(bodies[1], scene, down, fps, rng, tasks[1].where))
    risen = rise.end_state
    facing = np.asarray(risen.facing, dtype=np.float64)
    free = approach_free(scene, (bodies[1], bodies[0]), risen)
    heading = float(np.arctan2(facing[1], facing[0]))
    spots = np.array([risen.xy + d * np.array([np.cos(heading + turn), np.sin(heading + turn)])
                      for turn in HELP_TURNS for d in HELP_DISTANCE_M])
    ok = free(spots)
    a_xy = spots[int(np.argmax(ok))] if ok.any() else scene.walkable.nearest_walkable(spots[:1])[0]
    a_yaw = float(yaw_of(risen.xy - a_xy))
    steps = step_to(bodies[0], scene, states[0], a_xy, a_yaw, fps, rng, tasks[0].where, speed_mps=None)
    rotations, roots, contacts, key = help_up_from_seat(match.spec, bodies, a_xy, a_yaw, rise,
                                                        float(yaw_of(facing)), fps, rng)
    arrive = max(frames[0] + steps.frames, frames[1])
    lead_in = [[linger(bodies[0], states[0], arrive - frames[0] - steps.frames, fps, rng), steps],
               [linger(bodies[1], down, arrive - frames[1], fps, rng)]]
    rig, last = rig_for(bodies[0]), steps.end_state
    blend_in(last, rotations[0], roots[0], BLEND_FRAMES)
    rotations[0] = rig.solve_legs(rotations[0], roots[0], rig.planted_feet(last.feet, len(roots[0])))
    rotations = [shoulder_girdle(body, r, t) for body, r, t in zip(bodies, rotations, roots)]
    rotations = enforce_contacts(bodies, rotations, roots, contacts)
    errors = contact_errors(bodies, rotations, roots, contacts)
    angles = palm_angles(bodies, rotations, roots, contacts)
    ends = (State(rotations[0][-1].astype(np.float32), roots[0][-1].astype(np.float32), facing_of(a_yaw), last.feet),
            State(rotations[1][-1].astype(np.float32), roots[1][-1].astype(np.float32), facing, risen.feet))
    clips = ([], [])
    for k in range(2):
        check = {"kind": "interaction", "frame": key, "order_index": tasks[k].index,
                 "interaction": match.spec.name, "similarity": round(match.similarity, 4),
                 "partner": tasks[1 - k].character, "role": "AB"[k], "scene_aware": True,
                 "contact_error_m": round(max(errors), 4) if errors else 0.0,
                 "palm_angle_deg": round(max(angles), 1) if angles else 0.0}
        parts = [part for part in lead_in[k] if part is not None]
        if parts:
            clips[k].append(_joined(parts, tasks[k], "locomotion"))
        clips[k].append(Motion(fps, roots[k], rotations[k], [Segment(tasks[k].index, "interaction", 0, len(roots[k]))],
                               end_state=ends[k], checks=[check]))
    return clips
