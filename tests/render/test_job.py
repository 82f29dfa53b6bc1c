"""render_shot: resume, invalidation on stage change, movie, and OIDN denoising that works."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from pxr import Gf, Usd

from pipeline.errors import RenderError
from pipeline.render.denoise import denoise, split_channels
from pipeline.render.image import read_exr
from pipeline.render.job import PRESETS, render_shot, stage_hash
from pipeline.render.translate import StageScene
from pipeline.usdio.open import open_stage
from tests.render.test_reference import _reference_paths


def _copy_shot(src: Path, folder: Path) -> Path:
    shutil.copytree(src.parent, folder)
    return folder / src.name


def test_second_render_skips_and_changed_stage_rerenders(tiny_shot_path, tmp_path):
    shot = _copy_shot(tiny_shot_path, tmp_path / "shot")
    out = tmp_path / "renders"
    events = []
    first = render_shot(shot, res=(32, 18), spp=2, denoise=False, out_dir=out,
                        progress=events.append)
    assert first["rendered"] == [0, 1] and first["skipped"] == []
    assert [e.done for e in events] == [1, 2] and events[-1].total == 2
    per_frame = first["frame_timings"]
    assert [t["frame"] for t in per_frame] == [0, 1] and per_frame[1]["translate_s"] == 0.0
    for phase in ("translate_s", "pose_s", "render_s", "denoise_s", "display_s"):
        assert sum(t[phase] for t in per_frame) == pytest.approx(first["timings"][phase])
    # The movie and contact sheet are written after the frames, into the total only.
    assert 0.0 < sum(t["write_s"] for t in per_frame) < first["timings"]["write_s"]
    assert Path(first["mp4"]).is_file() and Path(first["contact_sheet"]).is_file()
    again = render_shot(shot, res=(32, 18), spp=2, denoise=False, out_dir=out)
    assert again["rendered"] == [] and again["skipped"] == [0, 1]
    assert again["timings"]["translate_s"] == 0.0  # nothing to render: never translated
    other_settings = render_shot(shot, frames=range(1, 2), res=(32, 18), spp=3, denoise=False,
                                 out_dir=out, movie=False)
    assert other_settings["rendered"] == [1]
    stage = Usd.Stage.Open(str(shot))
    stage.GetAttributeAtPath("/Shot/Scene/Looks/Wall/Surface.inputs:diffuseColor").Set(
        Gf.Vec3f(0.9, 0.2, 0.2))
    stage.GetRootLayer().Save()
    assert stage_hash(shot) != first["stage_hash"]
    changed = render_shot(shot, res=(32, 18), spp=2, denoise=False, out_dir=out)
    assert changed["rendered"] == [0, 1]


def test_changed_render_code_rerenders(tiny_shot_path, tmp_path, monkeypatch):
    import pipeline.render.job as job

    first = job.render_shot(tiny_shot_path, frames=range(1), res=(32, 18), spp=1, denoise=False,
                            out_dir=tmp_path, movie=False)
    assert first["rendered"] == [0]
    # What a new Mitsuba (or an edit of the renderer) does to the code record.
    upgraded = {**job.code_record(job.__name__), "packages": {"mitsuba": "99.0"}}
    monkeypatch.setattr(job, "code_record", lambda name: upgraded)
    again = job.render_shot(tiny_shot_path, frames=range(1), res=(32, 18), spp=1, denoise=False,
                            out_dir=tmp_path, movie=False)
    assert again["rendered"] == [0]


def test_movie_has_shot_frame_rate(tiny_shot_path, tmp_path):
    import av

    summary = render_shot(tiny_shot_path, res=(32, 18), spp=1, denoise=False, out_dir=tmp_path)
    with av.open(summary["mp4"]) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264" and float(stream.average_rate) == 30.0
        assert sum(1 for _ in container.decode(stream)) == 2


def test_bad_requests_name_the_fix(tiny_shot_path, tmp_path):
    with pytest.raises(RenderError, match="non-empty range"):
        render_shot(tiny_shot_path, frames=range(0), out_dir=tmp_path)
    with pytest.raises(RenderError, match="no such camera"):
        render_shot(tiny_shot_path, res=(8, 8), spp=1, camera="/Shot/Cameras/Nope",
                    out_dir=tmp_path)
    assert PRESETS["preview"].denoise and PRESETS["final"].resolution == (1920, 1080)


def test_denoise_reduces_error_against_high_spp_reference(tiny_shot_path):
    reference = read_exr(_reference_paths(0)[0])[0]
    scene = StageScene(open_stage(tiny_shot_path), 0, (64, 36), aovs=True)
    color, albedo, normal = split_channels(scene.render(4, seed=5))

    def error(image):
        return float(np.mean(np.abs(image - reference)) / np.mean(reference))

    denoised = denoise(color, albedo, normal)
    assert error(denoised) < 0.6 * error(color), (error(denoised), error(color))


def test_single_thread_render_finishes_like_the_default(tiny_shot_path, tmp_path):
    # The thread count is process-wide, so this runs in its own process; Mitsuba's own EXR
    # reader deadlocked on a one-thread pool, which the timeout would catch.
    import json
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "pipeline.cli", "render", str(tiny_shot_path),
                          "--threads", "1", "--res", "32x18", "--spp", "4", "--no-denoise",
                          "--frames", "0-0", "--no-movie", "--out", str(tmp_path / "one"), "--json"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    single, _ = read_exr(json.loads(run.stdout)["exr"][0])
    default = render_shot(tiny_shot_path, frames=range(0, 1), res=(32, 18), spp=4, denoise=False,
                          out_dir=tmp_path / "all", movie=False)
    pixels, _ = read_exr(default["exr"][0])
    np.testing.assert_allclose(single, pixels, rtol=2e-3, atol=1e-4)


def test_zero_threads_is_a_user_error(tiny_shot_path, tmp_path, cli):
    code, _, err = cli("render", str(tiny_shot_path), "--threads", "0", "--out", str(tmp_path))
    assert code == 2 and "--threads" in err and ">= 1" in err
