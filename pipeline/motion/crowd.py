"""People clear of each other on their walks (issue 15, HHP).

What an animator has a walk do among other people: its path goes round where the others stand
(:func:`without_people`: the walkable grid with a disc cut out round each of them), and it sets
off only when its way is clear of those already walking (:func:`departure_wait`). After a hug
both walks start on one frame: one that would pass through the other, still standing, lets that
one go first (:func:`passing_room`, ``pipeline.motion.module.animate_cast``; when each is in the
other's way, the one whose walk keeps the most room goes) and then waits for its way to clear.
One standing in the way of a walk that has no way round it (a doorway one body wide) first
steps aside off that walk (:func:`aside_spot`) and lets it pass.
"""

from __future__ import annotations

import numpy as np

from pipeline.scene.navmesh import WalkableGrid

#: A path keeps this far (root to root, metres) from where another person stands: two bodies'
#: half-widths with swinging arms and a margin; where that leaves no way, the next (brushing past).
#: Nearer only where the walk starts or ends by them.
PERSON_CLEAR_M = (0.6, 0.45)

#: Two walking people pass no nearer than this (root to root, metres) once under way.
PASS_M = 0.6

#: The first seconds of a walk (turning away from someone it stood close to) need only not
#: come nearer than it began.
SETTING_OFF_S = 0.6

#: Roots nearer than this (metres) on a walk: one body goes through the other (a hug ends 0.42 m
#: apart, a walk up to someone stops ``generators.PERSON_GAP_M`` from her).
THROUGH_M = 0.35

#: One standing in a walk's way steps aside this far (metres: the rings tried, nearest first),
#: to one of this many directions on each ring.
ASIDE_M = (0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2)
ASIDE_DIRECTIONS = 24

#: A walk waits at most this long for its way to clear, seconds, tried at this step.
WAIT_MAX_S = 4.0
WAIT_STEP_S = 0.2


def without_people(grid: WalkableGrid, people, start_xy, goal_xy,
                   clear_m: float = PERSON_CLEAR_M[0]) -> tuple[WalkableGrid, np.ndarray | None]:
    """Return the walkable grid with a disc cut out round each person, and where to step out first.

    Each disc has radius ``clear_m`` (one of ``PERSON_CLEAR_M``), narrowed to leave the goal
    outside it (a walk up to someone ends by them). When the start lies in a disc (a walk away from a hug), the walk first
    steps straight away from that person to the disc's edge: the returned step-out point (2,)
    (None when the start is clear or the point is not free floor); without one the disc is
    narrowed to leave the start outside it too.

    Parameters
    ----------
    grid : WalkableGrid
    people : sequence of (2,) float
        Where the others stand, metres (those off the walkable floor, gone out or seated, are left out).
    start_xy, goal_xy : (2,) float
        The walk's ends, metres.
    clear_m : float
        Metres.

    Returns
    -------
    grid : WalkableGrid
        A copy with the discs' cells not walkable (the same grid when ``people`` is empty).
    step_out : (2,) float or None
        Metres.
    """
    start, goal = (np.asarray(xy, dtype=np.float64) for xy in (start_xy, goal_xy))
    people = [np.asarray(xy, dtype=np.float64)[:2] for xy in people]
    people = [xy for xy in people if grid.is_walkable(xy[None])[0]]  # not one gone out, or seated
    if not people:
        return grid, None
    centres = grid.cell_to_world(np.argwhere(np.ones(grid.walkable.shape, dtype=bool))).reshape(
        grid.walkable.shape + (2,))
    blocked = np.zeros(grid.walkable.shape, dtype=bool)
    step_out = None
    for person in people:
        radius = min(clear_m, float(np.linalg.norm(goal - person)) - grid.cell)
        away = float(np.linalg.norm(start - person))
        if away < radius:
            point = person + (radius + grid.cell) * (start - person) / max(away, 1e-9)
            if step_out is None and away > 1e-6 and grid.is_walkable(point[None])[0]:
                step_out = point
            else:
                radius = away - grid.cell
        if radius > 0:
            blocked |= np.linalg.norm(centres - person, axis=2) < radius
    return WalkableGrid(grid.walkable & ~blocked, grid.origin, grid.cell, grid.agent_radius), step_out


def departure_wait(root_xy: np.ndarray, others: tuple, fps: float) -> int:
    """Return how many frames a walk waits before it sets off so that it passes no one, >= 0.

    Each delay (``WAIT_STEP_S`` steps up to ``WAIT_MAX_S``) is tried on the walk's root path, held
    at its start meanwhile, against each other person's known path (held at its last point past
    it): the first delay at which the walk never comes within ``PASS_M`` of anyone (in its first
    ``SETTING_OFF_S``: never nearer than they began, if that is less) is taken; if none is clear,
    the one keeping the most room (the least delay among equals).

    Parameters
    ----------
    root_xy : (T, 2) float
        The walk's root, metres, per frame.
    others : tuple of (n_i, 2) float
        Each other person's root from the walk's first frame on, metres (n_i >= 1).
    fps : float
    """
    others = [np.asarray(path, dtype=np.float64)[:, :2] for path in others if len(path)]
    if not others or len(root_xy) < 2:
        return 0
    steps = int(round(WAIT_MAX_S / WAIT_STEP_S))
    best, best_room = 0, -np.inf
    for k in range(steps + 1):
        wait = int(round(k * WAIT_STEP_S * fps))
        room = _room(root_xy, others, wait, fps)
        if room >= 0.0:
            return wait
        if room > best_room + 1e-3:
            best, best_room = wait, room
    return best


def passing_room(root_xy: np.ndarray, others: list, fps: float) -> float:
    """Return the least spare distance (metres; >= 0: it passes clear, as :func:`departure_wait`
    requires) of a walk setting off now, root ``root_xy`` (T, 2) metres per frame, from each of
    ``others`` (their root paths (n_i, 2) from now, held at their last point)."""
    return _room(np.asarray(root_xy, dtype=np.float64), [np.asarray(path, dtype=np.float64)[:, :2] for path in others],
                 0, fps)


def _room(root_xy: np.ndarray, others: list, wait: int, fps: float) -> float:
    """Return the least spare distance (metres; negative: too near) of the walk set off ``wait``
    frames later, standing at its start meanwhile (one who waits in another's way is in the way)."""
    walker = np.vstack([np.repeat(root_xy[:1], wait, axis=0), root_xy])
    frames = np.arange(len(walker))
    setting_off = frames < wait + int(round(SETTING_OFF_S * fps))
    room = np.inf
    for path in others:
        gaps = np.linalg.norm(walker - path[np.minimum(frames, len(path) - 1)], axis=1)
        need = np.where(setting_off, min(PASS_M, float(gaps[0]) - 0.02), PASS_M)
        room = min(room, float((gaps - need).min()))
    return room


def nearest_pass(root_xy: np.ndarray, others: list) -> tuple[int, int, float] | None:
    """Return where a walk goes through someone: (which of ``others``, frame, root gap in metres)
    at its nearest pass, when that is under ``THROUGH_M``; None when it keeps clear of them all.

    Parameters
    ----------
    root_xy : (T, 2) float
        The walk's root, metres, per frame.
    others : sequence of (n_i, 2) float
        Each other person's root over the same frames (held at its last point past it), metres.
    """
    nearest = None
    root_xy = np.asarray(root_xy, dtype=np.float64)
    frames = np.arange(len(root_xy))
    for index, path in enumerate(others):
        path = np.asarray(path, dtype=np.float64)[:, :2]
        gaps = np.linalg.norm(root_xy - path[np.minimum(frames, len(path) - 1)], axis=1)
        frame = int(np.argmin(gaps))
        if gaps[frame] < THROUGH_M and (nearest is None or gaps[frame] < nearest[2]):
            nearest = (index, frame, float(gaps[frame]))
    return nearest


def aside_spot(scene, xy, facing, walk_xy: np.ndarray, walker_xy, others_xy=()) -> np.ndarray | None:
    """Return where one standing at ``xy`` (2,) steps so that a walk passes it clear, (2,) metres;
    None when no spot on the rings ``ASIDE_M`` about it will do.

    A spot will do when it is free standing floor (walkable, clear of furniture:
    ``generators.free_standing``) at least ``PASS_M`` from every point of the walk's root path
    ``walk_xy`` (T, 2) and ``PERSON_CLEAR_M[-1]`` from where the others stand (``others_xy``,
    (2,) each), and the straight step to it stays on the floor and comes no nearer the walker,
    standing at ``walker_xy`` (2,) until it sets off, than ``xy`` is (or than ``PASS_M``). Of
    those on the nearest ring that has any, the one nearest ahead of ``facing`` (2,), the way the
    one stepping faces (the least turn there and back: a step to the side rather than back).
    """
    from pipeline.motion.generators import free_standing

    xy, walker, facing = (np.asarray(v, dtype=np.float64)[:2] for v in (xy, walker_xy, facing))
    walk_xy = np.asarray(walk_xy, dtype=np.float64)[:, :2]
    grid = scene.walkable
    near = min(float(np.linalg.norm(xy - walker)), PASS_M) - 0.02
    angles = np.arange(ASIDE_DIRECTIONS) * 2 * np.pi / ASIDE_DIRECTIONS
    along = np.linspace(0.0, 1.0, 9)[:, None, None]
    for radius in ASIDE_M:
        spots = xy + radius * np.column_stack([np.cos(angles), np.sin(angles)])
        steps = xy + along * (spots - xy)  # (9, n, 2): the straight way to each spot
        room = np.linalg.norm(spots[:, None] - walk_xy[None], axis=2).min(axis=1)
        ok = (room >= PASS_M) & free_standing(scene, spots)
        for other in others_xy:
            ok &= np.linalg.norm(spots - np.asarray(other, dtype=np.float64)[:2], axis=1) >= PERSON_CLEAR_M[-1]
        ok &= grid.is_walkable(steps.reshape(-1, 2)).reshape(steps.shape[:2]).all(axis=0)
        ok &= (np.linalg.norm(steps - walker, axis=2) >= near).all(axis=0)
        if ok.any():
            away = spots - xy
            turn = np.abs(np.arctan2(facing[0] * away[:, 1] - facing[1] * away[:, 0], away @ facing))
            return spots[np.flatnonzero(ok)[np.argmin(turn[ok])]]
    return None
