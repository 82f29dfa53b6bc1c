"""The room USD asset: layout, looks, atomic and byte-identical writes."""
import numpy as np
import pytest
from pxr import Usd, UsdGeom, UsdLux, UsdShade

from pipeline.errors import SceneError
from pipeline.scene.room_usd import write_room_asset


@pytest.fixture(scope="module")
def written(preset_rooms, tmp_path_factory):
    folder = tmp_path_factory.mktemp("asset")
    return preset_rooms["living_room"], folder, write_room_asset(preset_rooms["living_room"], folder / "room.usdc")


def test_two_writes_are_byte_identical(written, tmp_path):
    room, _, first = written
    second = write_room_asset(room, tmp_path / "room.usdc")
    assert [p.name for p in first] == [p.name for p in second]
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_no_temp_files_left(written):
    _, folder, files = written
    on_disk = sorted(p for p in folder.rglob("*") if p.is_file())
    assert on_disk == sorted(files)
    assert all(not p.name.startswith(".") for p in on_disk)


def test_stage_layout(written):
    room, _, files = written
    stage = Usd.Stage.Open(str(files[0]))
    assert stage.GetDefaultPrim().GetPath() == "/Room"
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    sofa = room.object("Sofa")
    prim = stage.GetPrimAtPath("/Room/Sofa")
    assert Usd.ModelAPI(prim).GetKind() == "component"
    ops = UsdGeom.Xformable(prim).GetOrderedXformOps()
    assert len(ops) == 1 and ops[0].GetOpType() == UsdGeom.XformOp.TypeTransform
    world = np.array(UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(Usd.TimeCode.Default()))
    assert world.T == pytest.approx(sofa.transform)
    meshes = [UsdGeom.Mesh(p) for p in prim.GetChildren()]
    assert len(meshes) == len(sofa.parts)
    for mesh, part in zip(meshes, sofa.parts):
        assert mesh.GetDoubleSidedAttr().Get() is True
        assert np.array(mesh.GetPointsAttr().Get()) == pytest.approx(part.vertices)
        assert list(mesh.GetFaceVertexIndicesAttr().Get()) == part.faces.ravel().tolist()
        assert mesh.GetExtentAttr().Get() is not None
        material, _ = UsdShade.MaterialBindingAPI(mesh.GetPrim()).ComputeBoundMaterial()
        assert material.GetPath().HasPrefix("/Room/Looks")
        if part.uvs is not None:
            assert UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st").GetInterpolation() == UsdGeom.Tokens.vertex
    # Labels and lights belong to the scene module's layer, not the asset.
    assert not any(p.IsA(UsdLux.BoundableLightBase) or p.IsA(UsdLux.NonboundableLightBase)
                   for p in stage.Traverse())
    assert not any(p.HasAPI("SemanticsLabelsAPI", "class") for p in stage.Traverse())


def test_textures_written_and_resolvable(written):
    _, folder, files = written
    textures = [p for p in files if p.parent.name == "textures"]
    assert textures
    stage = Usd.Stage.Open(str(files[0]))
    resolved = set()
    for prim in stage.Traverse():
        shader = UsdShade.Shader(prim)
        if shader and shader.GetIdAttr().Get() == "UsdUVTexture":
            resolved.add(shader.GetInput("file").Get().resolvedPath)
    assert resolved == {str(p) for p in textures}


def test_bad_target_name(preset_rooms, tmp_path):
    with pytest.raises(SceneError, match="usdc"):
        write_room_asset(preset_rooms["bedroom"], tmp_path / "room.txt")
