import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdShade, UsdSkel, UsdValidation

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import MARKER_NAMES
from pipeline.body.regions import REGION_NAMES
from pipeline.body.skinning import skin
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
        # Clothes cover most of the body; skin shows on the face and hands.
        assert counts["shirt"] + counts["trousers"] > 0.3 * len(character.body.faces)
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


def test_retarget_onto_a_renamed_t_posed_skeleton():
    jack, amy = (c.body for c in cast_characters(DEFAULT_CAST, 0))
    rng = np.random.default_rng(2)
    from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply

    rotations = quat_multiply(jack.rest_local_rotations, axis_angle_to_quat(rng.normal(0, 0.3, (3, 52, 3))))
    root = jack.bind_transforms[0, :3, 3] + rng.normal(0, 0.3, (3, 3))
    # A target with other names ("Hips", no namespace), another body and rotated rest axes.
    twist = axis_angle_to_quat(rng.normal(0, 0.5, (52, 3)))
    from pipeline.body.quaternion import quat_to_matrix
    target_rest = amy.rest_local_transforms.copy()
    target_rest[:, :3, :3] = target_rest[:, :3, :3] @ quat_to_matrix(twist)
    # Children keep their world offsets: undo each parent's twist on the child offsets.
    for joint in range(1, 52):
        parent = amy.parents[joint]
        target_rest[joint, :3, 3] = quat_to_matrix(twist[parent]).T @ amy.rest_local_transforms[joint, :3, 3]
        target_rest[joint, :3, :3] = quat_to_matrix(twist[parent]).T @ target_rest[joint, :3, :3]
    target_joints = ["/".join(canonical_joint_name(p) for p in path.split("/")) for path in amy.joint_paths]
    out_rotations, out_root = retarget(jack.joint_paths, jack.rest_local_transforms, rotations, root, target_joints, target_rest)
    # The twisted target, posed, matches Amy posed with Jack's world-space motion.
    world = np.empty((3, 52, 3, 3))
    for joint in range(52):
        local = quat_to_matrix(out_rotations[:, joint])
        world[:, joint] = local if joint == 0 else world[:, amy.parents[joint]] @ local
    amy_pose = forward_kinematics(amy, retarget(jack.joint_paths, jack.rest_local_transforms, rotations, root, amy.joint_paths, amy.rest_local_transforms)[0], out_root)
    twisted = world @ quat_to_matrix(twist).T
    np.testing.assert_allclose(twisted, amy_pose[:, :, :3, :3], atol=1e-9)
    jack_world = forward_kinematics(jack, rotations, root)
    np.testing.assert_allclose(amy_pose[:, :, :3, :3] @ np.swapaxes(amy.bind_transforms[:, :3, :3], -1, -2),
                               jack_world[:, :, :3, :3] @ np.swapaxes(jack.bind_transforms[:, :3, :3], -1, -2), atol=1e-9)
    assert skin(amy, amy_pose).shape == (3, 13718, 3)
