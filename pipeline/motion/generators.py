"""The generator plugin interface and the per-character chain (DESIGN §4, §5).

A generator is ``generate(task, start_state, scene, body, rng) -> Motion``: it animates one
order from the previous clip's last frame and returns a clip whose ``segments`` name
itself (and any generator it called, e.g. ``seat`` walking to its approach point with
``locomotion``). Generators are registered by name; ``GENERATOR_FOR_KIND`` says which
one serves each order kind, so a learned generator replaces a reference one by
registering under the same name, without touching the graph.

Interaction orders belong to a later issue. Until then an ``interact`` order makes the
character walk to ``INTERACT_DISTANCE_M`` of the partner (where the partner is when
this character's chain reaches the order, or the partner's start when the partner is
animated later) and stand idle facing them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from pipeline.errors import MotionError, SceneError
from pipeline.motion.locomotion import foot_target, walk
from pipeline.motion.pose import SIDES, facing_of, rig_for, yaw_of
from pipeline.motion.seat import seat_motion, stand_up
from pipeline.motion.types import Motion, Segment, State, concatenate
from pipeline.scene.navmesh import find_path
from pipeline.scene.routes import sample_route_point

INTERACT_DISTANCE_M = 1.1
#: A route point farther than this from its target's box does not reach the target, metres.
TARGET_REACH_M = 1.5
#: A start point this far inside geometry (SDF at knee height) is inside furniture, metres.
INSIDE_TOLERANCE_M = 0.0

Generator = Callable[["Task", State, object, object, np.random.Generator], Motion]
_REGISTRY: dict[str, Generator] = {}
GENERATOR_FOR_KIND = {"walk": "locomotion", "interact": "locomotion", "sit": "seat", "lie": "seat", "stand": "seat"}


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
    partner_xy : (2,) float or None
        Where the interaction partner stands (``interact`` only).
    first : bool
        The character's first order (a first ``sit``/``lie`` starts seated).
    """

    order: object
    index: int
    character: str
    target: object
    fps: float
    partner_xy: np.ndarray | None = None
    first: bool = False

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


def room_bounds(scene) -> np.ndarray:
    """Return the walkable grid's box, (2, 3) metres (z from 0 to 2.5)."""
    grid = scene.walkable
    low = grid.origin - grid.cell / 2
    high = low + grid.cell * np.array(grid.walkable.shape)
    return np.array([[low[0], low[1], 0.0], [high[0], high[1], 2.5]])


def grid_path(scene, start_xy, goal_xy, where) -> np.ndarray:
    """Return waypoints (k, 2) on the walkable grid; MotionError naming the order if none."""
    try:
        return find_path(scene.walkable, start_xy, goal_xy)
    except SceneError as error:
        raise MotionError(str(error), where=where) from None


def _clip(task, generator, motion):
    motion.segments = [Segment(task.index, generator, 0, motion.frames)]
    return motion


@register("locomotion")
def locomotion(task: Task, start: State, scene, body, rng) -> Motion:
    """Return a walk to the order's route point (or to the interaction partner), ending still."""
    final_yaw = None
    if task.order.kind == "interact":
        if task.partner_xy is None:
            raise MotionError(f"partner {task.order.partner!r} is not in the cast", where=task.where)
        partner = np.asarray(task.partner_xy, dtype=np.float64)
        away = start.xy - partner
        away = away / max(np.linalg.norm(away), 1e-6)
        goal = scene.walkable.nearest_walkable((partner + INTERACT_DISTANCE_M * away)[None])[0]
        final_yaw = float(yaw_of(partner - goal))
    else:
        bounds = None if task.target is None else task.target.bounds
        name = None if task.target is None else task.target.prim_path
        try:
            goal = sample_route_point(scene.walkable, rng, bounds, room_bounds(scene), target_name=name)
        except SceneError as error:
            raise MotionError(f"no walkable point reaches the target: {error}", where=task.where) from None
        if bounds is not None:
            gap = float(np.linalg.norm(np.maximum(0.0, np.maximum(bounds[0, :2] - goal, goal - bounds[1, :2]))))
            if gap > TARGET_REACH_M:
                raise MotionError(f"no walkable point lies within {TARGET_REACH_M} m of {name} (nearest found "
                                  f"{gap:.2f} m away): the target is enclosed or outside the room", where=task.where)
    path = grid_path(scene, start.xy, goal, task.where)
    return _clip(task, "locomotion", walk(body, start, path, task.fps, rng, final_yaw=final_yaw))


@register("seat")
def seat(task: Task, start: State, scene, body, rng) -> Motion:
    """Return sitting or lying down on the target (approach included), or standing up."""
    if task.order.kind == "stand":
        if start.seated is None:
            # Already standing: a documented no-op hold of half a second.
            frames = int(round(0.5 * task.fps))
            motion = Motion(task.fps, np.repeat(start.root[None], frames, axis=0),
                            np.repeat(start.rotations[None], frames, axis=0), end_state=start)
            return _clip(task, "seat", motion)
        return _clip(task, "seat", stand_up(body, start, task.fps, rng, task.where))
    if task.target is None:
        raise MotionError(f"a {task.order.kind} order needs a target object", where=task.where)
    if start.seated is not None:
        raise MotionError(f"the character is still {start.seated.kind}-ing on {start.seated.prim_path}; "
                          "add a stand order first", where=task.where)
    clips = seat_motion(body, scene, task.target, task.order.kind, start, task.fps, rng, task.where,
                        walk_path=lambda a, b: grid_path(scene, a, b, task.where),
                        seated_start=task.first and start.seated is None)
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
