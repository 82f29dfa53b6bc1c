"""Collision revision on two walkers: crossing (speed warp), head-on (detour), narrow aisle (reported)."""
from __future__ import annotations

import numpy as np
from pipeline.augment.collision import resample, revise
from pipeline.augment.timeline import Timeline
from pipeline.metrics.physical import frame_penetration
from pipeline.motion.generators import standing_state
from pipeline.motion.locomotion import walk
from pipeline.motion.pose import yaw_of
from pipeline.motion.types import Segment
from pipeline.scene.navmesh import WalkableGrid
from pipeline.seeding import seeded_rng
from tests.metrics.hhp_reference import reference_inside_cost

FPS = 30.0


def _walker(name, body, start, goal) -> Timeline:
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    state = standing_state(body, start, float(yaw_of(goal - start)))
    motion = walk(body, state, np.array([goal]), FPS, np.random.default_rng(0), speed_mps=1.1)
    frames = motion.frames
    return Timeline(name, motion.joint_rotations.astype(np.float64), motion.root_translation.astype(np.float64),
                    [Segment(0, "locomotion", 0, frames)], [{"kind": "walk", "partner": None, "text": None}],
                    [[0, frames]], [])


def _grid(width_y: float) -> WalkableGrid:
    cells = np.zeros((140, 140), bool)
    y = -3.5 + 0.05 * np.arange(140)
    cells[:, np.abs(y) <= width_y / 2] = True
    return WalkableGrid(cells, np.array([-3.5, -3.5]))


def _rng(name, index):
    return seeded_rng(0, "collision", name, index)


def test_resample_slerps_between_frames():
    rotations = np.zeros((2, 1, 4))
    rotations[0, 0] = [1, 0, 0, 0]
    rotations[1, 0] = [np.cos(0.5), np.sin(0.5), 0, 0]
    out, root = resample(rotations, np.array([[0.0, 0, 0], [1.0, 0, 0]]), [0.5])
    assert np.allclose(out[0, 0], [np.cos(0.25), np.sin(0.25), 0, 0])
    assert np.allclose(root, [[0.5, 0, 0]])


def test_crossing_walkers_are_warped_apart(bodies):
    timelines = {"A": _walker("A", bodies["A"], (-2.2, 0.0), (2.2, 0.0)),
                 "B": _walker("B", bodies["B"], (0.0, -2.2), (0.0, 2.2))}
    revised, report = revise(timelines, bodies, FPS, _grid(7.0), _rng)
    before, after = report["before"]["A-B"], report["after"]["A-B"]
    assert before["HHP"] > 0.1
    assert after["penetration_m2"] < before["penetration_m2"]
    assert after["HHP"] <= 0.05
    assert not report["remaining"]
    assert all(revised[n].frames == timelines[n].frames for n in timelines)


def test_head_on_walkers_detour_where_there_is_room(bodies):
    timelines = {"A": _walker("A", bodies["A"], (-2.2, 0.0), (2.2, 0.0)),
                 "B": _walker("B", bodies["B"], (2.2, 0.0), (-2.2, 0.0))}
    revised, report = revise(timelines, bodies, FPS, _grid(7.0), _rng)
    assert report["before"]["A-B"]["HHP"] > 0.1
    assert report["after"]["A-B"]["HHP"] <= 0.05
    assert any(r["kind"] == "detour" for r in report["revisions"])
    mover = next(r["character"] for r in report["revisions"] if r["kind"] == "detour")
    assert np.allclose(revised[mover].root[-1, :2], timelines[mover].root[-1, :2], atol=0.05)


def test_narrow_aisle_is_reported(bodies):
    timelines = {"A": _walker("A", bodies["A"], (-2.2, 0.0), (2.2, 0.0)),
                 "B": _walker("B", bodies["B"], (2.2, 0.0), (-2.2, 0.0))}
    _, report = revise(timelines, bodies, FPS, _grid(0.3), _rng)
    assert report["remaining"]
    assert report["remaining"][0]["tried"] == ["warp", "detour"]
    assert report["after"]["A-B"]["penetration_m2"] <= report["before"]["A-B"]["penetration_m2"]


def test_frame_scores_are_the_reference_hhp_of_each_frame(bodies):
    """Per-frame scores equal the reference one-way costs summed both ways, frame by frame, to the
    last bit; also on the winding-number path for open meshes."""
    from pipeline.body.kinematics import forward_kinematics
    from pipeline.body.skinning import skin

    timelines = {"A": _walker("A", bodies["A"], (-2.2, 0.0), (2.2, 0.0)),
                 "B": _walker("B", bodies["B"], (0.0, -2.2), (0.0, 2.2))}
    frames = np.arange(0, min(t.frames for t in timelines.values()), 2)
    proxies = {name: skin(bodies[name], forward_kinematics(bodies[name], t.rotations[frames], t.root[frames]), "proxy")
               for name, t in timelines.items()}
    faces_a, faces_b = bodies["A"].proxy_faces, bodies["B"].proxy_faces
    expected = np.array([reference_inside_cost(a, b, faces_b) + reference_inside_cost(b, a, faces_a)
                         for a, b in zip(proxies["A"].astype(np.float64), proxies["B"].astype(np.float64))])
    assert (expected > 0).sum() >= 5
    assert np.array_equal(frame_penetration(proxies["A"], faces_a, proxies["B"], faces_b), expected)
    assert np.array_equal(frame_penetration(proxies["A"], faces_a, proxies["B"], faces_b, closed=(False, False)), expected)
