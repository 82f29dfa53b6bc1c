"""Run a job on an engine (dependencies in, results out) and report its status.

The runner submits a task once every task it depends on is done, so Dask (or the process
pool) places and retries it; when a shot's build succeeds without a ``--frames`` range, the
shot's chunks are added from its built frame range. A task that fails after its retries
blocks only the tasks that depend on it: the other shots still finish.
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

from pipeline.farm.job import Job, load_job, read_task_state, task_log

POLL_S = 0.5


def run_job(job: Job, progress: Callable[[dict], None] | None = None) -> dict:
    """Run every queued task of ``job`` and return its final status (see ``job_status``).

    Parameters
    ----------
    job : Job
        A saved job; its record is updated as tasks finish.
    progress : callable, optional
        Called with ``job_status(job)`` about twice a second while the job runs.
    """
    from pipeline.farm.engines import open_engine

    engine = open_engine(job)
    job.state, job.started, job.driver_pid = "running", time.time(), os.getpid()
    job.save()
    running: dict = {}
    try:
        while True:
            for task in _ready(job):
                running[engine.submit(task.id)] = task.id
                task.state = "running"
            if not running:
                break
            for future in engine.wait(list(running), POLL_S):
                _finish(job, job.task(running.pop(future)), *engine.outcome(future))
            job.save()
            if progress is not None:
                progress(job_status(job))
    finally:
        engine.close()
    job.state = "failed" if any(t.state in ("failed", "blocked") for t in job.tasks) else "done"
    job.finished = time.time()
    job.save()
    status = job_status(job)
    if progress is not None:
        progress(status)
    return status


def _ready(job: Job) -> list:
    done = {task.id for task in job.tasks if task.state == "done"}
    return [task for task in job.tasks if task.state == "queued" and set(task.depends) <= done]


def _finish(job: Job, task, result: dict | None, error: BaseException | None) -> None:
    from pipeline.farm.job import add_render_tasks

    if error is None:
        task.state = "done"
        if task.kind == "build" and job.shot(task.shot).frames is None:
            add_render_tasks(job, task.shot, tuple(result["frames"]))
        return
    task.state = "failed"
    task.error = f"{error} (log: {task_log(job, task)})" if "log:" not in str(error) else str(error)
    blocked = {task.id}
    for other in job.tasks:  # tasks are in dependency order, so one pass blocks the closure
        if other.state == "queued" and blocked & set(other.depends):
            other.state = "blocked"
            other.error = f"not run: {task.id} failed"
            blocked.add(other.id)


def job_status(job: Job) -> dict:
    """Return the job's status: task counts, frames, rate, time left, failures, retries.

    Returns
    -------
    dict
        ``job, folder, state, engine, tasks`` (counts per state and ``retried``), ``frames``
        (``total``, ``done``, ``rendered``, ``skipped``; total is null while a shot's range is
        unknown), ``frames_per_minute``, ``seconds_left``, ``elapsed_s``, ``failures`` (task,
        error, log), ``retries`` (task, attempts), ``shots`` (state, render_dir, mp4) and
        ``driver_alive`` (whether the process running the job is alive, on this host).
    """
    counts = {state: 0 for state in ("queued", "running", "done", "failed", "blocked")}
    frames = {"total": 0, "done": 0, "rendered": 0, "skipped": 0}
    failures, retries, shots = [], [], []
    for shot in job.shots:
        if shot.frames is None:
            frames["total"] = None
        elif frames["total"] is not None:
            frames["total"] += shot.frames[1] - shot.frames[0] + 1
    for task in job.tasks:
        recorded = read_task_state(job, task.id)
        counts[task.state] += 1
        if recorded.get("attempt", 1) > 1:
            retries.append({"task": task.id, "attempts": recorded["attempt"]})
        if task.kind == "render":
            result = recorded.get("result") or {}
            if task.state == "done":
                frames["rendered"] += len(result.get("rendered", []))
                frames["skipped"] += len(result.get("skipped", []))
                frames["done"] += task.frames[1] - task.frames[0] + 1
            elif task.state == "running" and recorded.get("state") == "running":
                frames["done"] += recorded.get("frames_done", 0)
        if task.state == "failed":
            failures.append({"task": task.id, "error": task.error, "log": str(task_log(job, task))})
    for shot in job.shots:
        mine = [task for task in job.tasks if task.shot == shot.key]
        state = ("failed" if any(t.state in ("failed", "blocked") for t in mine) else
                 "done" if all(t.state == "done" for t in mine) else "running")
        encode = read_task_state(job, f"{shot.key}/encode").get("result") or {}
        shots.append({"shot": shot.key, "path": shot.path, "state": state,
                      "render_dir": shot.render_dir, "frames": shot.frames,
                      "mp4": encode.get("mp4"), "contact_sheet": encode.get("contact_sheet")})
    elapsed = ((job.finished or time.time()) - job.started) if job.started else 0.0
    rate = frames["done"] / (elapsed / 60.0) if elapsed > 0 and frames["done"] else None
    left = None
    if rate and frames["total"] is not None:
        left = (frames["total"] - frames["done"]) / rate * 60.0
    return {"job": job.id, "folder": job.folder, "state": job.state, "engine": job.engine,
            "tasks": {**counts, "total": len(job.tasks), "retried": len(retries)},
            "frames": frames, "frames_per_minute": rate, "seconds_left": left,
            "elapsed_s": elapsed, "failures": failures, "retries": retries, "shots": shots,
            "driver_alive": _alive(job.driver_pid) if job.state == "running" else None}


def _alive(pid: int | None) -> bool:
    if not pid:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def detach(job: Job) -> int:
    """Start ``python -m pipeline.farm JOB`` in its own session and return its pid."""
    log = Path(job.folder) / "driver.log"
    with open(log, "ab") as handle:
        process = subprocess.Popen([sys.executable, "-m", "pipeline.farm", job.folder],
                                   stdin=subprocess.DEVNULL, stdout=handle, stderr=handle,
                                   start_new_session=True)
    return process.pid


def main(argv: list[str]) -> int:
    """Run the job folder ``argv[0]`` (the detached driver); exit 0 if it is done, else 1."""
    status = run_job(load_job(argv[0]))
    return 0 if status["state"] == "done" else 1


def submit(job: Job, wait: bool = True, progress: Callable[[dict], None] | None = None) -> dict:
    """Save ``job`` and run it here (``wait``) or in a detached driver; return its status."""
    job.save()
    if wait:
        return run_job(job, progress)
    detach(job)
    return job_status(job)
