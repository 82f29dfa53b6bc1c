import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdShade, UsdSkel, UsdValidation

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import MARKER_NAMES
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply, quat_to_matrix
from pipeline.body.regions import REGION_NAMES
from pipeline.cast.build import DEFAULT_CAST, build_cast_layer, cast_characters
from pipeline.cast.retarget import canonical_joint_name, retarget
from pipeline.errors import CastError
from pipeline.usdio.skel import read_animation


def test_cast_layer_passes_usd_validation(cast_stage):
    errors = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators()).Validate(cast_stage)
    assert not errors, [(e.GetName(), e.GetMessage()) for e in errors]


def test_prim_namespace(cast_stage):
    for name in DEFAULT_CAST:
        root = cast_stage.GetPrimAtPath(f"/Shot/Cast/{name}")
        assert root.IsA(UsdSkel.Root) and root.HasAPI("CrafterCharacterAPI")
        skeleton = UsdSkel.Skeleton(root.GetChild("Skel"))
        assert len(skeleton.GetJointsAttr().Get()) == 52
        assert skeleton.GetJointNamesAttr().Get()[0] == "mixamorig:Hips"
        assert not UsdGeom.Xformable(skeleton).GetOrderedXformOps()
        assert UsdSkel.BindingAPI(skeleton.GetPrim()).GetAnimationSourceRel().GetTargets() == [Sdf.Path(f"/Shot/Cast/{name}/Anim")]
        markers = UsdGeom.Points(root.GetChild("Markers"))
        assert len(markers.GetPointsAttr().Get()) == 67 and markers.GetPurposeAttr().Get() == "guide"
        assert list(markers.GetPrim().GetAttribute("crafter:markerNames").Get()) == list(MARKER_NAMES)
        proxy = UsdGeom.Mesh(root.GetChild("Proxy"))
        assert len(proxy.GetPointsAttr().Get()) == 369 and proxy.GetPurposeAttr().Get() == "guide"
        body = UsdGeom.Mesh(root.GetChild("Body"))
        assert UsdSkel.BindingAPI(body.GetPrim()).GetJointIndicesPrimvar().GetElementSize() >= 4
    assert cast_stage.GetPrimAtPath("/Shot/Cast/Amy").GetAttribute("crafter:gender").Get() == "female"


def test_dressed_looks(cast_stage):
    characters = cast_characters(DEFAULT_CAST, 0)
    for character in characters:
        body = UsdGeom.Mesh(cast_stage.GetPrimAtPath(f"/Shot/Cast/{character.name}/Body"))
        subsets = UsdShade.MaterialBindingAPI(body.GetPrim()).GetMaterialBindSubsets()
        assert sorted(s.GetPrim().GetName() for s in subsets) == sorted(REGION_NAMES)
        counts = {s.GetPrim().GetName(): len(s.GetIndicesAttr().Get()) for s in subsets}
        assert sum(counts.values()) == len(character.body.faces)
        # Clothes cover most of the body's surface; skin shows on the face, neck and hands.
        triangles = character.body.rest_vertices[character.body.faces].astype(float)
        area = np.linalg.norm(np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]), axis=1)
        share = {name: area[character.body.face_regions == i].sum() / area.sum() for i, name in enumerate(REGION_NAMES)}
        assert share["shirt"] + share["trousers"] + share["shoes"] > 0.6, share
        assert 0.02 < share["hair"] < 0.1 and share["skin"] < 0.35, share
        for subset in subsets:
            material, _ = UsdShade.MaterialBindingAPI(subset.GetPrim()).ComputeBoundMaterial()
            shader = material.ComputeSurfaceSource()[0]
            colour = shader.GetInput("diffuseColor").Get()
            assert tuple(round(c, 5) for c in colour) == tuple(round(c, 5) for c in character.palette[subset.GetPrim().GetName()])
    assert characters[0].palette != characters[1].palette


def test_deterministic_bytes(cast_layer):
    assert build_cast_layer(DEFAULT_CAST, 0).ExportToString() == cast_layer.ExportToString()
    assert build_cast_layer(DEFAULT_CAST, 1).ExportToString() != cast_layer.ExportToString()


def test_rest_animation_reads_back(cast_stage):
    body = cast_characters(DEFAULT_CAST, 0)[0].body
    rotations, root, times = read_animation(cast_stage, "Jack")
    assert np.isnan(times).all() and rotations.shape == (1, 52, 4)
    np.testing.assert_allclose(forward_kinematics(body, rotations, root)[0], body.bind_transforms, atol=1e-5)


def test_bad_cast_is_a_cast_error():
    with pytest.raises(CastError):
        build_cast_layer({"Jack": "robot"}, 0)
    with pytest.raises(CastError):
        build_cast_layer({"Jack": 0.0}, 0, {"Bob": {}})
    with pytest.raises(CastError):
        build_cast_layer({"Jack Smith": 0.0}, 0)


def _world_rotations(parents, local):
    world = np.empty_like(local)
    for joint in range(local.shape[1]):
        world[:, joint] = local[:, joint] if joint == 0 else world[:, parents[joint]] @ local[:, joint]
    return world


def test_retarget_onto_a_renamed_skeleton_with_other_bone_axes():
    jack, amy = (c.body for c in cast_characters(DEFAULT_CAST, 0))
    rng = np.random.default_rng(2)
    rotations = quat_multiply(jack.rest_local_rotations, axis_angle_to_quat(rng.normal(0, 0.3, (3, 52, 3))))
    root = jack.bind_transforms[0, :3, 3] + rng.normal(0, 0.3, (3, 3))
    # Amy's skeleton with other names (no namespace) and each bone's axes turned by its own twist.
    twist = quat_to_matrix(axis_angle_to_quat(rng.normal(0, 0.5, (52, 3))))
    rest_world = amy.bind_transforms.copy()
    rest_world[:, :3, :3] = rest_world[:, :3, :3] @ twist
    rest_local = rest_world.copy()
    rest_local[1:] = np.linalg.inv(rest_world[amy.parents[1:]]) @ rest_world[1:]
    target_joints = ["/".join(canonical_joint_name(p) for p in path.split("/")) for path in amy.joint_paths]
    out_rotations, out_root = retarget(jack.joint_paths, jack.rest_local_transforms, rotations, root, target_joints, rest_local)

    # Every bone turns in world space as Jack's does, relative to its own rest orientation.
    posed = _world_rotations(amy.parents, quat_to_matrix(out_rotations))
    jack_world = forward_kinematics(jack, rotations, root)[..., :3, :3]
    expected = jack_world @ np.swapaxes(jack.bind_transforms[:, :3, :3], -1, -2) @ rest_world[:, :3, :3]
    np.testing.assert_allclose(posed, expected, atol=1e-9)
    hips_ratio = amy.bind_transforms[0, 2, 3] / jack.bind_transforms[0, 2, 3]
    np.testing.assert_allclose(out_root - amy.bind_transforms[0, :3, 3], hips_ratio * (root - jack.bind_transforms[0, :3, 3]), atol=1e-9)
