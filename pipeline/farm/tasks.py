"""What a worker runs: one build, render-chunk or encode task of a job.

A task records itself in ``jobs/<id>/tasks/<task>.json`` (attempt, host, pid, frames done)
and appends its output to its log, so the job's status shows retries and progress even when
a worker dies mid-task. Frames are written atomically by the renderer, and a chunk's frames
that already carry the stage hash are skipped: a retried chunk redoes only unfinished frames.
"""
from __future__ import annotations

import contextlib
import json
import os
import socket
import time
import traceback
from pathlib import Path

from pipeline.farm.job import FarmError, Job, Task, load_job, read_task_state, task_file, task_log


def run_task(job_folder: str, task_id: str) -> dict:
    """Run one task of the job in ``job_folder`` and return its result.

    Returns
    -------
    dict
        ``task, attempt, seconds`` and, per kind: build ``frames`` (the shot's range) and
        ``stage_hash``; render ``rendered``/``skipped`` frame lists; encode ``mp4`` and
        ``contact_sheet`` paths.

    Raises
    ------
    FarmError
        The task failed; the message names the task, the error and the log path.
    """
    from pipeline.usdio.atomic import write_text

    job = load_job(job_folder)
    task = job.task(task_id)
    attempt = read_task_state(job, task_id).get("attempt", 0) + 1
    state = {"task": task_id, "attempt": attempt, "host": socket.gethostname(),
             "pid": os.getpid(), "state": "running", "started": time.time(), "frames_done": 0}

    def record(**changes) -> None:
        state.update(changes)
        write_text(task_file(job, task_id), json.dumps(state) + "\n")

    record()
    log_path = task_log(job, task)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "a", buffering=1) as log:
        log.write(f"--- {task_id} attempt {attempt} on {state['host']} pid {state['pid']} "
                  f"at {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
        try:
            with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
                result = _RUNNERS[task.kind](job, task, record)
        except Exception as error:
            traceback.print_exc(file=log)
            record(state="failed", finished=time.time(), error=str(error))
            raise FarmError(f"{type(error).__name__}: {error} (log: {log_path})", task_id) from None
        seconds = time.time() - state["started"]
        log.write(f"--- done in {seconds:.2f} s\n")
    result.update(task=task_id, attempt=attempt, seconds=seconds)
    record(state="done", finished=time.time(), result=result)
    return result


def _build(job: Job, task: Task, record) -> dict:
    from pipeline.graph import build
    from pipeline.modules import registry
    from pipeline.render.job import stage_hash
    from pipeline.shot import Shot
    from pipeline.usdio.open import open_stage

    shot = Shot(job.shot(task.shot).path)
    for report in build(shot, registry()):
        print(f"{report.module:<10} {report.status:<8} {report.seconds:7.2f} s")
    stage = open_stage(shot.path)
    return {"frames": [int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode())],
            "stage_hash": stage_hash(shot.path)}


def _render(job: Job, task: Task, record, movie: bool = False) -> dict:
    from pipeline.render.job import render_shot

    shot = job.shot(task.shot)
    settings = job.settings
    summary = render_shot(Path(shot.path), frames=range(task.frames[0], task.frames[1] + 1),
                          res=tuple(settings["res"]), spp=settings["spp"],
                          denoise=settings["denoise"], camera=settings["camera"],
                          out_dir=Path(shot.render_dir), movie=movie, threads=job.render_threads,
                          progress=lambda event: record(frames_done=event.done))
    print(f"rendered {summary['rendered']}, done before {summary['skipped']}, "
          f"{summary['seconds']:.2f} s")
    return {key: summary[key] for key in ("rendered", "skipped", "stage_hash", "mp4",
                                          "contact_sheet")}


def _encode(job: Job, task: Task, record) -> dict:
    # Every frame is done by now, so this only reads the PNGs and writes the movie and sheet.
    return _render(job, task, record, movie=True)


_RUNNERS = {"build": _build, "render": _render, "encode": _encode}
