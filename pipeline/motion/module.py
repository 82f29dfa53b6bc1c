"""The motion module's build: every character's orders -> clip files and raw timelines.

Writes ``motion/<Char>/<NN>_<generator>.usdc`` (one SkelAnimation per order segment, NN the
order index) atomically, and returns the ``motion/<Char>.usda`` timelines for the graph
to save and add to the layer stack.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import json
import sys

import numpy as np
from pxr import Sdf, Vt

from pipeline.body.kinematics import forward_kinematics
from pipeline.graph import BuildContext, Module, Output
from pipeline.memo import Memo
from pipeline.errors import MotionError
from pipeline.motion.act import ACT_ACTIONS, closest_actions
from pipeline.motion.crowd import aside_spot, nearest_pass, passing_room
from pipeline.motion.generators import (GENERATOR_FOR_KIND, STEP_M, UNPLAYED_S, WALKING_FIRST, Task, entering,
                                        first_approach, first_way, get_generator, get_pair_generator, held_rise,
                                        initial_state, linger, met_at, needs_to_rise, opening_state, out_of_sight,
                                        step_to, way_in)
from pipeline.motion.types import Segment, State, concatenate
from pipeline.motion.gaze import head_frames, look
from pipeline.motion.pose import facing_of, yaw_of
from pipeline.motion.seat import SeatUnusable, seat_repair
from pipeline.motion.upper import shoulder_girdle
from pipeline.scene.seat_sharing import HIPS_APART_M, free_part, split_part
from pipeline.shot import Shot
from pipeline.usdio.atomic import file_sha256, save_layer
from pipeline.usdio.motion import clip_layer, timeline_layer

MOTION_DIR = "motion"
#: Generated clips kept for the next build (:class:`pipeline.memo.Memo`), under ``motion/``.
CLIPS_DIR = ".clips"
CAST_PATH = "/Shot/Cast"
#: A sit or lie order whose seat this body cannot use tries at most this many other free seats of its
#: label, nearest first (each try plans a whole sit).
OTHER_SEATS_TRIED = 3


def unplayed_line(check: dict) -> str:
    """Return the one line the build prints for an ``unplayed`` motion check."""
    closest = ", ".join(f"{name} ({score:.2f})" for name, score in check["closest"]) or "none"
    what = f"the action {check['action']!r}" if check["action"] else "an action"
    how = ("played as an idle in its place (`crafter-stage build --closest` plays the closest)"
           if check["played"] == "idle" else f"played as the closest, {check['played']} (allowClosest)")
    return (f"{check['character']} order {check['order_index']} ({check['order_kind']}): {check['words']!r} names "
            f"{what} the library does not have; {how}; closest known: {closest}")


def pace_line(check: dict) -> str:
    """Return the one line the build prints for a ``pace`` motion check (a walk clamped to what it can do)."""
    ran = check.get("gait") == "run"
    why = (f"the fastest this character {'runs' if ran else 'walks'}" if check["played_mps"] < check["asked_mps"]
           else "the slowest walk played")
    return (f"{check['character']} order {check['order_index']}: pace {check['pace']:g} asks for "
            f"{check['asked_mps']:.2f} m/s; {'ran' if ran else 'walked'} at {check['played_mps']:.2f} m/s, {why}")


def _unplayed(task, words: str, action, closest, played: str) -> dict:
    """Return the ``unplayed`` motion check of an order the library cannot play as written."""
    return {"kind": "unplayed", "frame": 0, "character": task.character, "order_index": task.index,
            "order_kind": task.order.kind, "words": words, "action": action,
            "closest": [[name, round(float(score), 4)] for name, score in closest], "played": played}


def _resolve_interaction(pair_tasks, allow_closest: bool):
    """Return (action to play or None for an idle, unplayed check or None) for a pair's interact orders.

    The orders' ``action`` names the library interaction; text similarity only ranks the
    closest ones for an action the library lacks (played only with ``allow_closest``).
    """
    from pipeline.motion.interaction_library import BY_NAME, rank_interactions

    orders = [task.order for task in pair_tasks]
    action = next((order.action for order in orders if order.action), None)
    if action in BY_NAME:
        return action, None
    words = next((order.text for order in orders if order.text), "") or ""
    closest = [(spec.name, score) for spec, score in rank_interactions(words or action or "")[:3]]
    played = closest[0][0] if allow_closest and closest else "idle"
    return (None if played == "idle" else played), _unplayed(pair_tasks[0], words, action, closest, played)


def _resolve_act(task, allow_closest: bool):
    """Return (task to play, generator name, unplayed check or None) for an ``act`` order."""
    order = task.order
    if order.action in ACT_ACTIONS:
        return task, "act", None
    closest = closest_actions(order.text or order.action or "", 3)
    played = closest[0][0] if allow_closest and closest else "idle"
    check = _unplayed(task, order.text or "", order.action, closest, played)
    if played == "idle":
        return task, "idle", check
    return replace(task, order=replace(order, action=played)), "act", check


def _last_move(tasks: list, index: int):
    """Return the character's last order before its order ``index`` other than an interaction, or None."""
    return next((task.order for task in reversed(tasks[:index]) if task.order.kind != "interact"), None)


def _held_there(tasks: list, index: int) -> bool:
    """Return whether the plot holds the character where it is at its order ``index``: its last earlier
    order other than an interaction is a ``stay`` ("Amy waits by the window the whole time. Jack comes in
    and hugs her": he comes to her, :attr:`pipeline.motion.generators.Task.keeps_place`)."""
    last = _last_move(tasks, index)
    return last is not None and last.kind == "stay"


def _came_over(tasks: list, index: int) -> bool:
    """Return whether the character walked over to someone just before its order ``index``: its last earlier
    order other than an interaction is a walk to a person ("Carl walks over to them and shakes Ben's hand":
    he comes on to Ben, who keeps his place)."""
    last = _last_move(tasks, index)
    return last is not None and last.kind == "walk" and last.partner is not None


def _keeps_places(tasks: dict, pair: tuple, pair_tasks: tuple) -> tuple[bool, bool]:
    """Return, for each of a pair's interaction orders, whether that partner keeps its place
    (:attr:`pipeline.motion.generators.Task.keeps_place`): the plot holds it there (:func:`_held_there`),
    or the other walked over to someone on the way to it (:func:`_came_over`)."""
    held = [_held_there(tasks[name], task.index) for name, task in zip(pair, pair_tasks)]
    came = [_came_over(tasks[name], task.index) for name, task in zip(pair, pair_tasks)]
    return tuple(held[k] or (came[1 - k] and not came[k]) for k in range(2))


def _leaves_next(task, tasks: list, groups: dict) -> bool:
    """Return whether a walking act (``act.walk_or_out``: storm off, tiptoe) goes on out through its target
    door, its character's next order a leave through that door that waits on nobody ("Jack gets up and storms
    out": one fast walk out, the leave's part never starting from a standstill)."""
    if task.order.action not in ("storm_off", "tiptoe") or task.target is None or task.index + 1 >= len(tasks):
        return False
    leave = tasks[task.index + 1]
    return (leave.order.kind == "leave" and leave.target is not None
            and leave.target.prim_path == task.target.prim_path and not leave.order.after
            and not leave.order.together and (leave.character, leave.index) not in groups)


def _actor_first(pair, tasks, rank):
    """Return the pair as (A, B): A the actor (role), for mutual ones the one first in plot order."""
    first, second = pair
    role = tasks[0].order.role
    if role == "receiver" or (role != "actor" and tasks[1].order.role == "actor"):
        return (second, first), (tasks[1], tasks[0])
    if role in (None, "mutual") and tasks[1].order.role in (None, "mutual") and rank[second] < rank[first]:
        return (second, first), (tasks[1], tasks[0])
    return (first, second), tasks


def animate_cast(orders: dict, bodies: dict, scene, fps: float,
                 rng_factory: Callable[[str, int], np.random.Generator], starts: dict | None = None,
                 aware: bool = True, pad: str = "none", allow_closest: bool = False,
                 clips: Memo | None = None):
    """Return ``{character: (Motion, order_frames)}`` for every character, and the unplayed orders.

    Characters come in ``orders``' order, which is plot order (the order the plot names
    them); nothing depends on the order of names. Each character's orders run in turn:

    - An order waits (idles in place) until the orders in its ``after`` have ended and
      starts together with the orders in its ``together`` (the earliest of such a group
      idles until all are reached).
    - When both partners stand at matching ``interact`` orders (the k-th between them),
      the pair generator animates both at once. Person A is the actor (``role``); for a
      mutual interaction the character first in plot order. B walks to A.
    - An ``act``/``interact`` order whose action the library lacks idles in its place
      (or plays the closest known one with ``allow_closest``) and is reported.
    - At the end everyone idles where the plot left them until the longest timeline ends;
      a ``leave`` hides the character from its end (see :func:`build_motion`).

    The frames an order waits before it starts (a ``wait`` segment of that order) and
    those after a character's last order (a ``hold`` segment of it) lie outside every
    order's ``[start, end)`` frame range, except that a last ``stay`` with ``hold`` runs
    to the shot's end.

    Parameters
    ----------
    orders : dict of str to list of (Order, ObjectInfo or None)
        In plot order.
    bodies : dict of str to BodyModel
    scene : SceneGrid
    fps : float
    rng_factory : callable
        ``rng_factory(character, order_index)``; index -1 seeds the start position.
    starts : dict of str to (xy, yaw), optional
        Start positions overriding the orders' opening state.
    aware : bool
        Scene-aware interactions (False only for the benchmark's baseline).
    pad : {"none", "upstream"}
        The shot's ``crafter:pad``; ``upstream`` starts characters at random points and walks
        to upstream's random route points (:class:`Task`).
    allow_closest : bool
        Play the closest known action for one the library lacks (shot param ``allowClosest``).
    clips : Memo, optional
        Clips of an earlier build to reuse where a generator's inputs are unchanged.

    Returns
    -------
    dict of str to (Motion, list of (int, int))
        Each order's ``[start, end)`` frames; an order the library cannot play carries an
        ``unplayed`` motion check (:func:`unplayed_line`).
    """
    names = list(orders)
    clips_cache = clips if clips is not None else Memo(None, "")
    rank = {name: k for k, name in enumerate(names)}
    tasks = {name: [Task(order, index, name, target, fps, first=index == 0, pad=pad)
                    for index, (order, target) in enumerate(orders[name])] for name in names}
    tasks = _share_seats(tasks, scene.sdf)
    for name in names:
        for task in tasks[name]:
            for other, index in tuple(task.order.after) + tuple(task.order.together):
                if other not in tasks or not 0 <= index < len(tasks[other]):
                    raise MotionError(f"the order refers to {other} order {index}, which does not exist",
                                      where=task.where)
    states, ways = {}, ()
    # One whose first order walks up to someone is placed after that one (it starts away from them);
    # those who come in first; nobody starts on the way in or the first walk of one placed before.
    for name in sorted(names, key=lambda n: (first_approach(tasks[n]) in names, not entering(tasks[n]))):
        taken = tuple(state.xy for state in states.values()) + ways
        ways += way_in(scene, tasks[name])
        partner = first_approach(tasks[name])
        met = met_at(scene, tasks[partner], states[partner]) if partner in states else None
        states[name] = (initial_state(bodies[name], scene, rng_factory(name, -1), name, starts[name])
                        if starts and name in starts else opening_state(bodies[name], scene, rng_factory(name, -1),
                                                                        tasks[name], taken, met))
        ways += first_way(scene, tasks[name], states[name])
    states = {name: states[name] for name in names}

    groups = _together_groups(tasks)
    clips = {name: [] for name in names}
    handed = {}  # name -> (order index, clip): a leave's walk out, begun by the walking act before it
    order_frames = {name: [None] * len(tasks[name]) for name in names}
    frame = {name: 0 for name in names}
    cursor = {name: 0 for name in names}

    def add(name, clip):
        start = frame[name]
        clips[name].append(clip)
        frame[name] += clip.frames
        states[name] = clip.end_state
        return start

    def rise_for(name, task):
        """Get up from a held kneel or crouch when ``task`` needs standing (a ``rise`` segment of it)."""
        if needs_to_rise(task, states[name]):
            rise = held_rise(bodies[name], states[name], fps)
            rise.segments = [Segment(task.index, "rise", 0, rise.frames)]
            add(name, rise)

    def wait_until(name, task, at):
        idle = linger(bodies[name], states[name], at - frame[name], fps, rng_factory(name, task.index))
        if idle is not None:
            idle.segments = [Segment(task.index, "wait", 0, idle.frames)]
            add(name, idle)

    def floor(task):
        """The earliest frame ``task`` may start, or None while an order it waits on is not reached.

        ``after``: the end of those orders. ``together``: the latest of the group's members,
        each where it started (if it has) or the frame its character reached it at.
        """
        frames = [frame[task.character]]
        for key in ((task.character, task.index),) + groups.get((task.character, task.index), ()):
            other, index = key
            for dependency in tasks[other][index].order.after:
                if order_frames[dependency[0]][dependency[1]] is None:
                    return None
                frames.append(order_frames[dependency[0]][dependency[1]][1])
            if key == (task.character, task.index):
                continue
            if order_frames[other][index] is not None:
                frames.append(order_frames[other][index][0])
            elif cursor[other] == index:
                frames.append(frame[other])
            else:
                return None
        return max(frames)

    def prepared(name, task):
        """Return the task as its generator gets it, the generator's name and a check to add (or None)."""
        generator = GENERATOR_FOR_KIND[task.order.kind]
        check = None
        if task.order.kind == "act":
            task, generator, check = _resolve_act(task, allow_closest)
            if generator == "act" and _leaves_next(task, tasks[name], groups):
                task = replace(task, leaves_next=True)  # "storms out": on through the door without stopping
        if task.order.kind in ("act", "walk") and task.order.partner in states:
            # An act done at someone faces, a walk to someone goes to, where it stands now.
            task = replace(task, partner_xy=_xy_at(clips[task.order.partner], states[task.order.partner], frame[name]))
        if task.order.kind in ("walk", "leave"):  # clear of where the others stand, and of their walks
            others = [other for other in names if other != name]
            task = replace(task, others_xy=tuple(_xy_at(clips[other], states[other], frame[name]) for other in others),
                           others_paths=tuple(_roots_from(clips[other], states[other], frame[name])
                                              for other in others))
        if task.order.kind == "walk":  # ending on a seat it sits on next
            task = replace(task, then=_sits_next(task, tasks[name], scene, clips, frame[name]))
        if task.order.kind in ("sit", "lie"):  # on the seat the walk before went to instead
            task = _on_seat_walked_to(task, states[name], scene)
        if _sits_on_shared_seat(task):
            task, check = _shared_seat(task, scene, states[name].xy,
                                       {other: clips[other] for other in names if other != name}, frame[name])
        return task, generator, check

    def single_clip(name, task, generator):
        rng = rng_factory(name, task.index)
        return clips_cache.get(("single", generator, task, states[name], rng.bit_generator.state),
                               lambda: get_generator(generator)(task, states[name], scene, bodies[name], rng))

    def run(name, task):
        if handed.get(name, (None,))[0] == task.index:  # the walk out of a walking act before it
            start = frame[name]
            add(name, handed.pop(name)[1])
            order_frames[name][task.index] = (start, frame[name])
            cursor[name] += 1
            return
        order_task = task
        task, generator, check = prepared(name, task)
        start = frame[name]
        if generator != "idle":
            rise_for(name, task)
        try:
            clip = single_clip(name, task, generator)
        except SeatUnusable as error:
            if task.order.kind not in ("sit", "lie"):
                raise
            task, clip, check = _sit_elsewhere(task, error, lambda moved: single_clip(name, moved, generator), scene,
                                               states[name].xy, {other: clips[other] for other in names
                                                                 if other != name}, frame[name])
        if task.order.kind in WALKING_FIRST:
            task, generator, check, clip = make_way(name, order_task, clip) or (task, generator, check, clip)
        if clip.end_state is None or clip.frames == 0:
            raise MotionError("the generator returned no frames or no end state", where=task.where)
        if check is not None:
            clip.checks.append(check)
        if task.leaves_next:
            clip = hand_over(name, task, clip)
        for clamped in (c for c in clip.checks if c["kind"] == "pace"):
            clamped.update(character=name, order_index=task.index)
        if task.order.kind in WALKING_FIRST:
            clip.checks.extend(_passes_through(name, task, passes(name, clip)))
        add(name, clip)
        order_frames[name][task.index] = (start, frame[name])
        cursor[name] += 1

    def hand_over(name, task, clip):
        """Return a walking act's clip up to its ``walks_out`` check (``act.walk_or_out``) and keep the rest, the
        walk on through the door, for the leave next (``handed``): one walk, never stopping at the door."""
        at = next((c["frame"] for c in clip.checks if c["kind"] == "walks_out"), None)
        if at is None:
            return clip
        leave = tasks[name][task.index + 1]
        rest = clip.slice(at, clip.frames)
        rest.checks = [c for c in rest.checks if c["kind"] != "walks_out"]
        rest.segments, rest.end_state = [Segment(leave.index, "leave", 0, rest.frames)], clip.end_state
        handed[name] = (leave.index, rest)
        own = clip.slice(0, at)
        heading = own.root_translation[-1, :2] - own.root_translation[-2, :2]
        own.end_state = State(own.joint_rotations[-1], own.root_translation[-1],
                              facing_of(yaw_of(heading)) if np.linalg.norm(heading) > 1e-6 else clip.end_state.facing,
                              None)
        return own

    def passes(name, clip):
        """Where ``name``'s walk ``clip``, set off now, goes through someone (:func:`pipeline.motion.crowd.nearest_pass`:
        the one's name, the frame, the gap) as far as their timelines are known; None when it passes clear."""
        others = [other for other in names if other != name]
        through = nearest_pass(clip.root_translation[:, :2],
                               [_roots_from(clips[other], states[other], frame[name]) for other in others])
        return None if through is None else (others[through[0]],) + through[1:]

    def make_way(name, task, clip):
        """Return ``name``'s walk ``task`` made again after the one it would go through has stepped aside, as
        (prepared task, generator, check, clip); None when it goes through nobody, or nobody can step aside.

        The one in the way stands (not seated, not at a seat it sits on next) and goes on with its next
        order, not a ``stay`` (the plot holds it there), no earlier than now (after a hug both walk off,
        the other waiting for this walk): it first steps to the side, to a spot the walk passes clear
        (:func:`pipeline.motion.crowd.aside_spot`), keeping the way it faces (a side step where the spot
        is near and not behind it: ``step_to(keep_facing=True)``), and the walk, made
        again, waits until that step is clear of it. The step (an ``aside`` segment of the waiter's next
        order, outside its frames like a wait; its own clip file) is kept only when the walk then passes
        everyone clear."""
        through = passes(name, clip)
        other = None if through is None else through[0]
        if other is None or frame[other] > frame[name] or cursor[other] >= len(tasks[other]):
            return None
        state, waiter = states[other], tasks[other][cursor[other]]
        at = floor(waiter)
        if waiter.order.kind == "stay" or state.seated is not None or state.feet is None or state.ready is not None or (
                at is not None and at < frame[name]):
            return None
        standing = [states[n].xy for n in names if n not in (name, other)]
        spot = aside_spot(scene, state.xy, state.facing, clip.root_translation[:, :2], states[name].xy, standing)
        if spot is None:
            return None
        kept = (len(clips[other]), frame[other], state)
        wait_until(other, waiter, frame[name])
        step = step_to(bodies[other], scene, states[other], spot, yaw_of(state.facing), fps,
                       rng_factory(other, waiter.index), waiter.where, keep_facing=True)
        step.segments = [Segment(waiter.index, "aside", 0, step.frames)]
        add(other, step)
        task, generator, check = prepared(name, task)
        clip = single_clip(name, task, generator)
        if passes(name, clip) is None:
            return task, generator, check, clip
        del clips[other][kept[0]:]
        frame[other], states[other] = kept[1:]
        return None

    def in_the_way(name, task, at):
        """Whether a walk setting off now at ``at`` would pass through someone standing who sets off on a
        walk at the same frame too (after a hug both walk off): that one goes first, this one then
        waits for its way to clear (``generators.set_off_clear``). When each is in the other's way (a
        hug in a doorway, both going through it), the walk keeping the most room from the others
        standing goes first (a tie: plot order); one who must get up first goes first."""
        if task.order.kind not in WALKING_FIRST or frame[name] != at or needs_to_rise(task, states[name]):
            return False
        setting_off = [other for other in names if other != name and frame[other] == at
                       and cursor[other] < len(tasks[other]) and tasks[other][cursor[other]].order.kind in WALKING_FIRST
                       and floor(tasks[other][cursor[other]]) == at]
        if not setting_off:
            return False
        room = room_from(name, task, setting_off)
        if room >= 0.0:
            return False
        group = setting_off + [name]
        for other in setting_off:
            other_task = tasks[other][cursor[other]]
            if needs_to_rise(other_task, states[other]):
                return True
            other_room = room_from(other, other_task, [n for n in group if n != other])
            if other_room > room or (other_room == room and rank[other] < rank[name]):
                return True
        return False

    def room_from(name, task, standing):
        """The least spare distance (metres) of ``name``'s walk ``task`` set off now from ``standing``
        (names) where they stand (:func:`pipeline.motion.crowd.passing_room`)."""
        clip = single_clip(name, *prepared(name, task)[:2])
        return passing_room(clip.root_translation[:, :2], [states[other].xy[None] for other in standing], fps)

    def ahead_of(name, task, at):
        """Whether a walk to someone may start at ``at``: the partner's timeline has got that far
        (where it is then is known), or it has nothing left to do."""
        other = task.order.partner
        return not (task.order.kind == "walk" and other in tasks and other != name
                    and frame[other] <= at and cursor[other] < len(tasks[other]))

    patient = True  # walks to someone wait for the partner's timeline, unless nothing else can go on
    while any(cursor[name] < len(tasks[name]) for name in names):
        progressed = False
        for name in names:
            while cursor[name] < len(tasks[name]) and tasks[name][cursor[name]].order.kind != "interact":
                task = tasks[name][cursor[name]]
                at = floor(task)
                if at is None or (patient and handed.get(name, (None,))[0] != task.index and (
                        not ahead_of(name, task, at) or in_the_way(name, task, at))):
                    break
                if task.order.kind == "walk" and task.order.partner in tasks and not task.order.together:
                    # "Amy walks to the bookshelf. Jack walks over to her.": he sets off once she is there.
                    at = max(at, _stops_at(clips[task.order.partner], at))
                wait_until(name, task, at)
                run(name, task)
                progressed = True
        for pair in _ready_pairs(names, tasks, cursor):
            (a, b), pair_tasks = _actor_first(pair, [tasks[n][cursor[n]] for n in pair], rank)
            floors = [floor(task) for task in pair_tasks]
            if None in floors:
                continue
            for name, task, at in zip((a, b), pair_tasks, floors):
                wait_until(name, task, at)
            action, check = _resolve_interaction(pair_tasks, allow_closest)
            began = {name: frame[name] for name in (a, b)}
            if action is None:
                generated = _idle_pair(pair_tasks, states, frame, bodies, fps, rng_factory)
            else:
                for name, task in zip((a, b), pair_tasks):
                    rise_for(name, task)
                pair_tasks = tuple(replace(task, order=replace(task.order, action=action), keeps_place=keeps)
                                   for task, keeps in zip(pair_tasks, _keeps_places(tasks, (a, b), pair_tasks)))
                rng = rng_factory(a, pair_tasks[0].index)
                inputs = ("pair", pair_tasks, (states[a], states[b]), (frame[a], frame[b]), rng.bit_generator.state, aware)
                generated = clips_cache.get(inputs, lambda: get_pair_generator(GENERATOR_FOR_KIND["interact"])(
                    pair_tasks, (states[a], states[b]), (frame[a], frame[b]), scene, (bodies[a], bodies[b]),
                    rng, aware=aware))
            if check is not None:
                generated[0][-1].checks.append(check)
            for name, task, parts in zip((a, b), pair_tasks, generated):
                for clip in parts:
                    add(name, clip)
                order_frames[name][task.index] = (began[name], frame[name])
                cursor[name] += 1
            progressed = True
            break
        if not progressed and patient:
            patient = False
            continue
        patient = True
        if not progressed:
            stuck = [tasks[name][cursor[name]] for name in names if cursor[name] < len(tasks[name])]
            raise MotionError("the orders wait on each other and none can start: "
                              + "; ".join(_waiting_on(task) for task in stuck), where=stuck[0].where)
    end = max(frame.values())
    results = {}
    for name in names:
        if not clips[name]:
            raise MotionError("the character has no orders", where=name)
        last = tasks[name][-1]
        tail = linger(bodies[name], states[name], end - frame[name], fps, rng_factory(name, last.index))
        if tail is not None:
            tail.segments = [Segment(last.index, "hold", 0, tail.frames)]
            add(name, tail)
            if last.order.kind == "stay" and last.order.hold:
                order_frames[name][last.index] = (order_frames[name][last.index][0], frame[name])
        motion = concatenate(clips[name])
        # Clavicles take their share of raised arms (waves, acts), wrists kept; interaction clips
        # raised theirs before their contacts were placed (a partner's shoulder moves with them).
        girdled = shoulder_girdle(bodies[name], motion.joint_rotations, motion.root_translation)
        for segment in motion.segments:
            if segment.generator == "interaction":
                girdled[segment.start:segment.end] = motion.joint_rotations[segment.start:segment.end]
        motion.joint_rotations = girdled.astype(np.float32)
        results[name] = (motion, order_frames[name])
    # Heads look ahead along the path, at the object walked to, at the partner: twice, the second
    # time at where the partners' eyes are once they look (close partners see each other move).
    eyes = {name: head_frames(bodies[name], motion.world(bodies[name]))[0] for name, (motion, _) in results.items()}
    for _ in range(2):
        looked = {name: look(bodies[name], motion, [task.order for task in tasks[name]],
                             [task.target for task in tasks[name]],
                             {other: points for other, points in eyes.items() if other != name}).astype(np.float32)
                  for name, (motion, _) in results.items()}
        eyes = {name: head_frames(bodies[name], forward_kinematics(bodies[name], looked[name],
                                                                   results[name][0].root_translation))[0]
                for name in results}
    for name, (motion, _) in results.items():
        motion.joint_rotations = looked[name]
    return results


def _passes_through(name: str, task, through) -> list[dict]:
    """Return a ``through`` motion check when ``name``'s walk ``task`` goes through someone (``through``:
    (person, frame, root gap in metres), or None), else none: the floor left it no way round them and
    they could not step aside."""
    if through is None:
        return []
    person, at, gap = through
    return [{"kind": "through", "frame": at, "character": name, "order_index": task.index,
             "order_kind": task.order.kind, "person": person, "gap_m": round(gap, 3)}]


def through_line(check: dict) -> str:
    """Return the one line the build prints for a ``through`` motion check (a walk through someone)."""
    return (f"{check['character']} order {check['order_index']} ({check['order_kind']}): the walk passes "
            f"{check['gap_m']:.2f} m from {check['person']} (frame {check['frame']}): the floor leaves no way round "
            f"and waiting does not clear it; give one of them another place to stand or go, or an order that ends "
            f"first")


def _stops_at(clips: list, frame: int) -> int:
    """Return the frame a character on its way somewhere at ``frame`` stops: the end of the clip it
    plays then when that clip still takes it more than ``STEP_M`` on; else ``frame``."""
    start = 0
    for clip in clips:
        if frame < start + clip.frames:
            left = clip.root_translation[frame - start:, :2]
            moving = float(np.linalg.norm(left - left[0], axis=1).max()) > STEP_M
            return start + clip.frames if moving else frame
        start += clip.frames
    return frame


def _xy_at(clips: list, state, frame: int) -> tuple[float, float]:
    """Return where a character stands once the clip it plays at ``frame`` ends (metres): a walk
    under way at that frame is met where it stops; past its clips so far, where its timeline has
    got to (``state``)."""
    for clip in clips:
        if frame < clip.frames:
            return tuple(float(v) for v in clip.end_state.xy)
        frame -= clip.frames
    return tuple(float(v) for v in state.xy)


def _roots_from(clips: list, state, frame: int) -> np.ndarray:
    """Return a character's root xy (n, 2) metres per frame from ``frame`` to the end of its clips so
    far, n >= 1 (past them: where its timeline has got to, ``state``)."""
    roots = [clip.root_translation[:, :2] for clip in clips]
    ahead = np.concatenate(roots)[frame:] if roots else np.zeros((0, 2))
    return ahead if len(ahead) else np.asarray(state.xy, dtype=np.float64)[None]


def _sits_next(task, own: list, scene, clips: dict, frame: int) -> tuple | None:
    """Return ``(kind, seat, instead)`` when the walk ``task``'s next order (in ``own``, its character's
    tasks) sits or lies on the object walked to: the seat as the sit would take it at ``frame`` (a
    shared seat's free part: :func:`_shared_seat`) and the other free seats of its label nearest it
    (:func:`_free_seats`, at most ``OTHER_SEATS_TRIED``), which the walk goes to instead when this body
    cannot use it; else None (the walk goes to the object's near spots)."""
    if task.order.partner is not None or task.target is None or task.index + 1 >= len(own):
        return None
    sit = own[task.index + 1]
    if sit.order.kind not in ("sit", "lie") or sit.target is None or sit.target.prim_path != task.target.prim_path:
        return None
    others = {other: parts for other, parts in clips.items() if other != task.character}
    centre = np.asarray(task.target.bounds)[:, :2].mean(axis=0)
    if _sits_on_shared_seat(sit):
        try:
            sit, _ = _shared_seat(sit, scene, centre, others, frame)
        except MotionError:
            return None
        if sit.target.prim_path != task.target.prim_path:
            return None
    return sit.order.kind, sit.target, tuple(_free_seats(sit, scene, centre, others, frame)[:OTHER_SEATS_TRIED])


def _on_seat_walked_to(task, state, scene):
    """Return the sit or lie ``task`` on the seat its character's walk went to (``state.ready``, the
    walk's :func:`pipeline.motion.seat.seat_plan`) when that is another object than its own (the walk
    took a free seat of the label instead: :func:`pipeline.motion.generators.walk_to_sit`), else as it is."""
    if state.ready is None or task.target is None or state.ready["prim_path"] == task.target.prim_path:
        return task
    return replace(task, target=next(info for info in scene.objects if info.prim_path == state.ready["prim_path"]))


def _sits_on_shared_seat(task) -> bool:
    """Return whether ``task`` sits on a seat others may share (a sofa, bench or chair; not a bed)."""
    sits = task.order.kind == "sit" or task.order.kind == "start" and task.order.pose == "sit"
    return (sits and task.target is not None and task.target.affordance is not None
            and "lie" not in task.target.affordance["kinds"])


def _share_seats(tasks: dict, sdf) -> dict:
    """Return the tasks with each seat that several characters sit on cut into one part per character
    (:func:`pipeline.scene.seat_sharing.split_part`, in the characters' order)."""
    sitters = {}
    for name, own in tasks.items():
        for task in own:
            if _sits_on_shared_seat(task) and name not in sitters.setdefault(task.target.prim_path, []):
                sitters[task.target.prim_path].append(name)
    return {name: [replace(task, target=split_part(task.target, sitters[task.target.prim_path].index(name),
                                                   len(sitters[task.target.prim_path]), sdf))
                   if _sits_on_shared_seat(task) else task for task in own]
            for name, own in tasks.items()}


def _seated_hips(clips: dict, prim_path: str, from_frame: int) -> list[np.ndarray]:
    """Return the hip xy (2,) of everyone in ``clips`` ({character: [Motion]}) seated on ``prim_path``
    at or after ``from_frame`` (seated from the clip that sits down until the clip that gets up ends)."""
    hips = []
    for parts in clips.values():
        start, seat = 0, None
        for clip in parts:
            seated = clip.end_state.seated
            if seated is not None and seated.prim_path == prim_path:
                seat = clip.end_state.xy
            elif seat is not None:
                if start + clip.frames > from_frame:
                    hips.append(seat)
                seat = None
            start += clip.frames
        if seat is not None:
            hips.append(seat)
    return hips


def _shared_seat(task, scene, xy, others: dict, frame: int):
    """Return the sit task on the free part of its seat beside whoever sits there (and a repair
    check), another free seat of the same label when it is full, or the task as it is."""
    hips = _seated_hips(others, task.target.prim_path, frame)
    if not hips:
        return task, None
    part = free_part(task.target, hips, scene.sdf)
    if part is not None:
        return replace(task, target=part), None
    free = _free_seats(task, scene, xy, others, frame)
    what = f"the nearest free {task.target.label}"
    if not free:
        # "Amy sits on the chair. Jack sits on the chair." in a room with one chair: the nearest other seat, said.
        free = _free_seats(task, scene, xy, others, frame, same_label=False)
        what = f"the nearest free seat (no other {task.target.label} is free)"
    if not free:
        raise MotionError(f"{task.target.prim_path} is taken: no place on it lies {HIPS_APART_M} m from the hips "
                          f"of the people sitting there, and no other seat is free; let one "
                          "stand up first or sit the character elsewhere", where=task.where)
    nearest = free[0]
    return replace(task, target=nearest), {
        "kind": "repair", "frame": 0, "prim_path": nearest.prim_path,
        "repair": f"{task.target.prim_path} is taken: sat on {nearest.prim_path}, {what}"}


def _free_seats(task, scene, xy, others: dict, frame: int, same_label: bool = True) -> list:
    """Return the other objects of the label of ``task``'s seat (``same_label=False``: of any label, beds
    last) that offer its order's kind (sit or lie) and nobody in ``others`` ({character: [Motion]}) sits
    on at or after ``frame``, nearest to ``xy`` (2,) metres first (by their boxes' centres)."""
    kind = "sit" if task.order.kind == "start" else task.order.kind
    free = [info for info in scene.objects
            if (info.label == task.target.label or not same_label) and info.prim_path != task.target.prim_path
            and info.affordance is not None and kind in info.affordance["kinds"]
            and not _seated_hips(others, info.prim_path, frame)]
    return sorted(free, key=lambda info: (kind == "sit" and "lie" in info.affordance["kinds"],
                                          float(np.linalg.norm(np.asarray(info.bounds)[:, :2].mean(axis=0) - xy))))


def _sit_elsewhere(task, error: SeatUnusable, generate: Callable, scene, xy, others: dict, frame: int):
    """Return ``(task, clip, repair check)`` of a sit or lie order on the nearest other free seat of its
    label (:func:`_free_seats`, at most ``OTHER_SEATS_TRIED``) that this body can use, when its own
    seat cannot be used (``error``: no free approach, no way down clear of a table, ...).

    Which instance of a class an order takes is the plot's choice (``plot.orders``), made
    without a body; whether that body can sit on it is known only here, so the fallback is the
    motion module's, reported as a repair as a taken seat's is (:func:`_shared_seat`).
    ``generate(task) -> Motion`` animates the order on another seat.

    Raises
    ------
    SeatUnusable
        No other free seat of the label can be used either: ``error``'s reason, saying so.
    """
    tried = _free_seats(task, scene, xy, others, frame)[:OTHER_SEATS_TRIED]
    for seat in tried:
        moved = replace(task, target=seat)
        try:
            clip = generate(moved)
        except SeatUnusable:
            continue
        return moved, clip, seat_repair(seat, task.target, task.order.kind, error.reason)
    if not tried:
        raise error
    raise SeatUnusable(f"{error.reason}; no other free {task.target.label} can be used either "
                       f"({', '.join(seat.prim_path for seat in tried)})", where=error.where)


def _together_groups(tasks: dict) -> dict:

    """Return ``{(character, index): other members}`` of each ``together`` group (edges read both ways)."""
    parent = {}

    def root(key):
        while parent.get(key, key) != key:
            key = parent[key]
        return key

    for name, character_tasks in tasks.items():
        for task in character_tasks:
            for other in task.order.together:
                parent[root((name, task.index))] = root(tuple(other))
    members = {}
    for key in {key for key in parent} | {root(key) for key in parent}:
        members.setdefault(root(key), set()).add(key)
    return {key: tuple(sorted(group - {key}, key=str)) for group in members.values() for key in group}


def _ready_pairs(names, tasks, cursor):
    """Yield each two characters (plot order) whose current orders are matching interactions."""
    for name in names:
        if cursor[name] >= len(tasks[name]):
            continue
        task = tasks[name][cursor[name]]
        if task.order.kind != "interact":
            continue
        partner = task.order.partner
        if partner not in tasks:
            raise MotionError(f"partner {partner!r} is not in the cast", where=task.where)
        other = tasks[partner][cursor[partner]] if cursor[partner] < len(tasks[partner]) else None
        if other is not None and other.order.kind == "interact" and other.order.partner == name \
                and names.index(name) < names.index(partner):
            yield name, partner


def _waiting_on(task) -> str:
    if task.order.kind == "interact":
        return (f"{task.where} waits for {task.order.partner} to reach a matching interaction; give both the "
                f"same number of interactions, in the same order")
    waits = [f"{other} order {index}" for other, index in tuple(task.order.after) + tuple(task.order.together)]
    return f"{task.where} waits for {', '.join(waits)}"


def _idle_pair(pair_tasks, states, frame, bodies, fps, rng_factory):
    """Return both partners idling in place for an interaction the library cannot play, starting together."""
    names = [task.character for task in pair_tasks]
    begin = max(frame[name] for name in names)
    generated = []
    for name, task in zip(names, pair_tasks):
        frames = begin - frame[name] + int(round(UNPLAYED_S * fps))
        idle = linger(bodies[name], states[name], frames, fps, rng_factory(name, task.index))
        idle.segments = [Segment(task.index, "idle", 0, idle.frames)]
        generated.append([idle])
    return generated


@dataclass
class MotionBuild:
    """What :func:`build_motion` made.

    ``layers``: ``motion/<Char>.usda`` -> its timeline layer (not yet saved); ``assets``:
    the clip files written; ``order_frames``: each order's ``[start, end)`` frames per
    character; ``checks``: what each character's clips promise (goals reached, seats
    taken, orders left unplayed) for the metrics; ``end_frame``: the last frame of the
    longest timeline; ``hidden``: the frame from which a character who left is out of
    sight (its first ``leave`` order's last frame, at the door; it holds there after it);
    ``shown``: the frame from which a character who enters, out of sight outside the room
    at frame 0, is seen (``generators.out_of_sight``).
    """

    layers: dict
    assets: list
    order_frames: dict
    checks: dict
    end_frame: int
    hidden: dict
    shown: dict


def build_motion(orders: dict, bodies: dict, scene, fps: float,
                 rng_factory: Callable[[str, int], np.random.Generator], out_dir: Path,
                 starts: dict | None = None, pad: str = "none", allow_closest: bool = False,
                 clips: Memo | None = None):
    """Animate every character and write its clip files.

    Parameters
    ----------
    orders : dict of str to list of (Order, ObjectInfo or None)
        In plot order.
    bodies : dict of str to BodyModel
    scene : SceneGrid
    fps : float
    rng_factory : callable
        ``rng_factory(character, order_index) -> numpy.random.Generator``.
    out_dir : Path
        The shot's layers folder; clips go under ``out_dir / "motion" / <Char>/``.
    starts : dict of str to (xy, yaw), optional
    pad, allow_closest, clips
        As for :func:`animate_cast`.

    Returns
    -------
    MotionBuild
    """
    out_dir = Path(out_dir)
    layers, assets, order_frames, checks, end_frame, hidden, shown = {}, [], {}, {}, 0, {}, {}
    animated = animate_cast(orders, bodies, scene, fps, rng_factory, starts, pad=pad, allow_closest=allow_closest,
                            clips=clips)
    files = clips if clips is not None else Memo(None, "")
    for name, (motion, frames) in animated.items():
        clips = []
        for segment in motion.segments:
            relative = f"{name}/{segment.order_index:02d}_{segment.generator}.usdc"
            rotations = motion.joint_rotations[segment.start:segment.end]
            root = motion.root_translation[segment.start:segment.end]
            inputs = (relative, rotations, root, segment.start, fps)
            assets.append(_save_clip(out_dir / MOTION_DIR / relative, files, inputs,
                                     lambda: clip_layer(bodies[name], rotations, root, segment.start, fps)))
            clips.append((f"./{relative}", segment.start, segment.end - 1))
        timeline = timeline_layer(f"{CAST_PATH}/{name}/Anim", clips, fps)
        timeline.customLayerData = {"crafter_segments": Vt.StringArray(
            [f"{s.order_index}:{s.generator}:{s.start}-{s.end}" for s in motion.segments])}
        layers[f"{MOTION_DIR}/{name}.usda"] = timeline
        order_frames[name] = frames
        checks[name] = motion.checks
        end_frame = max(end_frame, motion.frames - 1)
        leaves = [end - 1 for (order, _), (_, end) in zip(orders[name], frames) if order.kind == "leave"]
        if leaves:
            hidden[name] = leaves[0]
        outside = out_of_sight(scene, motion.root_translation[:, :2])
        if outside[0]:
            shown[name] = int(np.argmin(outside)) if not outside.all() else motion.frames
    return MotionBuild(layers, assets, order_frames, checks, end_frame, hidden, shown)


def _save_clip(target: Path, files: Memo, inputs: tuple, layer_of: Callable[[], Sdf.Layer]) -> Path:
    """Write the clip file ``layer_of()`` at ``target``, unless the file there is the one these
    ``inputs`` (name, rotations, root, start frame, fps; the memo's salt covers the bodies) wrote
    last build: the memo keeps each clip file's SHA-256 by its inputs."""
    def write() -> str:
        return file_sha256(save_layer(layer_of(), target))

    if files.get(("clip file",) + inputs, write) != (file_sha256(target) if target.is_file() else None):
        write()
    return target


def _orders_with_targets(stage, scene) -> dict:
    """Return ``{character: [(Order, ObjectInfo or None)]}`` from the composed orders, in plot order (a
    walk to a room word targets its place's row, ``SceneGrid.places``)."""
    from pipeline.plot.module import read_orders
    from pipeline.plot.orders import Order

    document = read_orders(stage)
    objects = {obj.prim_path: obj for obj in [*scene.objects, *scene.places]}
    return {name: [(Order.from_json(row), objects.get(row["target_path"])) for row in rows]
            for name, rows in document["characters"].items()}


def _order_frames_layer(order_frames: dict, checks: dict, hidden: dict | None = None,
                        fps: float = 30.0, shown: dict | None = None) -> Sdf.Layer:
    """Return the layer with every order's startFrame/endFrame (inclusive), each character's
    motion checks (JSON lines in ``crafter:motionChecks``) for the metrics, on interact
    orders the library interaction matched (``crafter:interaction``) with its similarity
    (``crafter:similarity``), and ``visibility`` invisible from the frame a character left
    and before the frame one who enters is seen (time samples at ``fps``, the shot's rate)."""
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    layer.timeCodesPerSecond = layer.framesPerSecond = fps
    hidden, shown = hidden or {}, shown or {}
    for name in sorted(set(hidden) | set(shown)):
        spec = Sdf.CreatePrimInLayer(layer, f"{CAST_PATH}/{name}")
        visibility = Sdf.AttributeSpec(spec, "visibility", Sdf.ValueTypeNames.Token)
        layer.SetTimeSample(visibility.path, 0, "invisible" if name in shown else "inherited")
        if name in shown:
            layer.SetTimeSample(visibility.path, int(shown[name]), "inherited")
        if name in hidden:
            layer.SetTimeSample(visibility.path, int(hidden[name]), "invisible")
    for name, character_checks in checks.items():
        spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}")
        Sdf.AttributeSpec(spec, "crafter:motionChecks", Sdf.ValueTypeNames.StringArray).default = Vt.StringArray(
            [json.dumps(check, sort_keys=True, default=_json_number) for check in character_checks])
    for name, frames in order_frames.items():
        for index, (start, end) in enumerate(frames):
            spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}/Order_{index:02d}")
            for attribute, value in (("crafter:startFrame", start), ("crafter:endFrame", end - 1)):
                Sdf.AttributeSpec(spec, attribute, Sdf.ValueTypeNames.Int).default = int(value)
    for name, character_checks in checks.items():
        for check in character_checks:
            if check["kind"] != "interaction":
                continue
            spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}/Order_{check['order_index']:02d}")
            Sdf.AttributeSpec(spec, "crafter:interaction", Sdf.ValueTypeNames.String).default = check["interaction"]
            Sdf.AttributeSpec(spec, "crafter:similarity", Sdf.ValueTypeNames.Float).default = float(check["similarity"])
    return layer


def build_motion_module(context: BuildContext) -> Output:
    """Graph entry: animate the cast from the orders in the scene (``motion.usda`` + timelines)."""
    from pipeline.usdio.skel import read_bodies
    from pipeline.scene.load import load_scene_grid

    stage = context.input_stage("cast", "orders", "scene")
    scene = load_scene_grid(stage)
    orders = _orders_with_targets(stage, scene)
    bodies = read_bodies(stage)
    params = context.params
    clips = Memo(context.layers_dir / MOTION_DIR / CLIPS_DIR, _clip_salt(params, bodies, scene))
    built = build_motion(orders, bodies, scene, params["fps"], lambda name, index: context.rng(name, index),
                         context.layers_dir, pad=params["pad"], allow_closest=params["allow_closest"], clips=clips)
    clips.save()
    written = {Path(path).resolve() for path in built.assets}
    for stale in (context.layers_dir / MOTION_DIR).glob("*/[0-9][0-9]_*.usdc"):
        if stale.resolve() not in written:  # an earlier build's clip no timeline refers to
            stale.unlink(missing_ok=True)
    for character_checks in built.checks.values():
        for check in character_checks:
            if check["kind"] == "unplayed":
                print(f"warning: {unplayed_line(check)}", file=sys.stderr, flush=True)
            elif check["kind"] == "pace":
                print(f"warning: {pace_line(check)}", file=sys.stderr, flush=True)
            elif check["kind"] == "through":
                print(f"warning: {through_line(check)}", file=sys.stderr, flush=True)
    return Output(layer=_order_frames_layer(built.order_frames, built.checks, built.hidden, params["fps"],
                                            built.shown),
                  sublayers=built.layers,
                  assets=built.assets, end_frame=built.end_frame)


def _clip_salt(params: dict, bodies: dict, scene) -> str:
    """Return what every clip of this build shares: the motion code, the parameters, and the
    bodies and scene by value (whatever layer they were composed from)."""
    import hashlib

    from pipeline.memo import digest_value
    from pipeline.provenance import code_record

    digest = hashlib.sha256()
    digest_value((sorted(bodies.items()), scene.walkable, scene.sdf, scene.objects), digest)
    record = {"code": code_record(__name__), "params": params, "values": digest.hexdigest()}
    return json.dumps(record, sort_keys=True, default=str)


def _json_number(value):
    return value.tolist() if hasattr(value, "tolist") else float(value)


def motion_params(shot: Shot) -> dict:
    """Return the shot parameters the motion depends on."""
    return {"fps": shot.params.fps, "pad": shot.params.pad, "allow_closest": shot.params.allow_closest}


MOTION = Module(name="motion", version="88", layer="motion.usda", strength=50,
                inputs=("scene", "orders", "cast"), params=motion_params, build=build_motion_module)
