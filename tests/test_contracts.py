"""Layer contracts (issue #19): modules read their inputs from the layers below, nothing else,
and a change to a module's code rebuilds what it changes."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from pxr import Sdf, Usd

from pipeline.camera.module import COSTS_DIR
from pipeline.cast.character import Character
from pipeline.graph import BUILD_LOG, build
from pipeline.metrics.report import shot_metrics
from pipeline.metrics.stage import stage_motions
from pipeline.motion.module import CLIPS_DIR
from pipeline.modules import registry
from pipeline.scene.load import load_scene_grid
from pipeline.shot import Shot
from pipeline.usdio.atomic import TEMP_MARK
from pipeline.usdio.skel import read_bodies, write_character
from tests.conftest import QUICK_PLOT, copy_shot

REPO = Path(__file__).resolve().parents[1]


def _metrics(shot_path):
    stage = Usd.Stage.Open(str(shot_path))
    bodies = read_bodies(stage)
    return bodies, shot_metrics(stage_motions(stage, bodies), bodies, load_scene_grid(stage))


def test_a_body_swapped_over_the_cast_is_the_body_animated(built_shots, tmp_path):
    shot_path = copy_shot(built_shots("bedroom"), tmp_path)
    original = read_bodies(Usd.Stage.Open(str(shot_path)))["Jack"]
    # The user's layer over the cast: a 1.95 m Jack (longer legs), skeleton, rest pose, meshes and
    # markers; no Anim, which would override the animation below it.
    # The body sits in a layer that the user's own layer sublayers: edits there count too.
    tall = Character.create("Jack", 0.0, original.seed, {"stature_m": 1.95})
    body_layer = Sdf.Layer.CreateAnonymous(".usda")
    write_character(body_layer, tall)
    del body_layer.GetPrimAtPath("/Shot/Cast/Jack").nameChildren["Anim"]
    body_layer.Export(str(tmp_path / "tall_body.usda"))
    user_layer = Sdf.Layer.CreateNew(str(tmp_path / "tall_jack.usda"))
    user_layer.subLayerPaths.append("./tall_body.usda")
    user_layer.Save()
    shot_layer = Sdf.Layer.FindOrOpen(str(shot_path))
    shot_layer.subLayerPaths.insert(0, "./tall_jack.usda")
    shot_layer.Save()
    # Before the rebuild, the new legs on the old motion: the feet go through the floor.
    bodies, stale = _metrics(shot_path)
    assert bodies["Jack"].height_m > original.height_m + 0.1
    assert stale["metrics"]["FP"] > 0.005

    reports = {r.module: r.status for r in build(Shot(shot_path), registry())}
    assert reports["scene"] == "skipped"
    assert reports["motion"] == "built"
    _, rebuilt = _metrics(shot_path)
    print(f"FP of the 1.95 m Jack: {stale['metrics']['FP']:.4f} on the stale motion, "
          f"{rebuilt['metrics']['FP']:.4f} rebuilt")
    assert rebuilt["metrics"]["FP"] <= 0.005
    assert rebuilt["metrics"]["FS"] <= 1e-4
    # An edit in the sublayered body file alone (Jack's own body back) rebuilds motion again.
    Sdf.Layer.CreateAnonymous(".usda").Export(str(tmp_path / "tall_body.usda"))
    assert {r.module: r.status for r in build(Shot(shot_path), registry())}["motion"] == "built"
    bodies, restored = _metrics(shot_path)
    assert abs(bodies["Jack"].height_m - original.height_m) < 1e-6 and restored["metrics"]["FP"] <= 0.005


def _build_statuses(checkout, shot_path):
    result = subprocess.run([sys.executable, "-m", "pipeline.cli", "build", str(shot_path), "--json"],
                            cwd=checkout, env={**os.environ, "PYTHONPATH": str(checkout)},
                            check=True, capture_output=True, text=True)
    return {row["module"]: row["status"] for row in json.loads(result.stdout)["modules"]}


def test_a_code_change_rebuilds_that_module_and_those_below(built_shots, tmp_path):
    checkout = tmp_path / "checkout"
    for folder in ("pipeline", "schemas"):
        shutil.copytree(REPO / folder, checkout / folder, ignore=shutil.ignore_patterns("__pycache__"))
    shot_path = copy_shot(built_shots("bedroom"), tmp_path / "shot")
    # The same code elsewhere on disk is the same code: nothing rebuilds.
    assert set(_build_statuses(checkout, shot_path).values()) == {"skipped"}
    # The motion module's own file, spelt differently: its code changed, whatever its output does.
    source = checkout / "pipeline" / "motion" / "module.py"
    text = source.read_text()
    assert text.count('CAST_PATH = "/Shot/Cast"') == 1
    source.write_text(text.replace('CAST_PATH = "/Shot/Cast"', 'CAST_PATH = "/Shot/" + "Cast"'))
    statuses = _build_statuses(checkout, shot_path)
    assert {name for name, status in statuses.items() if status == "built"} == {
        "motion", "sync", "collision", "feet", "hands", "camera"}
    assert {name for name, status in statuses.items() if status == "skipped"} == {"scene", "lighting", "orders", "cast"}


def _layer_files(layers_dir: Path) -> dict[str, bytes]:
    """Every file of the layers folder but the build log and the memos (motion's clips, the camera's
    keyframe costs: keyed by value, not layers)."""
    return {str(p.relative_to(layers_dir)): p.read_bytes() for p in sorted(layers_dir.rglob("*"))
            if p.is_file() and p.name != BUILD_LOG and not {CLIPS_DIR, COSTS_DIR} & set(p.parts)}


def test_sigkill_at_ten_moments_then_resume_gives_the_same_bytes(tmp_path):
    command = [sys.executable, "-m", "pipeline.cli"]
    shots = {}
    for name in ("reference", "killed"):
        shots[name] = tmp_path / name / "shot.usda"
        subprocess.run(command + ["new", str(shots[name]), "--scene", "bedroom", "--plot", QUICK_PLOT,
                                  "--cast", "Jack:male"], check=True)
    # The uninterrupted build, in a fresh process like the killed ones.
    started = time.perf_counter()
    subprocess.run(command + ["build", str(shots["reference"])], check=True, capture_output=True)
    wall = time.perf_counter() - started
    reference = _layer_files(shots["reference"].with_name("shot.layers"))
    log = json.loads((shots["reference"].with_name("shot.layers") / BUILD_LOG).read_text())
    # The build's timeline: each module's start after the interpreter's start-up.
    names = list(registry())
    seconds = np.array([log[name]["seconds"] for name in names])
    starts = np.concatenate([[0.0], np.cumsum(seconds)[:-1]])
    startup = max(wall - seconds.sum(), 0.5)
    # Ten moments, one in each tenth of the build, so late modules are hit too.
    moments = (np.arange(10) + np.random.default_rng(19).random(10)) / 10 * seconds.sum()
    shot = shots["killed"]
    resume_at, hit = 0.0, []
    for moment in moments:
        # A rerun skips what is already built, so it reaches `moment` sooner.
        process = subprocess.Popen(command + ["build", str(shot)], stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
        time.sleep(startup + max(moment - resume_at, 0.0))
        process.send_signal(signal.SIGKILL)
        process.wait()
        running = names[int(np.searchsorted(starts, moment, side="right")) - 1]
        hit.append(running)
        resume_at = starts[names.index(running)]
        # Whatever is on disk is whole: every layer present parses. A kill during a write leaves that
        # write's hidden temp file (TEMP_MARK), no layer; the next build removes it (the bytes compared
        # at the end include every file).
        for layer in shot.with_name("shot.layers").rglob("*.usd[ac]"):
            if TEMP_MARK not in layer.name:
                assert Usd.Stage.Open(str(layer)), layer
    print("killed during:", ", ".join(hit))
    subprocess.run(command + ["build", str(shot)], check=True, capture_output=True)
    assert _layer_files(shot.with_name("shot.layers")) == reference
    assert shot.read_bytes() == shots["reference"].read_bytes()
