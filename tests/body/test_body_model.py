import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics, local_from_world, rest_pose
from pipeline.body.model import build_body, sanitize_joint_name
from pipeline.body.quaternion import axis_angle_to_quat, matrix_to_quat, quat_multiply, quat_rotate, quat_to_matrix
from pipeline.body.skinning import skin
from pipeline.errors import CastError

from body_poses import random_pose


def test_mixamo_skeleton_with_hands(male):
    assert male.joint_count == 52
    assert male.joint_names[0] == "mixamorig:Hips" and male.parents[0] == -1
    assert all(male.parents[j] < j for j in range(1, 52))
    for side in ("Left", "Right"):
        fingers = [n for n in male.joint_names if n.startswith(f"mixamorig:{side}Hand") and n[-1].isdigit()]
        assert len(fingers) == 15
    assert all(":" not in t and "." not in t and "-" not in t for t in male.joint_tokens)
    assert sanitize_joint_name("pelvis.L-x:y") == "pelvis_L_x_y"
    assert male.joint_paths[2] == "mixamorig_Hips/mixamorig_LeftUpLeg/mixamorig_LeftLeg"


def test_arrays_shapes_and_frame(male):
    assert male.rest_vertices.shape == (13718, 3) and male.rest_vertices.dtype == np.float32
    assert male.proxy_vertices.shape == (369, 3)
    assert male.faces.max() < 13718 and male.proxy_faces.max() < 369
    np.testing.assert_allclose(male.skin_weights.sum(axis=1), 1.0, atol=1e-5)
    assert male.skin_indices.shape[1] <= 9
    # Soles on the floor, faces -Y (nose in front of the ears), +X is the left.
    assert abs(male.rest_vertices[:, 2].min()) < 1e-6
    left_hand = male.bind_transforms[male.joint_index("LeftHand"), :3, 3]
    assert left_hand[0] > 0.3
    assert not male.rest_vertices.flags.writeable


def test_bodies_are_plausible_and_different(male, female):
    assert 1.55 < male.height_m < 2.0 and 1.45 < female.height_m < 1.85
    other = build_body(0.0, 99)
    assert abs(other.height_m - male.height_m) > 0.005 or other.phenotype != male.phenotype
    assert np.abs(other.rest_vertices - male.rest_vertices).max() > 0.02
    assert np.abs(female.rest_vertices - male.rest_vertices).max() > 0.05


def test_deterministic_cached_and_overridable(male):
    assert build_body(0.0, 11) is male
    tall = build_body(0.0, 11, {"stature_m": 1.95, "weight": 0.8})
    assert abs(tall.height_m - 1.95) < 0.01 and tall.phenotype["weight"] == 0.8
    with pytest.raises(CastError):
        build_body(1.5, 0)
    with pytest.raises(CastError):
        build_body(0.0, 0, {"wings": 2})


def test_quaternions_round_trip():
    rng = np.random.default_rng(0)
    q = axis_angle_to_quat(rng.normal(0, 1.5, (200, 3)))
    np.testing.assert_allclose(matrix_to_quat(quat_to_matrix(q)), q * np.sign(q[:, :1]), atol=1e-9)
    v = rng.normal(size=(200, 3))
    np.testing.assert_allclose(quat_rotate(q, v), np.einsum("nij,nj->ni", quat_to_matrix(q), v), atol=1e-12)
    np.testing.assert_allclose(quat_to_matrix(quat_multiply(q, q)), quat_to_matrix(q) @ quat_to_matrix(q), atol=1e-12)


def test_rest_pose_reproduces_bind(male):
    rotations, root = rest_pose(male, 2)
    world = forward_kinematics(male, rotations, root)
    np.testing.assert_allclose(world, np.broadcast_to(male.bind_transforms, world.shape), atol=1e-6)
    np.testing.assert_allclose(skin(male, world)[1], male.rest_vertices, atol=1e-5)


def test_local_from_world_inverts_fk(female):
    rotations, root = random_pose(female, 5, seed=3)
    world = forward_kinematics(female, rotations, root)
    again = forward_kinematics(female, *local_from_world(female, world))
    np.testing.assert_allclose(again, world, atol=1e-9)


def test_skin_subsets_match_full_mesh(male):
    world = forward_kinematics(male, *random_pose(male, 3, seed=4))
    full = skin(male, world)
    np.testing.assert_allclose(skin(male, world, "markers"), full[:, male.marker_vertices], atol=1e-6)
    np.testing.assert_allclose(skin(male, world, [5, 500, 5000]), full[:, [5, 500, 5000]], atol=1e-6)
    assert skin(male, world, "proxy").shape == (3, 369, 3)


def test_disk_cache_returns_the_same_body_and_survives_a_corrupt_entry(tmp_path, monkeypatch):
    import dataclasses

    from pipeline.body import disk_cache
    from pipeline.body.model import _build_body_cached, build_body

    monkeypatch.setattr(disk_cache, "cache_folder", lambda: tmp_path)
    _build_body_cached.cache_clear()
    built = build_body(1.0, 5, {"age": 0.4})
    (entry,) = tmp_path.glob("*.npz")
    _build_body_cached.cache_clear()
    loaded = build_body(1.0, 5, {"age": 0.4})
    assert loaded is not built
    for field in dataclasses.fields(built):
        ours, theirs = getattr(built, field.name), getattr(loaded, field.name)
        if isinstance(ours, np.ndarray):
            assert ours.dtype == theirs.dtype and np.array_equal(ours, theirs) and not theirs.flags.writeable
        else:
            assert ours == theirs, field.name
    assert disk_cache.body_key(1.0, 5, '{"age": 0.4}') != disk_cache.body_key(1.0, 6, '{"age": 0.4}')
    entry.write_bytes(b"not a cache entry")
    _build_body_cached.cache_clear()
    rebuilt = build_body(1.0, 5, {"age": 0.4})
    assert np.array_equal(rebuilt.rest_vertices, built.rest_vertices)
    assert disk_cache.load_body(entry.stem, type(built)) is not None  # rewritten
    _build_body_cached.cache_clear()
