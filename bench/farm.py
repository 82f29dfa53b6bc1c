"""Farm bench: 16 tiny frames on a Dask LocalCluster of 1 vs 2 workers, side by side, and the
scheduling overhead per task. Builds its own shot in a temp folder; loopback only.

Run: .venv/bin/python bench/farm.py
"""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from pipeline.cli import main as crafter_stage
from pipeline.farm.job import plan_job, read_task_state
from pipeline.farm.runner import submit

FRAMES, CHUNK, RES, SPP = range(0, 16), 4, (64, 36), 4


def run(shot: Path, out: Path, workers: int) -> dict:
    """Return wall seconds, busy task seconds and per-task overhead of one 16-frame job."""
    job = plan_job([shot], frames=FRAMES, res=RES, spp=SPP, denoise=False, out=out, chunk=CHUNK,
                   engine="dask", workers=workers)
    started = time.perf_counter()
    status = submit(job)
    wall = time.perf_counter() - started
    assert status["state"] == "done", status["failures"]
    busy = sum(read_task_state(job, task.id)["result"]["seconds"] for task in job.tasks)
    renders = [read_task_state(job, t.id)["result"]["seconds"] for t in job.tasks if t.kind == "render"]
    return {"workers": workers, "wall_s": round(wall, 2), "busy_task_s": round(busy, 2),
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


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "bench.usda"
        assert crafter_stage(["new", str(shot), "--scene", "bedroom", "--plot",
                              "Jack walks to the window.", "--cast", "Jack:male"]) == 0
        assert crafter_stage(["build", str(shot)]) == 0
        one = run(shot, Path(folder) / "w1", 1)
        two = run(shot, Path(folder) / "w2", 2)
        round_trip = empty_task_round_trip()
    report = {"frames": len(FRAMES), "chunk": CHUNK, "res": list(RES), "spp": SPP,
              "one_worker": one, "two_workers": two,
              "two_over_one": round(two["wall_s"] / one["wall_s"], 3), "goal": "<= 0.6",
              "dask_empty_task_round_trip_ms": round(round_trip * 1000, 2)}
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
