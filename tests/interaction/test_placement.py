"""The torch placement model against the numpy body code, and when refinement stops.

The torch FK chains only the refined joints and skins from their anchors (issue #6's speed
work); it must still be the linear blend skinning of the whole skeleton that
``pipeline.body`` computes.
"""
import numpy as np
import pytest
import torch

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply
from pipeline.body.skinning import skin
from pipeline.motion import placement
from pipeline.motion.interaction import choreograph
from pipeline.motion.interaction_library import LIBRARY

from bench.scenarios.presets import preset_grid


@pytest.fixture(scope="module")
def bodies():
    return build_body(0.0, 1), build_body(1.0, 2)


def spec(name):
    return next(s for s in LIBRARY if s.name == name)


def posed_numpy(body, choreo, person, frames, centre, heading, offsets):
    """World transforms (F, J, 4, 4) of one person: offsets (F, R, 3) on the refined joints, then placed."""
    local = np.array(choreo.rotations[person][frames], dtype=np.float64)
    refined = [body.joint_index(n) for n in placement.REFINED_JOINTS]
    local[:, refined] = quat_multiply(local[:, refined], axis_angle_to_quat(offsets))
    turn = np.array([np.cos(heading / 2), 0.0, 0.0, np.sin(heading / 2)])
    local[:, 0] = quat_multiply(np.broadcast_to(turn, local[:, 0].shape), local[:, 0])
    c, s = np.cos(heading), np.sin(heading)
    root = np.array(choreo.roots[person][frames], dtype=np.float64)
    root[:, :2] = root[:, :2] @ np.array([[c, -s], [s, c]]).T + centre
    return forward_kinematics(body, local, root)


@pytest.mark.parametrize("name", ["hug", "dance"])
def test_anchor_model_is_the_whole_skeleton_skinned(name, bodies):
    choreo = choreograph(spec(name), bodies, 1.0, 1.0, 30.0, np.random.default_rng(0))
    frames = np.arange(0, choreo.frames, 7)
    model = placement._PairModel(bodies, choreo, placement._Field(preset_grid("living_room").sdf), frames)
    rng = np.random.default_rng(1)
    centre, heading = np.array([0.4, -0.3]), 0.7
    for person, body in enumerate(bodies):
        offsets = rng.normal(0.0, 0.2, (len(frames), len(placement.REFINED_JOINTS), 3))
        r, p = model.pose(person, torch.tensor(centre, dtype=torch.float32), torch.tensor(heading),
                          torch.tensor(offsets, dtype=torch.float32))
        world = posed_numpy(body, choreo, person, frames, centre, heading, offsets)
        for which in ("markers", "proxy"):
            assert np.allclose(model.points(person, r, p, which).numpy(), skin(body, world, which), atol=2e-5)
        joints = model.joints(person, r, p).numpy()
        for side, (wrist, knuckle) in model.palm_joints.items():
            expected = 0.5 * (world[:, body.joint_index(f"{side}Hand"), :3, 3]
                              + world[:, body.joint_index(f"{side}HandMiddle1"), :3, 3])
            assert np.allclose(0.5 * (joints[:, wrist] + joints[:, knuckle]), expected, atol=2e-5)


def test_capsule_depth_matches_point_to_segment_distances(bodies):
    choreo = choreograph(spec("hug"), bodies, 1.0, 1.0, 30.0, np.random.default_rng(0))
    frames = np.arange(0, choreo.frames, 10)
    model = placement._PairModel(bodies, choreo, placement._Field(preset_grid("living_room").sdf), frames)
    zero, heading = torch.zeros(2), torch.tensor(0.0)
    points = model.points(0, *model.pose(0, zero, heading), "proxy")
    joints = model.joints(1, *model.pose(1, zero, heading))
    got = float(model.capsule_penetration(points, joints, 1))
    start, end, fractions = (t.numpy() for t in model.capsule_table)
    j, x = joints.numpy().astype(np.float64), points.numpy().astype(np.float64)
    a = j[:, start] + fractions[:, 0, None] * (j[:, end] - j[:, start])
    b = j[:, start] + fractions[:, 1, None] * (j[:, end] - j[:, start])
    ab = b - a
    rel = x[:, :, None] - a[:, None]
    u = np.clip((rel * ab[:, None]).sum(-1) / (ab * ab).sum(-1)[:, None], 0, 1)
    distance = np.linalg.norm(rel - u[..., None] * ab[:, None], axis=-1)
    expected = (np.maximum(model.radii[1].numpy()[None, None] - distance, 0) ** 2).sum()
    assert expected > 1e-4  # the hug's bodies do overlap the capsules
    assert got == pytest.approx(expected, rel=1e-3)


def test_refinement_stops_at_once_when_nothing_penetrates(bodies):
    # Waving in the open middle of the living room: the clean motion is already fine.
    grid = preset_grid("living_room")
    choreo = choreograph(spec("wave"), bodies, 1.0, 1.0, 30.0, np.random.default_rng(0))
    result = placement.place(bodies, choreo, grid, np.array([0.0, -1.2]), np.array([1.1, -1.2]))
    assert placement.violation(result.losses) < placement.CONVERGED_LOSS
    assert all(np.abs(o).max() == 0.0 for o in result.offsets)


def test_refinement_runs_when_the_scene_is_in_the_way(bodies):
    # Hugging with A's back against the sofa's front (y 1.57): the search and the refinement must move
    # arms or the pair.
    grid = preset_grid("living_room")
    choreo = choreograph(spec("hug"), bodies, 1.0, 1.0, 30.0, np.random.default_rng(0))
    xy_a, xy_b = np.array([0.0, 1.7]), np.array([0.0, 0.0])
    start, heading = placement.natural_placement(choreo, xy_a, xy_b)
    problem = placement._Problem(bodies, choreo, placement._Field(grid.sdf), start, heading)
    zeros = [torch.zeros((placement.BASIS, len(placement.REFINED_JOINTS), 3)) for _ in range(2)]
    with torch.no_grad():
        _, before = problem.losses(placement._f32(start), torch.tensor(float(heading)), zeros)
    assert placement.violation(before) >= placement.CONVERGED_LOSS
    result = placement.place(bodies, choreo, grid, xy_a, xy_b)
    assert placement.violation(result.losses) < placement.CONVERGED_LOSS < placement.violation(before)
    # Arms refined or the pair moved (since the preset grid bakes walls like the scene module, the
    # rigid search alone clears the sofa here).
    moved = np.linalg.norm(result.centre - start) + abs(result.heading - heading)
    assert max(np.abs(o).max() for o in result.offsets) > 0.0 or moved > 0.05


def test_twirl_turns_the_partner_once_on_stepping_feet_under_the_joined_hands():
    from pipeline.body.kinematics import heading
    from pipeline.motion.interaction_library import BY_NAME

    bodies = (build_body(0.0, 1), build_body(1.0, 2))
    choreo = choreograph(BY_NAME["twirl"], bodies, 1.0, 1.0, 30.0, np.random.default_rng(0))
    assert choreo.foot_paths[0] is None  # A stands; B steps round
    anchors, lift = choreo.foot_paths[1]
    world = forward_kinematics(bodies[1], choreo.rotations[1], choreo.roots[1])
    facing = heading(bodies[1], world)
    turned = np.unwrap(np.arctan2(facing[:, 1], facing[:, 0]))
    assert abs(turned[-1] - turned[0] - 2 * np.pi) < 0.15 and np.ptp(turned) > 1.9 * np.pi
    moving = np.linalg.norm(np.diff(anchors[..., :2], axis=0), axis=-1) > 1e-6  # (T - 1, 2)
    assert moving[:, 0].any() and moving[:, 1].any() and not (moving[:, 0] & moving[:, 1]).any()
    assert lift.max() <= 0.05 and np.all(lift[1:][~moving] == 0.0)  # a foot lifts only while it steps
    assert np.allclose(anchors[-1, :, :2], anchors[0, :, :2], atol=0.02)  # a whole turn ends where it began
    (contact,) = choreo.contacts
    assert (contact.person, contact.side, contact.target) == (0, "Right", "palm:Left")
    assert contact.frames[0] < choreo.key_frame < contact.frames[-1]
