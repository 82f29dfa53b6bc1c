"""The scene module through the graph: presets, imports, incremental and atomic builds."""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh
from pxr import Usd, UsdGeom, UsdSemantics

from pipeline.graph import build
from pipeline.modules import registry
from pipeline.check import usd_validation
from pipeline.scene.load import check_scene, load_scene_grid
from pipeline.shot import Shot
from tests.conftest import QUICK_PLOT, composed_without, copy_shot, layer_stack, subtree

PRESET_LABELS = {
    "living_room": {"sofa", "armchair", "coffee_table", "tv", "bookshelf", "door", "window", "plant", "lamp"},
    "bedroom": {"bed", "nightstand", "wardrobe", "desk", "chair", "door", "window"},
    "cafe": {"table", "chair", "counter", "sofa", "door", "window", "plant"},
}
FURNITURE_EXCLUDED = {"floor", "wall", "ceiling", "door", "window", "rug"}


def _files(layers_dir: Path) -> dict[str, bytes]:
    return {str(p.relative_to(layers_dir)): p.read_bytes() for p in sorted(layers_dir.rglob("*"))
            if p.is_file() and p.name != "build-log.json"}


@pytest.mark.parametrize("preset", sorted(PRESET_LABELS))
def test_preset_scene(preset, built_shots, cli):
    shot = built_shots(preset)
    stage = Usd.Stage.Open(str(shot))
    grid = load_scene_grid(stage)
    labels = [o.label for o in grid.objects]
    assert PRESET_LABELS[preset] <= set(labels)
    if preset == "cafe":
        assert labels.count("table") >= 2 and labels.count("chair") >= 4
    for obj in grid.objects:
        prim = stage.GetPrimAtPath(obj.prim_path)
        assert UsdSemantics.LabelsAPI(prim, "class").GetLabelsAttr().Get()[0] == obj.label
    furniture = [o for o in grid.objects if o.label not in FURNITURE_EXCLUDED]
    for obj in furniture:
        # The SDF is negative in each item's interior: a share of a lattice over its box
        # (open items such as tables and chairs fill only part of their box).
        lo, hi = obj.bounds
        axes = [np.linspace(a + 0.01, b - 0.01, 12) for a, b in zip(lo, hi)]
        lattice = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        inside = (grid.sdf.query(lattice) < 0).mean()
        assert inside > 0.03, f"{obj.prim_path}: SDF negative in only {inside:.1%} of its box"
        # Footprints are excluded from the walkable grid.
        centre = np.array([[(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2]])
        assert not grid.walkable.is_walkable(centre)[0], f"{obj.prim_path}: footprint walkable"
    # Open space 0.3 m above the floor: every walkable cell's centre is outside all objects.
    cells = np.argwhere(grid.walkable.walkable)[::25]
    xy = grid.walkable.origin + cells * grid.walkable.cell
    assert len(xy) > 50
    assert (grid.sdf.query(np.c_[xy, np.full(len(xy), 0.3)]) > 0).all()
    assert grid.sdf.query(np.c_[xy, np.full(len(xy), -0.1)]).max() < 0, "floor must be solid"
    assert grid.walkable.area_m2() > 5
    for obj in grid.objects:
        if obj.label in ("sofa", "armchair", "chair", "bed"):
            assert obj.affordance and "sit" in obj.affordance["kinds"]
            assert 0.3 < obj.affordance["seat_height_m"] < 0.8
            assert abs(np.linalg.norm(obj.affordance["facing"]) - 1) < 1e-5
    code, out, err = cli("check", shot, "--json")
    assert code == 0, out + err
    code, out, _ = cli("objects", shot, "--json")
    document = json.loads(out)
    assert code == 0 and document["sdf"]["cell_m"] <= 0.05 and document["navmesh"]["area_m2"] > 5
    assert {o["label"] for o in document["objects"]} >= PRESET_LABELS[preset]


def test_navmesh_is_a_guide_mesh(built_shots):
    stage = Usd.Stage.Open(str(built_shots("bedroom")))
    navmesh = UsdGeom.Mesh(stage.GetPrimAtPath("/Shot/Scene/Navmesh"))
    assert navmesh and navmesh.GetPurposeAttr().Get() == UsdGeom.Tokens.guide
    assert len(navmesh.GetPointsAttr().Get()) > 100


def test_rebuild_skips_and_is_fast(built_shots, tmp_path):
    shot_path = copy_shot(built_shots("bedroom"), tmp_path)
    before = _files(tmp_path / "shot.layers")
    started = time.perf_counter()
    reports = build(Shot(shot_path), registry())
    assert time.perf_counter() - started <= 1.0
    assert {r.status for r in reports} == {"skipped"}
    assert _files(tmp_path / "shot.layers") == before
    # The CLI too, with its start-up, is about a second.
    started = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pipeline.cli", "build", str(shot_path)], check=True,
                   capture_output=True)
    print(f"second build through the CLI: {time.perf_counter() - started:.2f} s")


def test_same_seed_same_bytes(cli, tmp_path, built_shots):
    shot = tmp_path / "again" / "shot.usda"
    assert cli("new", shot, "--scene", "bedroom", "--plot", QUICK_PLOT, "--cast", "Jack:male")[0] == 0
    assert cli("build", shot)[0] == 0
    reference = built_shots("bedroom")
    assert _files(shot.with_name("shot.layers")) == _files(reference.with_name("shot.layers"))
    assert shot.read_bytes() == reference.read_bytes()


def test_user_opinions_survive_rebuild(built_shots, tmp_path, cli):
    shot = copy_shot(built_shots("bedroom"), tmp_path)
    stage = Usd.Stage.Open(str(shot))
    stage.SetEditTarget(stage.GetRootLayer())
    bed = stage.GetPrimAtPath("/Shot/Scene/Bed")
    bed.CreateAttribute("userNote", __import__("pxr").Sdf.ValueTypeNames.String).Set("keep me")
    stage.GetRootLayer().Save()
    assert cli("build", shot, "--force")[0] == 0
    stage = Usd.Stage.Open(str(shot))
    assert stage.GetPrimAtPath("/Shot/Scene/Bed").GetAttribute("userNote").Get() == "keep me"
    assert list(stage.GetRootLayer().subLayerPaths)[-1] == "./shot.layers/scene.usda"


def test_muting_the_scene_layer_removes_the_scene(built_shots):
    shot = built_shots("bedroom")
    stage = composed_without(shot, shot.with_name("shot.layers") / "scene.usda")
    assert not stage.GetPrimAtPath("/Shot/Scene/Bed")
    assert Usd.Stage.Open(str(shot)).GetPrimAtPath("/Shot/Scene/Bed")


def test_scene_layer_matches_golden(built_shots, golden):
    shot = built_shots("bedroom")
    golden(subtree(layer_stack(shot), "/Shot/Scene", "/Shot/Lights"), "scene_bedroom", root=str(shot.parent))


def _glb(path: Path, with_floor: bool = True) -> Path:
    scene = trimesh.Scene()
    seat = trimesh.creation.box([2.0, 0.9, 0.45])
    seat.apply_translation([0, 1.5, 0.225])
    back = trimesh.creation.box([2.0, 0.2, 0.45])
    back.apply_translation([0, 1.85, 0.675])
    sofa = trimesh.util.concatenate([seat, back])
    table = trimesh.creation.box([1.0, 0.6, 0.45])
    table.apply_translation([0, 0, 0.225])
    floor = trimesh.creation.box([6, 5, 0.1])
    floor.apply_translation([0, 0, -0.05])
    # glTF is Y-up: rotate our Z-up geometry into it.
    to_y_up = trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])
    for name, mesh in (("Sofa_01", sofa), ("CoffeeTable.002", table), ("Floor", floor)):
        if name == "Floor" and not with_floor:
            continue
        scene.add_geometry(mesh.copy().apply_transform(to_y_up), node_name=name, geom_name=name)
    scene.export(str(path))
    return path


def test_user_glb_scene_builds_and_labels(cli, tmp_path):
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--scene", _glb(tmp_path / "room.glb"), "--plot", "Jack sits on the sofa.",
               "--cast", "Jack:male")[0] == 0
    code, _, err = cli("build", shot)
    assert code == 0, err
    grid = load_scene_grid(Usd.Stage.Open(str(shot)))
    assert {o.label for o in grid.objects} >= {"sofa", "coffee_table", "floor"}
    sofa = next(o for o in grid.objects if o.label == "sofa")
    assert grid.sdf.query(np.array([[0, 1.5, 0.4]]))[0] < 0
    assert not grid.walkable.is_walkable(np.array([[0.0, 1.5]]))[0]
    assert sofa.affordance is not None and abs(sofa.affordance["seat_height_m"] - 0.45) < 0.03
    assert sofa.affordance["facing"][1] < -0.9  # away from the backrest, towards -y
    # The scene and the USD validators pass; the physical metrics of sitting on a plain box
    # are the motion module's business (see issue 5's follow-up in the closing note).
    stage = Usd.Stage.Open(str(shot))
    assert usd_validation(stage)[0] == [] and check_scene(stage)[0] == []


@pytest.mark.parametrize("make_scene, fragment", [
    (lambda d: _glb(d / "room.glb", with_floor=False), "floor"),
    (lambda d: (d / "notes.txt").write_text("not a scene") and d / "notes.txt", "scene"),
])
def test_bad_scene_files_exit_2_and_leave_nothing(cli, tmp_path, make_scene, fragment):
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--scene", make_scene(tmp_path))[0] == 0
    code, _, err = cli("build", shot)
    assert code == 2 and fragment in err.lower() and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "shot.layers" / "scene.usda").exists()


def test_scene_asset_removed_after_new(cli, tmp_path):
    scene = _glb(tmp_path / "room.glb")
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--scene", scene)[0] == 0
    scene.unlink()
    code, _, err = cli("build", shot)
    assert code == 2 and "does not exist" in err


def test_passwd_is_not_a_scene(cli, tmp_path):
    code, _, err = cli("new", tmp_path / "shot.usda", "--scene", "/etc/passwd")
    if code == 0:
        code, _, err = cli("build", tmp_path / "shot.usda")
    assert code == 2 and "passwd" in err


def test_label_map_naming_missing_prims(cli, tmp_path):
    labels = tmp_path / "labels.json"
    labels.write_text(json.dumps({"Sofa_01": "sofa", "Piano_07": "piano"}))
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--scene", _glb(tmp_path / "room.glb"), "--labels", labels)[0] == 0
    code, _, err = cli("build", shot)
    assert code == 2 and "Piano_07" in err
    assert not (tmp_path / "shot.layers" / "scene.usda").exists()
