"""The plot's pace on built shots: "rushes" walks faster than "strolls" from the window to the
door, both within the issue's gait targets, through scene, cast, orders and motion."""
import json

import numpy as np
import pytest
from pxr import Usd

from tests.conftest import copy_shot

PLOTS = {"rush": "Jack stands by the window. Then he rushes to the door.",
         "stroll": "Jack stands by the window. Then he strolls to the door."}


@pytest.fixture(scope="module")
def paced_shots(tmp_path_factory, cli):
    root = tmp_path_factory.mktemp("pace")
    shots = {}
    for name, plot in PLOTS.items():
        if not shots:
            shot = root / name / "shot.usda"
            assert cli("new", shot, "--scene", "living_room", "--plot", plot, "--cast", "Jack:male")[0] == 0
        else:
            shot = copy_shot(next(iter(shots.values())), root / name)
            assert cli("new", shot, "--force", "--scene", "living_room", "--plot", plot, "--cast", "Jack:male")[0] == 0
        code, _, err = cli("build", shot, "--only", "scene,cast,orders,motion")
        assert code == 0, err
        shots[name] = shot
    return shots


@pytest.fixture(scope="module")
def cli():
    from pipeline.cli import main

    def run(*args):
        import contextlib
        import io

        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in args])
        return code, out.getvalue(), err.getvalue()
    return run


def test_rushing_covers_the_distance_faster_than_strolling(paced_shots, cli):
    from pipeline.metrics.gait import gait_figures, misses, walking_runs
    from pipeline.metrics.stage import stage_motions
    from pipeline.motion.mocap import load_clip
    from pipeline.usdio.skel import read_bodies

    clip = load_clip("humanoid3d_walk.txt", loops=4)
    reference = gait_figures(clip.pelvis, clip.hips, clip.knees, clip.ankles, clip.fps)["knee_cycle"]
    speeds = {}
    for name, shot in paced_shots.items():
        _, row = json.loads(cli("orders", shot, "--json")[1])["characters"]["Jack"]
        assert row["kind"] == "walk" and row["pace"] == {"rush": 1.5, "stroll": 0.75}[name]
        stage = Usd.Stage.Open(str(shot))
        body = read_bodies(stage)["Jack"]
        motion = stage_motions(stage, body and {"Jack": body})["Jack"]
        world = motion.world(body)
        legs = [np.stack([world[:, body.joint_index(f"{side}{part}"), :3, 3] for side in ("Left", "Right")], axis=1)
                for part in ("UpLeg", "Leg", "Foot")]
        pelvis = legs[0].mean(axis=1)
        walk = pelvis[row["startFrame"]:row["endFrame"] + 1, :2]
        length = np.linalg.norm(np.diff(walk, axis=0), axis=1).sum()
        speeds[name] = length / ((row["endFrame"] - row["startFrame"]) / motion.fps)
        for a, b in walking_runs(pelvis, motion.fps):
            figures = gait_figures(pelvis[a:b], *(leg[a:b] for leg in legs), motion.fps, reference)
            assert misses(figures) == [], (name, figures)
    # Cruising speeds 1.5 / 0.75 of an ordinary walk; the walk's start and stop take a share.
    assert speeds["rush"] > 1.3 * speeds["stroll"], speeds
