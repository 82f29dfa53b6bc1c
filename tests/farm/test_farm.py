"""Farm jobs on real engines (a Dask LocalCluster on 127.0.0.1, a process pool): identical
frames, a worker killed mid-chunk, a broken shot, and the Open Job Description export."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from pipeline.farm.job import FarmError, load_job, plan_job, read_task_state
from pipeline.farm.openjd import export_openjd, job_template, validate_template
from pipeline.farm.runner import run_job, submit
from pipeline.render.image import exr_metadata, read_exr
from pipeline.render.job import frame_paths
from tests.farm.conftest import TINY


def _frames(render_dir: Path, name: str, frames) -> dict:
    """Return the frames' PNG bytes and EXR (pixels, crafter metadata), by file name.

    EXR files differ in OpenImageIO's ``capDate`` header, so their pixels and metadata
    are compared instead of their files.
    """
    files = {}
    for frame in frames:
        exr, png = frame_paths(render_dir, name, frame)
        files[exr.name] = read_exr(exr)
        files[png.name] = png.read_bytes()
    return files


def test_dask_two_workers_renders_two_shots_like_the_local_engine(shots, tmp_path, cli):
    job = plan_job(shots, frames=range(0, 4), chunk=2, engine="dask", workers=2, **TINY)
    status = submit(job)
    assert status["state"] == "done", status["failures"]
    assert status["tasks"] == {"queued": 0, "running": 0, "done": 8, "failed": 0, "blocked": 0,
                               "total": 8, "retried": 0}
    assert status["frames"]["done"] == status["frames"]["total"] == 8
    workers = {read_task_state(job, t.id)["pid"] for t in job.tasks if t.kind == "render"}
    assert len(workers) == 2, "both workers rendered"
    dask_frames = [_frames(shot.parent / "renders" / "shot", "shot", range(4)) for shot in shots]
    assert all(Path(s["mp4"]).is_file() and Path(s["contact_sheet"]).is_file()
               for s in status["shots"])
    logs = sorted((shots[0].parent / "renders" / "shot" / "logs").glob(f"{job.id}.*.log"))
    assert [p.name.split(".")[1] for p in logs] == ["build", "encode", "render-0000-0001",
                                                   "render-0002-0003"]
    for shot in shots:
        shutil.move(shot.parent / "renders", tmp_path / shot.parent.name)
    code, out, _ = cli("farm", "submit", *shots, "--frames", "0-3", "--chunk", "2", "--res", "64x36",
                       "--spp", "4", "--no-denoise", "--workers", "2", "--json")
    assert code == 0 and json.loads(out)["engine"] == "local"
    local_frames = [_frames(shot.parent / "renders" / "shot", "shot", range(4)) for shot in shots]
    for local, dask in zip(local_frames, dask_frames):
        assert local.keys() == dask.keys()
        for name in local:
            if name.endswith(".png"):
                assert local[name] == dask[name], f"{name}: display frames differ"  # byte for byte
            else:
                # Mitsuba's threads accumulate samples in varying order: the linear pixels may
                # differ in their last bits (never in the 8-bit display frames), metadata not at all.
                (pixels_l, meta_l), (pixels_d, meta_d) = local[name], dask[name]
                assert meta_l == meta_d and np.allclose(pixels_l, pixels_d, rtol=2e-3, atol=1e-4), name


def test_worker_killed_mid_chunk_is_retried_elsewhere(shots):
    job = plan_job(shots[:1], frames=range(0, 6), chunk=6, engine="dask", workers=2, **TINY)
    job.save()
    statuses = []
    runner = threading.Thread(target=lambda: statuses.append(run_job(job)))
    runner.start()
    chunk = "shot/render-0000-0005"
    deadline, killed = time.time() + 60, None
    while killed is None and time.time() < deadline:
        state = read_task_state(job, chunk)
        if state.get("state") == "running" and state.get("frames_done", 0) >= 2:
            killed = state["pid"]
            os.kill(killed, signal.SIGKILL)
        time.sleep(0.05)
    runner.join(120)
    assert killed is not None and not runner.is_alive()
    status = statuses[0]
    assert status["state"] == "done", status["failures"]
    assert {"task": chunk, "attempts": 2} in status["retries"] and status["tasks"]["retried"] == 1
    retry = read_task_state(load_job(job.folder), chunk)
    assert retry["pid"] != killed
    assert len(retry["result"]["skipped"]) >= 2, "frames finished before the kill are kept"
    render_dir = shots[0].parent / "renders" / "shot"
    digest = retry["result"]["stage_hash"]
    for frame in range(6):
        exr, png = frame_paths(render_dir, "shot", frame)
        assert exr_metadata(exr)["stageHash"] == digest and png.stat().st_size > 0
    assert not list((render_dir / "frames").glob(".*")), "no temp files left"


def test_broken_shot_fails_alone_with_its_log(shots, tmp_path, cli):
    broken = tmp_path / "broken" / "broken.usda"
    broken.parent.mkdir()
    broken.write_text("#usda 1.0\nthis is not a shot\n")
    job = plan_job([broken, shots[0]], frames=range(0, 2), chunk=2, engine="local", workers=2,
                   retries=1, **TINY)
    status = submit(job)
    assert status["state"] == "failed"
    by_shot = {s["shot"]: s for s in status["shots"]}
    assert by_shot["shot"]["state"] == "done" and Path(by_shot["shot"]["mp4"]).is_file()
    assert by_shot["broken"]["state"] == "failed"
    [failure] = status["failures"]
    assert failure["task"] == "broken/build" and "broken.usda" in failure["error"]
    log = Path(failure["log"])
    assert log.parent == tmp_path / "broken" / "renders" / "broken" / "logs"
    assert log.read_text().count("attempt") == 2 and "Traceback" in log.read_text()
    assert {"task": "broken/build", "attempts": 2} in status["retries"]
    code, out, err = cli("farm", "status", job.folder)
    assert code == 0 and "failed broken/build" in err and str(log) in err
    code, out, err = cli("farm", "submit", broken, "--frames", "0-1", "--retries", "0", "--workers", "1")
    assert code == 1 and "failed broken/build" in err


def test_openjd_export_validates_and_runs_one_chunk(shots, tmp_path, cli):
    job = plan_job(shots[:1], frames=range(0, 4), chunk=2, **TINY)
    job.save()
    template = job_template(job)
    validate_template(template)
    render_step = template["steps"][1]
    assert render_step["parameterSpace"]["taskParameterDefinitions"][0]["type"] == "CHUNK[INT]"
    assert render_step["dependencies"] == [{"dependsOn": "shot-build"}]
    path = tmp_path / "job.yaml"
    code, _, _ = cli("farm", "export", job.folder, "--openjd", path)
    assert code == 0 and path.is_file()
    openjd = shutil.which("openjd") or str(Path(os.sys.executable).parent / "openjd")
    if not Path(openjd).is_file():
        pytest.skip("openjd-cli is not installed; the template was validated only")
    run = subprocess.run([openjd, "run", str(path), "--step", "shot-render", "--task-param",
                          "Frame=2-3"], capture_output=True, text=True, timeout=100)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    render_dir = shots[0].parent / "renders" / "shot"
    assert all(frame_paths(render_dir, "shot", f)[0].is_file() for f in (2, 3))
    assert not frame_paths(render_dir, "shot", 0)[0].exists()


def test_local_workers_share_the_cores_and_remote_ones_use_all(shots, monkeypatch):
    monkeypatch.setattr(os, "cpu_count", lambda: 8)
    assert plan_job(shots, engine="dask", workers=2).render_threads == 4
    assert plan_job(shots, workers=3).render_threads == 2
    assert plan_job(shots).render_threads == 1  # the local engine's default: a worker per core
    assert plan_job(shots, scheduler="tcp://127.0.0.1:8786").render_threads is None
    assert plan_job(shots, workers=2, render_threads=3).render_threads == 3
    with pytest.raises(FarmError, match="--threads"):
        plan_job(shots, render_threads=0)
