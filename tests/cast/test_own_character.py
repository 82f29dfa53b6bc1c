"""A user's own rigged character: read, mapped onto our joints, fitted, built and checked.

The asset is ``stages/look/own_character.glb`` (made by ``stages/look/make_character.py``
from anny's game-engine rig: other joint names and count, T-pose, Y-up, centimetres).
"""
import dataclasses
import json
import struct
from pathlib import Path

import numpy as np
import pytest
from pxr import Usd, UsdGeom

from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.cast.build import DEFAULT_CAST, cast_characters
from pipeline.cast.joint_map import convention_name, map_joints, parse_joint_map
from pipeline.cast.own_body import fit_own_body
from pipeline.cast.rigged_asset import read_rigged_asset
from pipeline.errors import CastError
from pipeline.usdio.skel import read_body, write_character
from tests.conftest import PAPER_PLOT, copy_shot

ASSET = Path(__file__).resolve().parents[2] / "stages" / "look" / "own_character.glb"
PLOT = PAPER_PLOT


def _rewrite_glb(source: Path, target: Path, edit) -> Path:
    """Write ``target``: ``source`` with its glTF JSON passed through ``edit(document)``."""
    data = source.read_bytes()
    length = struct.unpack_from("<I", data, 12)[0]
    document = json.loads(data[20:20 + length])
    edit(document)
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + length:]
    body = struct.pack("<I4s", len(text), b"JSON") + text + rest
    target.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return target


@pytest.fixture(scope="module")
def jack():
    return cast_characters(DEFAULT_CAST, 0)[0]


@pytest.fixture(scope="module")
def asset():
    return read_rigged_asset(ASSET)


def test_the_asset_reads_in_metres_z_up(asset):
    assert len(asset.joint_names) == 53 and asset.joint_names[0] == "Root"
    height = np.ptp(asset.vertices[:, 2])
    assert 1.8 < height < 2.1, "centimetres under a 0.01 armature read as metres, Y-up turned Z-up"
    assert abs(asset.vertices[:, 2].min()) < 1e-6
    assert len(asset.vertices) == 13718, "primitives sharing one vertex accessor share the vertices"
    assert [m.name for m in asset.materials] == ["Skin", "Shirt", "Trousers", "Shoes", "Hair"]


def test_fbx_reads_through_blender(asset, jack):
    from pipeline.exchange.blender import blender_python
    from pipeline.exchange.rig import ExportError

    try:
        blender_python()
    except ExportError:
        pytest.skip("Blender (bpy) is not installed: `make setup`")
    fbx = read_rigged_asset(ASSET.with_suffix(".fbx"))
    assert fbx.joint_names[:2] == ("Root", "pelvis") and [m.name for m in fbx.materials] == \
        [m.name for m in asset.materials]
    from_fbx, from_glb = (fit_own_body(a, jack.body, 0.0, 1) for a in (fbx, asset))
    np.testing.assert_allclose(from_fbx.bind_transforms, from_glb.bind_transforms, atol=1e-4)
    assert abs(from_fbx.height_m - from_glb.height_m) < 1e-4


def test_meshes_of_a_second_skin_over_the_rig_join_it(asset, tmp_path):
    def second_skin(document):
        document["skins"].append(dict(document["skins"][0], name="Clothes"))
        document["nodes"].append({"name": "Jacket", "mesh": 0, "skin": 1})
        document["scenes"][0]["nodes"].append(len(document["nodes"]) - 1)

    both = read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "two_skins.glb", second_skin))
    assert len(both.vertices) == 2 * len(asset.vertices) and len(both.joint_names) == len(asset.joint_names)
    np.testing.assert_allclose(both.vertices[len(asset.vertices):], asset.vertices)
    np.testing.assert_array_equal(both.skin_indices[len(asset.vertices):], asset.skin_indices)


def test_conventions_name_common_rigs():
    for name, ours in (("mixamorig:LeftUpLeg", "LeftUpLeg"), ("thigh_l", "LeftUpLeg"), ("calf_r", "RightLeg"),
                       ("ball_l", "LeftToeBase"), ("DEF-upper_arm.L", "LeftArm"), ("DEF-f_index.01.R", "RightHandIndex1"),
                       ("pelvis", "Hips"), ("LeftThigh", "LeftUpLeg"), ("l_forearm", "LeftForeArm"),
                       ("index_03_l", "LeftHandIndex3"), ("mixamorig:LeftHandThumb1", "LeftHandThumb1")):
        assert convention_name(name) == ours, name
    for helper in ("upperarm_twist_01_l", "mixamorig:HeadTop_End", "ik_foot_l", "mixamorig:LeftHandIndex4"):
        assert convention_name(helper) is None, helper


def test_game_engine_rig_maps_fully(asset, jack):
    mapping = map_joints(asset.joint_names, asset.parents)
    named = {ours: asset.joint_names[i] for ours, i in mapping.items()}
    assert len(mapping) == 52
    assert named["Spine"] == "spine_01" and named["Spine1"] == "spine_02" and named["Spine2"] == "spine_03"
    assert named["Neck"] == "neck_01" and named["LeftToeBase"] == "ball_l"


def test_fitted_body_stands_in_our_rest_pose(asset, jack):
    body = fit_own_body(asset, jack.body, 0.0, 7)
    ours = jack.body
    names = [n.split(":")[-1] for n in ours.joint_names]
    assert body.joint_names == ours.joint_names and len(body.rest_vertices) == 13718
    for a, b in (("LeftArm", "LeftForeArm"), ("RightForeArm", "RightHand"), ("LeftUpLeg", "LeftLeg")):
        i, j = names.index(a), names.index(b)
        mine = body.bind_transforms[j, :3, 3] - body.bind_transforms[i, :3, 3]
        theirs = ours.bind_transforms[j, :3, 3] - ours.bind_transforms[i, :3, 3]
        cosine = mine @ theirs / np.linalg.norm(mine) / np.linalg.norm(theirs)
        assert cosine > np.cos(np.radians(3)), f"{a} bone is re-posed onto ours (T-pose -> A-pose)"
    assert abs(body.rest_vertices[:, 2].min()) < 1e-6 and body.height_m > ours.height_m + 0.05
    np.testing.assert_allclose(body.bind_transforms[:, :3, :3], ours.bind_transforms[:, :3, :3])
    np.testing.assert_allclose(body.skin_weights.sum(axis=1), 1.0, atol=1e-5)
    feet = body.rest_vertices[body.marker_vertices[list(FOOT_MARKER_INDICES)]]
    assert np.all(feet[:, 2] < 0.12), "foot markers sit on the brought feet"
    hands = body.rest_vertices[body.marker_vertices[[body.marker_names.index(n) for n in ("LFIN", "RFIN")]]]
    assert np.all(np.abs(hands[:, 0]) > 0.45), "hand markers sit on the re-posed hands"
    # The proxy follows the brought body: its extent is the body's, not ours.
    assert abs(np.ptp(body.proxy_vertices[:, 2]) - np.ptp(body.rest_vertices[:, 2])) < 0.05


def test_our_own_character_through_usd_round_trips(jack, tmp_path):
    """Our mixamo-named body written as a USD asset (centimetres, Y-up) fits back onto itself."""
    stage = Usd.Stage.CreateNew(str(tmp_path / "jack.usda"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)
    write_character(stage, dataclasses.replace(jack, garments=()), "/Rig/Jack")
    root = UsdGeom.Xform.Define(stage, "/Rig")
    root.AddRotateXOp().Set(-90.0)
    root.AddScaleOp().Set((100.0, 100.0, 100.0))
    stage.GetRootLayer().Save()
    asset = read_rigged_asset(tmp_path / "jack.usda")
    assert asset.joint_names[0] == "mixamorig:Hips" and len(asset.vertices) == len(jack.body.rest_vertices)
    body = fit_own_body(asset, jack.body, 0.0, jack.seed)
    # The fit stands the hips over the origin.
    hips = np.array([*jack.body.bind_transforms[0, :2, 3], 0.0])
    np.testing.assert_allclose(body.bind_transforms[:, :3, :3], jack.body.bind_transforms[:, :3, :3], atol=1e-5)
    np.testing.assert_allclose(body.bind_transforms[:, :3, 3] + hips, jack.body.bind_transforms[:, :3, 3], atol=2e-4)
    np.testing.assert_allclose(body.rest_vertices + hips, jack.body.rest_vertices, atol=2e-4)
    np.testing.assert_array_equal(body.marker_vertices, jack.body.marker_vertices)


def test_renamed_rig_needs_a_map(asset, jack, tmp_path):
    renamed = {"thigh_l": "bone_07", "calf_l": "bone_08", "head": "bone_01"}

    def rename(document):
        for node in document["nodes"]:
            node["name"] = renamed.get(node.get("name"), node.get("name"))

    path = _rewrite_glb(ASSET, tmp_path / "renamed.glb", rename)
    with pytest.raises(CastError) as error:
        fit_own_body(read_rigged_asset(path), jack.body, 0.0, 1)
    assert "Head" in str(error.value) and "LeftUpLeg" in str(error.value) and "LeftLeg" in str(error.value)
    assert "--map" in str(error.value)
    joint_map = parse_joint_map("Head=bone_01,LeftUpLeg=bone_07,mixamorig:LeftLeg=bone_08")
    mapped = fit_own_body(read_rigged_asset(path), jack.body, 0.0, 1, joint_map)
    plain = fit_own_body(asset, jack.body, 0.0, 1)
    np.testing.assert_allclose(mapped.rest_vertices, plain.rest_vertices, atol=1e-6)
    with pytest.raises(CastError, match="bone_99"):
        fit_own_body(read_rigged_asset(path), jack.body, 0.0, 1, {"Head": "bone_99"})
    json_map = tmp_path / "map.json"
    json_map.write_text(json.dumps({"mixamorig_Head": "bone_01"}))
    assert parse_joint_map(str(json_map)) == {"Head": "bone_01"}


def test_a_rig_without_finger_bones_fits(jack, tmp_path):
    fingers = ("thumb", "index", "middle", "ring", "pinky")

    def merge_fingers(document):
        for node in document["nodes"]:
            if node.get("name", "").startswith(fingers):
                node["name"] += "_twist"

    body = fit_own_body(read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "mitten.glb", merge_fingers)),
                        jack.body, 0.0, 1)
    names = [n.split(":")[-1] for n in body.joint_names]
    hands = {names.index("LeftHand"), names.index("RightHand")}
    dominant = body.skin_indices[np.arange(len(body.skin_indices)), np.argmax(body.skin_weights, axis=1)]
    for marker in ("LTHMB", "RTHMB", "LFIN", "RFIN"):
        assert dominant[body.marker_vertices[body.marker_names.index(marker)]] in hands, marker


def test_a_rig_without_collarbones_and_toes_fits(jack, tmp_path):
    def drop(document):
        for node in document["nodes"]:
            if node.get("name") in ("clavicle_l", "clavicle_r", "ball_l", "ball_r"):
                node["name"] += "_twist"

    body = fit_own_body(read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "sparse.glb", drop)), jack.body, 0.0, 1)
    names = [n.split(":")[-1] for n in body.joint_names]
    at = {name: body.bind_transforms[names.index(name), :3, 3] for name in names}
    for side, sign in (("Left", 1.0), ("Right", -1.0)):
        assert 0.0 < sign * at[f"{side}Shoulder"][0] < sign * at[f"{side}Arm"][0], "the collarbone between chest and arm"
        toe, foot = at[f"{side}ToeBase"], at[f"{side}Foot"]
        assert toe[1] < foot[1] - 0.08 and toe[2] < foot[2], "the toes ahead of and below the ankle"


def test_bad_files_are_named(tmp_path, jack):
    with pytest.raises(CastError, match="has no skin"):
        read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "noskin.glb", lambda d: d.pop("skins")))
    with pytest.raises(CastError, match="KHR_draco_mesh_compression"):
        read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "draco.glb",
                                       lambda d: d.update(extensionsRequired=["KHR_draco_mesh_compression"])))
    junk = tmp_path / "junk.glb"
    junk.write_bytes(b"not a model at all")
    with pytest.raises(CastError, match="neither a GLB nor glTF"):
        read_rigged_asset(junk)
    with pytest.raises(CastError, match="does not exist"):
        read_rigged_asset(tmp_path / "missing.glb")
    with pytest.raises(CastError, match=".obj"):
        (tmp_path / "a.obj").write_text("v 0 0 0\n")
        read_rigged_asset(tmp_path / "a.obj")

    def swap_legs(document):
        for node in document["nodes"]:
            name = node.get("name", "")
            if name in ("thigh_l", "upperarm_l"):
                node["name"] = {"thigh_l": "upperarm_l", "upperarm_l": "thigh_l"}[name]

    with pytest.raises(CastError, match="does not hang below"):
        fit_own_body(read_rigged_asset(_rewrite_glb(ASSET, tmp_path / "swapped.glb", swap_legs)), jack.body, 0.0, 1)


def test_cli_authors_the_file_and_map_on_the_cast(cli, tmp_path):
    shot = tmp_path / "shot.usda"
    code, _, err = cli("new", str(shot), "--plot", PLOT, "--cast", f"Jack:male@{ASSET},Amy:female",
                       "--map", "Head=head,mixamorig:LeftFoot=foot_l")
    assert code == 0, err
    stage = Usd.Stage.Open(str(shot))
    jack = stage.GetPrimAtPath("/Shot/Cast/Jack")
    assert Path(jack.GetAttribute("crafter:asset").Get().resolvedPath) == ASSET
    assert list(jack.GetAttribute("crafter:jointMap").Get()) == ["Head=head", "LeftFoot=foot_l"]
    assert not stage.GetPrimAtPath("/Shot/Cast/Amy")


def test_cli_rejects_a_missing_character_file(cli, tmp_path):
    code, _, err = cli("new", str(tmp_path / "shot.usda"), "--plot", PLOT, "--cast", "Jack:male@nowhere.glb")
    assert code == 2 and "nowhere.glb" in err
    code, _, err = cli("new", str(tmp_path / "shot.usda"), "--plot", PLOT, "--cast", "Jack:male", "--map", "Hips=pelvis")
    assert code == 2 and "--map" in err


def test_own_character_builds_walks_sits_and_checks(cli, tmp_path, paper_shot):
    # The paper shot's layers are reused: the scene and orders do not change, the cast and all after it do.
    shot = copy_shot(paper_shot, tmp_path / "own")
    code, _, err = cli("new", str(shot), "--force", "--plot", PLOT, "--cast", f"Jack:male@{ASSET},Amy:female")
    assert code == 0, err
    code, _, err = cli("build", str(shot))
    assert code == 0, err
    assert "scene      skipped" in err and "cast       built" in err, err
    stage = Usd.Stage.Open(str(shot))
    body = read_body(stage, "Jack")
    authored = stage.GetPrimAtPath("/Shot/Cast/Jack").GetAttribute("crafter:asset")
    assert not authored.IsCustom() and authored.Get().resolvedPath == str(ASSET), "CrafterCharacterAPI declares it"
    assert len(body.rest_vertices) == 13718 and body.height_m > 1.85
    code, out, err = cli("check", str(shot), "--json")
    assert code == 0, err
    report = json.loads(out)
    jack = report["per_character"]["Jack"]
    assert report["ok"] and jack["FP"] <= 0.005 and jack["sit_success"] == 1.0
