"""Scene import from real trimesh-made GLB/OBJ files and from USD written by us."""
from pathlib import Path

import numpy as np
import pytest
import trimesh

from pipeline.errors import SceneError
from pipeline.scene.importers import label_from_name, load_scene_file
from pipeline.scene.room_usd import write_room_asset


def _y_up_box(extents, centre):
    mesh = trimesh.creation.box(extents=extents)
    mesh.apply_translation(centre)
    return mesh


def _sofa_y_up():
    """A box sofa in glTF's Y-up frame: seat top 0.45 m, backrest on the -Z (back) side."""
    seat = _y_up_box([2.0, 0.45, 0.9], [0.0, 0.225, 0.0])
    back = _y_up_box([2.0, 0.45, 0.2], [0.0, 0.675, -0.35])
    return trimesh.util.concatenate([seat, back])


@pytest.fixture
def living_glb(tmp_path):
    scene = trimesh.Scene()
    lift = trimesh.transformations.translation_matrix([0.0, 0.25, 0.0])  # floor top at y = 0.25
    scene.add_geometry(_y_up_box([6.0, 0.1, 5.0], [0.0, -0.05, 0.0]), node_name="Floor", transform=lift)
    scene.add_geometry(_sofa_y_up(), node_name="Sofa_01", transform=lift)
    scene.add_geometry(_y_up_box([1.0, 0.74, 1.0], [1.5, 0.37, 1.5]), node_name="Table", transform=lift)
    scene.add_geometry(_y_up_box([1.0, 0.45, 0.6], [-1.5, 0.225, 1.5]), node_name="CoffeeTable.002",
                       transform=lift)
    path = tmp_path / "living.glb"
    scene.export(str(path))
    return path


def test_label_from_name():
    assert label_from_name("Sofa_01") == "sofa"
    assert label_from_name("CoffeeTable.002") == "coffee_table"
    assert label_from_name("TV") == "tv"
    assert label_from_name("Chair-3") == "chair"


@pytest.mark.parametrize("name, label", [
    ("Window_W", "window"), ("Chair_L_01", "chair"), ("SM_Couch_01", "couch"), ("Sofa_geo", "sofa"),
    ("Bed_LOD0", "bed"), ("Door_B", "door"), ("Wall_N", "wall"), ("Chair2", "chair"), ("TV_Unit", "tv_unit"),
    ("Back", "back"), ("Room2Chair", "room2_chair")])
def test_names_with_modelling_noise_keep_their_class(name, label):
    """Sides, copies and mesh bookkeeping around a name are not its class (a user's flat named its
    window ``Window_W``: 'Jack stands by the window' found no window)."""
    assert label_from_name(name) == label


def test_a_glb_window_named_by_its_wall_is_the_plots_window(tmp_path):
    from pipeline.plot.labels import SceneLabels, lexicon_label

    scene = trimesh.Scene()
    scene.add_geometry(_y_up_box([6.0, 0.1, 5.0], [0.0, -0.05, 0.0]), node_name="Floor")
    scene.add_geometry(_sofa_y_up(), node_name="SM_Couch_01")
    scene.add_geometry(_y_up_box([0.05, 1.2, 1.4], [-2.9, 1.5, 0.0]), node_name="Window_W")
    path = tmp_path / "flat.glb"
    scene.export(str(path))
    room = load_scene_file(path)
    labels = {o.name: o.label for o in room.objects}
    assert labels == {"Floor": "floor", "SM_Couch_01": "couch", "Window_W": "window"}
    scene_labels = SceneLabels({label: [name] for name, label in labels.items()})
    assert lexicon_label("window", scene_labels) == "window"
    assert lexicon_label("sofa", scene_labels) == "couch"
    assert room.object("SM_Couch_01").affordance is not None


def test_glb_objects_labels_and_floor_shift(living_glb):
    room = load_scene_file(living_glb)
    assert {o.name: o.label for o in room.objects} == {
        "Floor": "floor", "Sofa_01": "sofa", "Table": "table", "CoffeeTable_002": "coffee_table"}
    floor = room.object("Floor")
    assert floor.world_bounds()[1, 2] == pytest.approx(0.0, abs=1e-5)
    assert any("shifted by -0.2500 m" in note for note in room.notes)
    # Y-up -> Z-up: the table is 0.74 m tall in z, and glTF +Z (front) became -Y.
    table = room.object("Table").world_bounds()
    assert table[1, 2] == pytest.approx(0.74, abs=1e-5)
    assert table.mean(axis=0)[:2] == pytest.approx([1.5, -1.5], abs=1e-5)
    sofa = room.object("Sofa_01").affordance
    assert sofa.seat_height_m == pytest.approx(0.45, abs=0.01)
    assert sofa.facing == pytest.approx([0.0, -1.0, 0.0], abs=1e-6)
    assert room.object("Table").affordance is None


def test_label_map_overrides_and_checks_names(living_glb):
    room = load_scene_file(living_glb, {"Table": "desk"})
    assert room.object("Table").label == "desk"
    with pytest.raises(SceneError, match="Lamp_07, Rug"):
        load_scene_file(living_glb, {"Rug": "rug", "Lamp_07": "lamp"})


def test_no_floor(tmp_path):
    scene = trimesh.Scene()
    scene.add_geometry(_sofa_y_up(), node_name="Sofa")
    path = tmp_path / "nofloor.glb"
    scene.export(str(path))
    with pytest.raises(SceneError, match="label a prim 'floor' or pass --labels"):
        load_scene_file(path)
    room = load_scene_file(path, {"Sofa": "floor"})
    assert room.object("Sofa").label == "floor"


def test_obj_file(tmp_path):
    scene = trimesh.Scene()
    scene.add_geometry(_y_up_box([4.0, 0.1, 4.0], [0.0, -0.05, 0.0]), node_name="floor", geom_name="floor")
    scene.add_geometry(_y_up_box([0.5, 0.45, 0.5], [0.0, 0.225, 0.0]), node_name="stool", geom_name="stool")
    path = tmp_path / "room.obj"
    scene.export(str(path))
    room = load_scene_file(path)
    assert room.labels() == {"floor", "stool"}
    assert room.object("stool").world_bounds()[1, 2] == pytest.approx(0.45, abs=1e-4)


@pytest.mark.parametrize("content", ["root:x:0:0:root:/root:/bin/bash\n", ""])
def test_not_a_scene(tmp_path, content):
    path = tmp_path / "scene.glb"
    path.write_text(content)
    with pytest.raises(SceneError) as error:
        load_scene_file(path)
    assert str(path) in str(error.value) and "\n" not in str(error.value)


def test_etc_passwd_and_missing_file(tmp_path):
    with pytest.raises(SceneError, match="unsupported scene format"):
        load_scene_file(Path("/etc/passwd"))
    with pytest.raises(SceneError, match="not found"):
        load_scene_file(tmp_path / "nope.glb")


def test_empty_mesh(tmp_path):
    path = tmp_path / "empty.ply"
    trimesh.Trimesh(vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), int)).export(str(path))
    with pytest.raises(SceneError):
        load_scene_file(path)


def test_usd_round_trip(preset_rooms, tmp_path):
    room = preset_rooms["bedroom"]
    files = write_room_asset(room, tmp_path / "bedroom.usdc")
    loaded = load_scene_file(files[0])
    assert [o.name for o in loaded.objects] == [o.name for o in room.objects]
    assert loaded.object("Floor").label == "floor"
    for name in ("Bed", "Wardrobe", "Chair"):
        assert loaded.object(name).world_bounds() == pytest.approx(room.object(name).world_bounds(), abs=1e-5)
    bed = loaded.object("Bed").affordance
    assert set(bed.kinds) == {"lie", "sit"} and bed.seat_height_m == pytest.approx(0.652, abs=0.03)
    textured = [p for o in loaded.objects for p in o.parts if p.material.texture is not None]
    assert textured and all(p.uvs is not None for p in textured)


def test_usd_semantics_labels(tmp_path):
    from pxr import Usd, UsdGeom, UsdSemantics

    path = tmp_path / "labelled.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)  # USD's fallback is centimetres
    root = UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(root.GetPrim())
    for name, label, top in (("Ground", "floor", 0.1), ("Thing_3", "couch", 0.5)):
        xform = UsdGeom.Xform.Define(stage, f"/World/{name}")
        UsdSemantics.LabelsAPI.Apply(xform.GetPrim(), "class").CreateLabelsAttr([label])
        mesh = UsdGeom.Mesh.Define(stage, f"/World/{name}/Geo")
        mesh.CreatePointsAttr([(-1, -1, top), (1, -1, top), (1, 1, top), (-1, 1, top)])
        mesh.CreateFaceVertexCountsAttr([4])
        mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
    stage.GetRootLayer().Save()
    room = load_scene_file(path)
    assert {o.name: o.label for o in room.objects} == {"Ground": "floor", "Thing_3": "couch"}
    assert room.object("Thing_3").world_bounds()[1, 2] == pytest.approx(0.4)
    assert room.object("Thing_3").triangle_count() == 2
