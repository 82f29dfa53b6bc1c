"""Interactions one partner takes without standing up: talking from a seat, a kiss or a cup for
someone sitting (issue 13 §4).

A partner who sits, lies, kneels or crouches keeps its pose (its body plays it held, arms,
spine and head free for the choreography); a standing partner walks to the free spot in
front of it and faces it. The seated state carries on into the next orders (a later walk
gets up first). Played this way: interactions whose library entry says ``seated_ok``
(talking, either partner down); with a *sitting* receiver and a standing actor, those
that say ``seated_receiver`` (a kiss, a hand-over, a pat on the shoulder, a wave, a bow); and
with a *sitting* actor and a standing receiver, those that say ``seated_actor`` (a cup handed
over from the sofa); with both sitting, those that say both (a wave from one seat to another);
with both sitting side by side, those that say ``seated_beside`` (a kiss, a hug, an arm round the
shoulders, hands held: ``pipeline.motion.seated_beside``). The standing one comes within reach
(``_reach_spot``) and bends at the
waist over the seated one's knees until its lips or hands reach (``interaction.bend_over``),
and the declared contacts are enforced and measured as when both stand.
"""

from __future__ import annotations

import numpy as np

from pipeline.motion.types import Motion, Segment, State

#: A standing partner stands this far (pelvis to pelvis) in front of a seated one, as a share of the
#: interaction's distance (the seated pelvis is set back on the seat, the knees are in between), ...
SEATED_DISTANCE_SHARE = (1.0, 0.9, 1.15, 1.3)
#: ... turned up to this much either way from straight in front of it when that spot is not free (radians).
SEATED_TURNS = np.radians([0, 25, -25, 50, -50, 75, -75])
#: An actor touching a sitting receiver (lips, hands) stands this far (pelvis) from the point under the
#: seated one's head, metres, turned this much either way from straight in front of it (radians); the
#: nearest free spot wins (turns cost ``REACH_TURN_COST_M`` per radian): it bends over the knees to reach.
REACH_DISTANCES_M = (0.55, 0.62, 0.7, 0.78, 0.88)
REACH_TURNS = np.radians([0, 20, -20, 40, -40, 60, -60, 80, -80])
#: Beside one lying (its facing runs head to feet), from the point under its head: straight to either side
#: (turned up to 40 deg towards the feet or the headboard), as far as a bed's half-width and a step, metres.
LYING_REACH_DISTANCES_M = (0.55, 0.7, 0.85, 1.0, 1.15)
LYING_REACH_TURNS = np.radians([90, -90, 110, -110, 70, -70, 130, -130])
REACH_TURN_COST_M = 0.05
#: A spot is free when the actor standing there keeps its body below ``LEGS_TOP_M`` this far (horizontally)
#: from the seated body below ``LAP_TOP_M`` (its thighs, knees, shins and feet), metres, ...
LEG_CLEARANCE_M = 0.04
LEGS_TOP_M = 0.7
LAP_TOP_M = 0.75
#: ... and its body above the ankles ``APPROACH_ANKLE_M`` this far out of the scene, metres.
SCENE_CLEARANCE_M = 0.01
APPROACH_ANKLE_M = 0.12
#: The actor bends until its shoulder is within this share of its arm's length of what its hand touches.
SEATED_ARM_REACH = 0.88


def plays_seated(spec, states) -> bool:
    """Return whether an interaction is played with a partner kept down (:func:`seated_interaction`).

    Parameters
    ----------
    spec : InteractionSpec
    states : (State, State)
        The actor's (A) and the other's (B) last frames.
    """
    from pipeline.motion.seated_beside import sits_beside

    down = [state.seated is not None for state in states]
    if spec.seated_ok and any(down):
        return True
    if spec.seated_beside and sits_beside(states):
        return True
    sitting = [state.seated is not None and state.seated.kind == "sit" for state in states]
    if spec.seated_actor and spec.seated_receiver and all(sitting):
        return True  # a wave from one seat to another, however near
    if spec.seated_actor and sitting[0] and not down[1]:
        return True
    # kissed, handed a cup where she sits or lies ("Lena is asleep on the bed. Tom kisses her.")
    return bool(spec.seated_receiver and (sitting[1] or _lying(states[1])) and not down[0])


def _lying(state: State) -> bool:
    return state.seated is not None and state.seated.kind == "lie"


def _head_xy(body, state: State) -> np.ndarray:
    """Return the point under the head of ``body`` in ``state``, (2,) metres (one lying: far from its root)."""
    from pipeline.body.kinematics import forward_kinematics

    world = forward_kinematics(body, np.asarray(state.rotations)[None], np.asarray(state.root)[None])
    return world[0, body.joint_index("Head"), :2, 3].astype(np.float64)


#: Partners nearer than this share of an interaction's own distance step apart into it (a wave at
#: someone an arm's length away); farther, it is done from where they are (a wave at someone 1.2 m
#: off, the clip's 1.35 m: walking round to the front of them to wave was what a viewer saw).
AFAR_SHARE = 0.75


def seen_from_afar(scene, spec, states) -> bool:
    """Return whether an interaction that carries (``spec.carries_m``: a wave) is done from where the
    partners are: farther apart than ``AFAR_SHARE`` of its own distance, within ``carries_m``, and in
    sight of each other (``generators.in_sight``), seated or standing.

    Parameters
    ----------
    scene : SceneGrid
    spec : InteractionSpec
    states : (State, State)
    """
    from pipeline.motion.generators import in_sight

    apart = float(np.linalg.norm(np.asarray(states[0].xy) - np.asarray(states[1].xy)))
    if not spec.carries_m or not AFAR_SHARE * spec.distance_m < apart <= spec.carries_m:
        return False
    return bool(in_sight(scene, np.asarray(states[0].xy)[None], states[1].xy)[0])


def _afar_spot(scene, state: State, other: State) -> np.ndarray:
    """Return where one waves (bows) from afar, (2,) metres: where it stands; one still outside beyond a
    doorway (an entrance: "comes in and waves at her") first comes into the room past the doorway's front,
    ``WAY_IN_M`` towards the other (at most half the way)."""
    from pipeline.motion.generators import WAY_IN_M, out_of_sight

    xy = np.asarray(state.xy, dtype=np.float64)
    if not out_of_sight(scene, xy)[0]:
        return xy
    front = scene.walkable.nearest_walkable(xy[None])[0]
    toward = np.asarray(other.xy, dtype=np.float64) - front
    distance = float(np.linalg.norm(toward))
    inside = front + toward / max(distance, 1e-9) * min(WAY_IN_M, 0.5 * distance)
    return scene.walkable.nearest_walkable(inside[None])[0]


def _spot(scene, bodies, seated: State, distance_m: float) -> np.ndarray:
    """Return where a standing partner stands to face a seated one, (2,) metres (``approach_free``'s test)."""
    from pipeline.motion.generators import approach_free

    free = approach_free(scene, bodies, seated)
    facing = np.asarray(seated.facing, dtype=np.float64)
    heading = float(np.arctan2(facing[1], facing[0]))
    spots = np.array([seated.xy + share * distance_m * np.array([np.cos(heading + turn), np.sin(heading + turn)])
                      for turn in SEATED_TURNS for share in SEATED_DISTANCE_SHARE])
    ok = free(spots)
    return spots[int(np.argmax(ok))] if ok.any() else scene.walkable.nearest_walkable(spots[:1])[0]


def _placed(points, xy, toward) -> np.ndarray:
    """Return body points (n, 3) of a body standing at the origin facing -Y, moved to ``xy`` (2,) facing ``toward`` (2,)."""
    from pipeline.motion.pose import yaw_of

    yaw = float(yaw_of(np.asarray(toward, dtype=np.float64) - xy))
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([c * points[:, 0] - s * points[:, 1] + xy[0], s * points[:, 0] + c * points[:, 1] + xy[1],
                            points[:, 2]])


def _reach_spot(scene, bodies, seated: State) -> np.ndarray:
    """Return where a standing actor stands to bend over a sitting or lying receiver, (2,) metres.

    Candidates lie ``REACH_DISTANCES_M`` from the point under the seated head, turned
    ``REACH_TURNS`` from the way the seat faces (lying: ``LYING_REACH_*``, beside the head); a free one (walkable; the actor's legs clear
    of the seated legs by ``LEG_CLEARANCE_M``; its body out of the scene by
    ``SCENE_CLEARANCE_M``) nearest the head wins. None free: the nearest walkable point to
    the first candidate (the contact check then reports what is missed).

    Parameters
    ----------
    scene : SceneGrid
    bodies : (BodyModel, BodyModel)
        The standing actor's and the seated receiver's.
    seated : State
        The receiver's last frame (seated).
    """
    from pipeline.body.kinematics import forward_kinematics
    from pipeline.body.skinning import skin
    from pipeline.motion.generators import standing_state

    def points(body, state):
        world = forward_kinematics(body, np.asarray(state.rotations)[None], np.asarray(state.root)[None])
        return np.concatenate([skin(body, world, "markers")[0], skin(body, world, "proxy")[0]]).astype(np.float64)

    down = points(bodies[1], seated)
    lap = down[down[:, 2] < LAP_TOP_M, :2]
    head = _head_xy(bodies[1], seated)
    standing = points(bodies[0], standing_state(bodies[0], np.zeros(2), 0.0))
    facing = np.asarray(seated.facing, dtype=np.float64)
    heading = float(np.arctan2(facing[1], facing[0]))
    lying = _lying(seated)
    turns, distances = (LYING_REACH_TURNS, LYING_REACH_DISTANCES_M) if lying else (REACH_TURNS, REACH_DISTANCES_M)
    best, spot = np.inf, None
    for turn in turns:
        for distance in distances:
            xy = head + distance * np.array([np.cos(heading + turn), np.sin(heading + turn)])
            cost = distance + REACH_TURN_COST_M * abs(abs(turn) - np.pi / 2 * lying)
            if cost >= best or not scene.walkable.is_walkable(xy[None])[0]:
                continue
            body = _placed(standing, xy, head)
            legs = body[body[:, 2] < LEGS_TOP_M, :2]
            if np.linalg.norm(legs[:, None] - lap[None], axis=-1).min() < LEG_CLEARANCE_M:
                continue
            if scene.sdf.query(body[body[:, 2] > APPROACH_ANKLE_M]).min() < SCENE_CLEARANCE_M:
                continue
            best, spot = cost, xy
    if spot is None:
        first = head + distances[0] * np.array([np.cos(heading + turns[0]), np.sin(heading + turns[0])])
        return scene.walkable.nearest_walkable(first[None])[0]
    return spot


def touching_sides(touches, person: int) -> tuple:
    """Return the sides ("Left"/"Right") of ``person``'s (0 or 1) hands that a contact names: its own
    touching palms and the palms the other touches."""
    own = (touch.side for touch in touches if touch.person == person and touch.limb == "palm")
    taken = (touch.target.split(":")[1] for touch in touches
             if touch.person != person and touch.target.startswith("palm:"))
    return tuple(dict.fromkeys([*own, *taken]))


def _bend_into_reach(people, touches, bender: int = 0, unknowns=("bend",)) -> None:
    """Bend the standing partner (``bender``: 0 A, 1 B) over the seated one until each of its hands
    that a contact names can reach where its arm is sent (:func:`touching_sides`); seated beside
    the other, ``unknowns`` are its sideways and forward lean and chest turn
    (:data:`pipeline.motion.seated_beside.REACH_UNKNOWNS`); over one lying, its knees and hips help
    (:data:`pipeline.motion.interaction.LYING_BEND_LIMITS`).

    Per such hand, the goal is its reach targets blended by their weights (as
    :func:`pipeline.motion.interaction.solve_arms` blends them); where it lies farther from the
    shoulder than ``SEATED_ARM_REACH`` of the arm's length, it bends: in proportion to how much
    is missing on each frame (the trunk pass unbent), solved on the frame that misses most
    (:func:`pipeline.motion.interaction.bend_over`).
    """
    from pipeline.motion.interaction import BEND_LIMITS, LYING_BEND_LIMITS, PoseContext, arm_length, bend_over

    a, b = people[bender], people[1 - bender]
    lying = getattr(b, "lying", False)
    unknowns, limits = ((*unknowns, "dip", "advance"), LYING_BEND_LIMITS) if lying else (unknowns, BEND_LIMITS)
    for side in touching_sides(touches, bender):
        reach = SEATED_ARM_REACH * arm_length(a.body, side)

        def missing(ctx, side=side, reach=reach):
            total = sum(weight for _, weight, _, _ in a.arms[side])
            goal = sum(weight[:, None] * target(ctx) for target, weight, _, _ in a.arms[side])
            goal = goal / np.maximum(total, 1e-9)[:, None]
            far = np.linalg.norm(goal - ctx.joint(a, f"{side}Arm"), axis=1) - reach
            return np.clip(total, 0.0, 1.0) * np.maximum(far, 0.0)
        need = missing(PoseContext([a, b], [a.trunk(), b.trunk()]))
        if need.max() < 0.003:
            continue
        frame = int(np.argmax(need))
        bend_over(a, b, lambda ctx, frame=frame, missing=missing: missing(ctx)[frame:frame + 1], need / need.max(),
                  unknowns, limits=limits)


def seated_interaction(tasks, states, frames, scene, bodies, rng, match):
    """Return both partners' clips of an interaction with one or both partners seated (or down).

    Arguments and return as :func:`pipeline.motion.generators.interaction`; ``match`` is the
    library match (:func:`plays_seated` or :func:`seen_from_afar` holds). Whoever stands walks to face the seated one
    (:func:`_spot`; :func:`_reach_spot` when it touches a seated receiver); two seated
    partners stay where they are (side by side, touching: :func:`pipeline.motion.seated_beside.play_beside`). The choreography runs in the world: a seated partner is a
    :class:`pipeline.motion.interaction.Following` of its held pose, a standing one a
    :class:`pipeline.motion.interaction.Person` on its planted feet, bending over a seated
    receiver to reach it. The declared contacts are enforced, and their worst error and palm
    angle recorded in the interaction clip's check. One :func:`seen_from_afar` (a wave across the
    room) is played where both are: whoever stands only turns to face the other.
    """
    from dataclasses import replace

    from pipeline.motion.generators import _joined, blend_in, linger, one_way, step_to
    from pipeline.motion.interaction import (_SCRIPTS, BLEND_FRAMES, Following, Person, PoseContext, contact_errors,
                                             declared_contacts, enforce_contacts, palm_angles, palm_faces, solve_arms,
                                             steady_on_thigh)
    from pipeline.motion.pose import facing_of, rig_for, yaw_of
    from pipeline.motion.seated_beside import beside_touches, partner_side, play_beside, sits_beside
    from pipeline.motion.upper import shoulder_girdle

    fps = tasks[0].fps
    afar = seen_from_afar(scene, match.spec, states)
    spec = replace(match.spec, mutual=not one_way(tasks, match.spec))  # a wave at a seated B: B nods
    seated = [state.seated is not None for state in states]
    beside = spec.seated_beside and sits_beside(states)
    near = partner_side(states) if beside else None
    touches = beside_touches(spec, near) if beside else spec.touches
    touching = not spec.seated_ok and bool(touches)
    frames_n = int(round(spec.duration_s / match.tempo * fps))
    steps, where = [None, None], [None, None]
    for k in range(2):
        if seated[k]:
            where[k] = (states[k].xy, float(yaw_of(states[k].facing)))
        else:
            other = states[1 - k]
            xy = (_afar_spot(scene, states[k], other) if afar  # turns to face where it stands
                  else _reach_spot(scene, (bodies[k], bodies[1 - k]), other) if touching
                  else _spot(scene, (bodies[1 - k], bodies[k]), other, spec.distance_m))
            yaw = float(yaw_of((_head_xy(bodies[1 - k], other) if touching and _lying(other) else other.xy) - xy))
            steps[k] = step_to(bodies[k], scene, states[k], xy, yaw, fps, rng, tasks[k].where, speed_mps=None)
            where[k] = (xy, yaw)
    ready = [frames[k] + (steps[k].frames if steps[k] is not None else 0) for k in range(2)]
    arrive = max(ready)
    people = []
    for k in range(2):
        if seated[k]:
            held = np.repeat(np.asarray(states[k].rotations, dtype=np.float64)[None], frames_n, axis=0)
            root = np.repeat(np.asarray(states[k].root, dtype=np.float64)[None], frames_n, axis=0)
            people.append(Following(bodies[k], held, root, where[k][1], fps, rng, lying=_lying(states[k])))
        else:
            person = Person(bodies[k], where[k][0], where[k][1], frames_n, fps, rng)
            person.feet = np.asarray(steps[k].end_state.feet, dtype=np.float64)
            people.append(person)
    if beside:
        key = play_beside(people, spec, touches, near, match.intensity)
    else:
        bender = 1 if seated[0] else 0  # who stands bends over the seated one
        upright = people[bender].curves["lean"].copy()
        key = _SCRIPTS[spec.name](people[0], people[1], people[0].t, frames_n / fps, match.intensity, spec, rng)
        key = int(np.clip(key if isinstance(key, (int, np.integer)) else round(key * fps), 0, frames_n - 1))
        if touching:
            _bend_into_reach(people, touches, bender)
            steady_on_thigh(people[bender], people[bender].curves["lean"] - upright)
    trunks = [person.trunk() for person in people]
    ctx = PoseContext(people, trunks)
    faces = palm_faces(touches, people) if touching else None
    for _ in range(2):
        ctx.update(solve_arms(people, ctx, trunks, faces))
    contacts = declared_contacts(touches, people, key) if touching else []
    rotations, roots = [np.array(pose[0]) for pose in ctx.poses], [np.array(pose[1]) for pose in ctx.poses]
    lasts = [steps[k].end_state if steps[k] is not None else states[k] for k in range(2)]
    for k in range(2):
        blend_in(lasts[k], rotations[k], roots[k], BLEND_FRAMES)
        if not seated[k]:
            rotations[k] = rig_for(bodies[k]).solve_legs(rotations[k], roots[k], people[k].foot_placement())
        if touching:
            rotations[k] = shoulder_girdle(bodies[k], rotations[k], roots[k])
    if touching:
        rotations = enforce_contacts(bodies, rotations, roots, contacts)
    errors = contact_errors(bodies, rotations, roots, contacts)
    angles = palm_angles(bodies, rotations, roots, contacts)
    clips = ([], [])
    for k in range(2):
        end = State(rotations[k][-1].astype(np.float32), roots[k][-1].astype(np.float32),
                    facing_of(where[k][1]) if not seated[k] else states[k].facing, lasts[k].feet, states[k].seated)
        check = {"kind": "interaction", "frame": key, "order_index": tasks[k].index, "interaction": spec.name,
                 "similarity": round(match.similarity, 4), "partner": tasks[1 - k].character, "role": "AB"[k],
                 "scene_aware": True, "contact_error_m": round(max(errors), 4) if errors else 0.0,
                 "palm_angle_deg": round(max(angles), 1) if angles else 0.0, "seated": seated[k]}
        lead = [linger(bodies[k], states[k], arrive - ready[k], fps, rng)]
        lead += [steps[k]] if steps[k] is not None else []
        parts = [part for part in lead if part is not None]
        if parts:
            clips[k].append(_joined(parts, tasks[k], "locomotion"))
        clips[k].append(Motion(fps, roots[k], rotations[k], [Segment(tasks[k].index, "interaction", 0, frames_n)],
                               end_state=end, checks=[check]))
    return clips
