"""An interaction one or both partners do without standing up: talking from a seat (issue 13 §4).

A partner who sits, lies, kneels or crouches keeps its pose (its body plays it held, arms,
spine and head free for the choreography); a standing partner walks to the free spot in
front of it, at the interaction's distance, and faces it. The seated state carries on into
the next orders (a later walk gets up first). Only interactions whose library entry says
``seated_ok`` are played this way.
"""

from __future__ import annotations

import numpy as np

from pipeline.motion.types import Motion, Segment, State

#: A standing partner stands this far (pelvis to pelvis) in front of a seated one, as a share of the
#: interaction's distance (the seated pelvis is set back on the seat, the knees are in between), ...
SEATED_DISTANCE_SHARE = (1.0, 0.9, 1.15, 1.3)
#: ... turned up to this much either way from straight in front of it when that spot is not free (radians).
SEATED_TURNS = np.radians([0, 25, -25, 50, -50, 75, -75])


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


def seated_interaction(tasks, states, frames, scene, bodies, rng, match):
    """Return both partners' clips of an interaction with one or both partners seated (or down).

    Arguments and return as :func:`pipeline.motion.generators.interaction`; ``match`` is the
    library match (its spec ``seated_ok``). Whoever stands walks to face the seated one
    (:func:`_spot`); two seated partners stay where they are. The choreography runs in the
    world: a seated partner is a :class:`pipeline.motion.interaction.Following` of its held
    pose, a standing one a :class:`pipeline.motion.interaction.Person` on its planted feet.
    """
    from pipeline.motion.generators import _joined, blend_in, linger, step_to
    from pipeline.motion.interaction import _SCRIPTS, BLEND_FRAMES, Following, Person, PoseContext, solve_arms
    from pipeline.motion.pose import facing_of, rig_for, yaw_of

    fps, spec = tasks[0].fps, match.spec
    seated = [state.seated is not None for state in states]
    frames_n = int(round(spec.duration_s / match.tempo * fps))
    steps, where = [None, None], [None, None]
    for k in range(2):
        if seated[k]:
            where[k] = (states[k].xy, float(yaw_of(states[k].facing)))
        else:
            other = states[1 - k]  # seated: one of the two is
            xy = _spot(scene, (bodies[1 - k], bodies[k]), other, spec.distance_m)
            yaw = float(yaw_of(other.xy - xy))
            steps[k] = step_to(bodies[k], scene, states[k], xy, yaw, fps, rng, tasks[k].where, speed_mps=None)
            where[k] = (xy, yaw)
    ready = [frames[k] + (steps[k].frames if steps[k] is not None else 0) for k in range(2)]
    arrive = max(ready)
    people = []
    for k in range(2):
        if seated[k]:
            held = np.repeat(np.asarray(states[k].rotations, dtype=np.float64)[None], frames_n, axis=0)
            root = np.repeat(np.asarray(states[k].root, dtype=np.float64)[None], frames_n, axis=0)
            people.append(Following(bodies[k], held, root, where[k][1], fps, rng))
        else:
            person = Person(bodies[k], where[k][0], where[k][1], frames_n, fps, rng)
            person.feet = np.asarray(steps[k].end_state.feet, dtype=np.float64)
            people.append(person)
    key = _SCRIPTS[spec.name](people[0], people[1], people[0].t, frames_n / fps, match.intensity, spec, rng)
    key = int(np.clip(key if isinstance(key, (int, np.integer)) else round(key * fps), 0, frames_n - 1))
    trunks = [person.trunk() for person in people]
    ctx = PoseContext(people, trunks)
    for _ in range(2):
        ctx.update(solve_arms(people, ctx, trunks))
    clips = ([], [])
    for k in range(2):
        rotations, root = (np.array(a) for a in ctx.poses[k])
        last = steps[k].end_state if steps[k] is not None else states[k]
        blend_in(last, rotations, root, BLEND_FRAMES)
        if not seated[k]:
            rotations = rig_for(bodies[k]).solve_legs(rotations, root, people[k].foot_placement())
        end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32),
                    facing_of(where[k][1]) if not seated[k] else states[k].facing, last.feet, states[k].seated)
        check = {"kind": "interaction", "frame": key, "order_index": tasks[k].index, "interaction": spec.name,
                 "similarity": round(match.similarity, 4), "partner": tasks[1 - k].character, "role": "AB"[k],
                 "scene_aware": True, "contact_error_m": 0.0, "palm_angle_deg": 0.0, "seated": seated[k]}
        lead = [linger(bodies[k], states[k], arrive - ready[k], fps, rng)]
        lead += [steps[k]] if steps[k] is not None else []
        parts = [part for part in lead if part is not None]
        if parts:
            clips[k].append(_joined(parts, tasks[k], "locomotion"))
        clips[k].append(Motion(fps, root, rotations, [Segment(tasks[k].index, "interaction", 0, frames_n)],
                               end_state=end, checks=[check]))
    return clips
