"""The shot root layer, the CLI's user errors, and the stage diff."""
import subprocess
import sys
from pathlib import Path

import pytest
from pxr import Sdf, Usd

from pipeline.shot import Shot
from pipeline.usdio.diff import diff_layers

SCHEMAS = Path(__file__).resolve().parent.parent / "schemas"


def test_schemas_are_regenerated():
    result = subprocess.run([sys.executable, str(SCHEMAS / "generate.py"), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_schemas_register_on_import():
    stage = Usd.Stage.CreateInMemory()
    order = stage.DefinePrim("/Shot/Orders/Jack/Order_00", "CrafterOrder")
    assert order.GetAttribute("crafter:kind").Get() == "walk"
    prim = stage.DefinePrim("/Shot", "Scope")
    prim.ApplyAPI("CrafterShotAPI")
    assert prim.HasAPI("CrafterShotAPI") and prim.GetAttribute("crafter:seed").Get() == 0


def test_new_writes_a_valid_root_layer(cli, tmp_path):
    path = tmp_path / "demo" / "shot.usda"
    code, _, err = cli("new", path, "--scene", "bedroom", "--plot", "Jack lies on the bed.",
                       "--cast", "Jack:male,Amy:female", "--seed", 7, "--fps", 24)
    assert code == 0, err
    stage = Usd.Stage.Open(str(path))
    assert stage.GetMetadata("upAxis") == "Z" and stage.GetMetadata("metersPerUnit") == 1
    assert stage.GetTimeCodesPerSecond() == 24 and stage.GetFramesPerSecond() == 24
    assert stage.GetDefaultPrim().GetPath() == Sdf.Path("/Shot")
    params = Shot(path).params
    assert params.scene_preset == "bedroom" and params.seed == 7
    assert params.cast == {"Jack": "male", "Amy": "female"}
    assert params.plot == "Jack lies on the bed." and params.fps == 24


def test_scene_asset_wins_and_is_relative(cli, tmp_path):
    scene = tmp_path / "assets" / "room.glb"
    scene.parent.mkdir()
    scene.write_bytes(b"glTF")
    path = tmp_path / "shots" / "a.usda"
    assert cli("new", path, "--scene", scene)[0] == 0
    assert Shot(path).params.scene_asset == scene.resolve()
    assert "../assets/room.glb" in path.read_text()


@pytest.mark.parametrize("args, fragment", [
    (["--scene", "castle"], "neither a preset"),
    (["--cast", "Jack:robot"], "male or female"),
    (["--cast", "Jack:male,Jack:female"], "listed twice"),
    (["--labels", "missing.json"], "label map does not exist"),
])
def test_new_rejects_bad_input(cli, tmp_path, args, fragment):
    path = tmp_path / "shot.usda"
    code, _, err = cli("new", path, *args)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
    assert not path.exists()


def test_new_refuses_to_overwrite(cli, tmp_path):
    path = tmp_path / "shot.usda"
    assert cli("new", path)[0] == 0
    before = path.read_bytes()
    code, _, err = cli("new", path, "--scene", "cafe")
    assert code == 2 and "--force" in err and path.read_bytes() == before


@pytest.mark.parametrize("content, fragment", [
    (None, "no such shot"),
    ("hello", "not a readable USD layer"),
    ("#usda 1.0\ndef Xform \"World\" {}\n", "no /Shot prim"),
])
def test_build_rejects_bad_shots(cli, tmp_path, content, fragment):
    path = tmp_path / "shot.usda"
    if content is not None:
        path.write_text(content)
    code, _, err = cli("build", path)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "shot.layers").exists()


def test_build_rejects_a_non_usd_file(cli):
    code, _, err = cli("build", "/etc/passwd")
    assert code == 2 and "/etc/passwd" in err


def _layer(text: str) -> Sdf.Layer:
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.ImportFromString(text)
    return layer


def test_diff_tolerates_small_numeric_noise_only():
    base = ('#usda 1.0\ndef Xform "A"\n{\n    double3 xformOp:translate = (1, 2, 3)\n'
            '    float[] w = [0.5, 0.25]\n}\n')
    near = base.replace("(1, 2, 3)", "(1.000001, 2, 3)")
    far = base.replace("[0.5, 0.25]", "[0.5, 0.2501]")
    assert diff_layers(_layer(base), _layer(near), tolerance=1e-5) == []
    differences = diff_layers(_layer(base), _layer(far), tolerance=1e-5)
    assert len(differences) == 1 and differences[0].path == "/A.w"
    extra = diff_layers(_layer(base), _layer(base + 'def Scope "B" {}\n'))
    assert [d.kind for d in extra] == ["only in second"]


def test_diff_cli_exit_codes(cli, tmp_path):
    a, b = tmp_path / "a.usda", tmp_path / "b.usda"
    a.write_text('#usda 1.0\ndef Xform "A"\n{\n    float x = 1\n}\n')
    b.write_text('#usda 1.0\ndef Xform "A"\n{\n    float x = 2\n}\n')
    assert cli("diff", a, a)[0] == 0
    code, out, _ = cli("diff", a, b, "--json")
    assert code == 1 and '"equal": false' in out and "/A.x" in out
    assert cli("diff", a, tmp_path / "missing.usda")[0] == 2
