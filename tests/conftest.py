"""Shared fixtures: the CLI in-process, golden-file diffs, and layer muting."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from pxr import Sdf, Usd, UsdUtils

from pipeline.cli import main
from pipeline.usdio.diff import diff_layers

GOLDEN_DIR = Path(__file__).parent / "golden"
QUICK_PLOT = "Jack walks to the window."


def pytest_addoption(parser):
    parser.addoption("--update-goldens", action="store_true",
                     help="rewrite tests/golden/ from this run instead of comparing")


@pytest.fixture
def cli(capsys):
    """Run ``crafter-stage ARGS`` in-process; return (exit code, stdout, stderr)."""
    def run(*args):
        code = main([str(a) for a in args])
        captured = capsys.readouterr()
        return code, captured.out, captured.err
    return run


@pytest.fixture
def golden(request):
    """Compare a layer with ``tests/golden/<name>.usda`` (numeric tolerance), or update it."""
    update = request.config.getoption("--update-goldens")

    def check(layer: Sdf.Layer, name: str, tolerance: float = 1e-5, root: str = ""):
        path = GOLDEN_DIR / f"{name}.usda"
        text = layer.ExportToString().replace(root, "$ROOT") if root else layer.ExportToString()
        if update or not path.exists():
            if not update:
                pytest.fail(f"no golden {path}; run pytest --update-goldens to create it deliberately")
            path.write_text(text)
            return
        expected = Sdf.Layer.CreateAnonymous(".usda")
        expected.ImportFromString(path.read_text())
        actual = Sdf.Layer.CreateAnonymous(".usda")
        actual.ImportFromString(text)
        differences = diff_layers(expected, actual, tolerance)
        assert not differences, "differs from golden:\n" + "\n".join(map(str, differences[:20]))
    return check


def one_error_line(stderr: str, fragment: str) -> bool:
    """Return whether stderr holds exactly one error line and it mentions ``fragment``."""
    errors = [line for line in stderr.splitlines() if "error:" in line]
    return len(errors) == 1 and fragment in errors[0].lower()


def layer_stack(path: Path) -> Sdf.Layer:
    """Return the shot's layer stack flattened into one layer (references kept as arcs)."""
    return UsdUtils.FlattenLayerStack(Usd.Stage.Open(str(path)))


def subtree(layer: Sdf.Layer, *paths: str) -> Sdf.Layer:
    """Return a layer holding only ``paths`` and their descendants from ``layer`` (for goldens)."""
    out = Sdf.Layer.CreateAnonymous(".usda")
    for path in paths:
        Sdf.CreatePrimInLayer(out, path)
        assert Sdf.CopySpec(layer, path, out, path), f"{path} not in layer"
    return out


def composed_without(shot_path: Path, *layer_paths: Path) -> Usd.Stage:
    """Return the shot's composed stage with ``layer_paths`` muted, as usdview's mute does."""
    stage = Usd.Stage.Open(str(shot_path))
    for layer_path in layer_paths:
        stage.MuteLayer(str(Path(layer_path).resolve()))
    return stage


@pytest.fixture(scope="session")
def built_shots(tmp_path_factory):
    """Build one shot per preset once per session; return {preset: shot path}.

    One character and one walk keep these builds quick; the two-character paper shot
    (``paper_shot``) exercises interactions, sync and collision.
    """
    root = tmp_path_factory.mktemp("shots")
    built = {}

    def get(preset: str) -> Path:
        if preset not in built:
            path = root / preset / "shot.usda"
            assert main(["new", str(path), "--scene", preset, "--plot", QUICK_PLOT, "--cast", "Jack:male"]) == 0
            assert main(["build", str(path)]) == 0
            built[preset] = path
        return built[preset]
    return get


PAPER_PLOT = "Jack sits on the sofa. Amy walks in from the door and they hug."


@pytest.fixture(scope="session")
def paper_shot(built_shots, tmp_path_factory):
    """The paper's §B.1 plot on the living room, built through every module, once."""
    shot = copy_shot(built_shots("living_room"), tmp_path_factory.mktemp("paper"))
    assert main(["new", str(shot), "--force", "--scene", "living_room", "--plot", PAPER_PLOT,
                 "--cast", "Jack:male,Amy:female"]) == 0
    assert main(["build", str(shot)]) == 0
    return shot


def copy_shot(src: Path, dst_dir: Path) -> Path:
    """Copy a shot and its layers folder into ``dst_dir``; return the new shot path."""
    dst_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy2(src, dst_dir / src.name)
    layers = src.with_name(src.stem + ".layers")
    if layers.exists():
        shutil.copytree(layers, dst_dir / layers.name)
    return dst_dir / src.name
