"""Farm bench: 16 frames on a Dask LocalCluster of 1 vs 2 workers, side by side, and the
scheduling overhead per task. Builds its own shot in a temp folder; loopback only.

The goal compares farm slots of one core each (``--threads 1`` per task, as a worker per core
runs on a farm): 2 workers <= 0.6x the time of 1. A third run gives the single worker both
cores (the default with one local worker), to show what splitting a machine into workers
gains over one multi-threaded render.

Run: .venv/bin/python bench/farm.py  (about three minutes on 2 cores)
"""
from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.scenarios.goals import finish  # noqa: E402
from pipeline.cli import main as crafter_stage  # noqa: E402
from pipeline.farm.job import plan_job, read_task_state  # noqa: E402
from pipeline.farm.runner import submit  # noqa: E402

FRAMES, CHUNK, RES, SPP = range(0, 16), 4, (240, 135), 8


def run(shot: Path, out: Path, workers: int, threads: int | None) -> dict:
    """Return wall seconds, busy task seconds and per-task overhead of one 16-frame job."""
    job = plan_job([shot], frames=FRAMES, res=RES, spp=SPP, denoise=False, out=out, chunk=CHUNK,
                   engine="dask", workers=workers, render_threads=threads)
    started = time.perf_counter()
    status = submit(job)
    wall = time.perf_counter() - started
    assert status["state"] == "done", status["failures"]
    busy = sum(read_task_state(job, task.id)["result"]["seconds"] for task in job.tasks)
    renders = [read_task_state(job, t.id)["result"]["seconds"] for t in job.tasks if t.kind == "render"]
    return {"workers": workers, "render_threads": job.render_threads, "wall_s": round(wall, 2), "busy_task_s": round(busy, 2),
            "render_task_s": [round(s, 2) for s in renders], "tasks": len(job.tasks),
            "overhead_per_task_s": round((wall - busy / workers) / len(job.tasks), 3)}


def empty_task_round_trip(n: int = 50) -> float:
    """Return the mean seconds of submitting one empty task and getting its result (Dask, 1 worker)."""
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as scratch, \
            LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1",
                         dashboard_address=None, local_directory=scratch) as cluster, \
            Client(cluster) as client:
        client.submit(abs, -1, pure=False).result()
        started = time.perf_counter()
        for value in range(n):
            client.submit(abs, -value, pure=False).result()
        return (time.perf_counter() - started) / n


def main() -> int:
    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "bench.usda"
        assert crafter_stage(["new", str(shot), "--scene", "bedroom", "--plot",
                              "Jack walks to the window.", "--cast", "Jack:male"]) == 0
        assert crafter_stage(["build", str(shot)]) == 0
        one = run(shot, Path(folder) / "w1", 1, threads=1)
        two = run(shot, Path(folder) / "w2", 2, threads=1)
        one_all_cores = run(shot, Path(folder) / "w1-all", 1, threads=None)
        round_trip = empty_task_round_trip()
    report = {"frames": len(FRAMES), "chunk": CHUNK, "res": list(RES), "spp": SPP,
              "one_worker": one, "two_workers": two, "one_worker_all_cores": one_all_cores,
              "two_over_one": round(two["wall_s"] / one["wall_s"], 3), "goal": "<= 0.6",
              "two_over_one_all_cores": round(two["wall_s"] / one_all_cores["wall_s"], 3),
              "dask_empty_task_round_trip_ms": round(round_trip * 1000, 2)}
    print(json.dumps(report, indent=2))
    return finish({"two_workers_le_0.6x_one": report["two_over_one"] <= 0.6})


if __name__ == "__main__":
    sys.exit(main())
