"""Farm jobs: shots -> tasks (build, N-frame render chunks, encode) and the job record on disk.

The task graph has the shape of OpenCue's layers and Open Job Description's ``CHUNK[INT]``
parameter: per shot one ``build`` task, render tasks of ``chunk`` frames that depend on it,
and one ``encode`` task (MP4 + contact sheet) that depends on every chunk of the shot.

On disk, under the render root (DESIGN §7)::

    <renders>/jobs/<job id>/job.json          the job: settings, shots, tasks, their states
    <renders>/jobs/<job id>/tasks/<task>.json  written by the task itself: attempt, worker, progress
    <renders>/<shot>/logs/<job id>.<task>.log   each task's captured output, all attempts

Every file is written atomically, so a reader never sees half a record.
"""
from __future__ import annotations

import json
import os
import time
import uuid
from dataclasses import asdict, dataclass, field
from pathlib import Path

from pipeline.errors import CrafterError

ENGINES = ("local", "dask")
JOB_FILE = "job.json"
# Task states; "blocked" is a task whose dependency failed, so it never ran.
STATES = ("queued", "running", "done", "failed", "blocked")


class FarmError(CrafterError):
    """A farm job cannot be submitted, found or run as asked."""


@dataclass
class Task:
    """One unit of work: ``kind`` is build, render or encode; ``frames`` (first, last) inclusive."""

    id: str
    shot: str
    kind: str
    frames: tuple[int, int] | None = None
    depends: list[str] = field(default_factory=list)
    state: str = "queued"
    error: str | None = None


@dataclass
class ShotEntry:
    """A shot in a job: its root layer, render folder and frame range (None until built)."""

    key: str
    path: str
    render_dir: str
    frames: tuple[int, int] | None = None


@dataclass
class Job:
    """A farm job: render settings, shots, the task graph and how it is run."""

    id: str
    folder: str
    settings: dict
    chunk: int
    engine: str
    retries: int
    gpus: int
    workers: int | None
    scheduler: str | None
    shots: list[ShotEntry]
    tasks: list[Task]
    render_threads: int | None = None
    state: str = "queued"
    created: float = 0.0
    started: float | None = None
    finished: float | None = None
    driver_pid: int | None = None

    @property
    def path(self) -> Path:
        """The job record, ``<folder>/job.json``."""
        return Path(self.folder) / JOB_FILE

    def task(self, task_id: str) -> Task:
        """Return the task called ``task_id``."""
        return next(task for task in self.tasks if task.id == task_id)

    def shot(self, key: str) -> ShotEntry:
        """Return the shot entry whose key is ``key``."""
        return next(shot for shot in self.shots if shot.key == key)

    def save(self) -> Path:
        """Write the job record atomically and return its path."""
        from pipeline.usdio.atomic import write_text

        return write_text(self.path, json.dumps(asdict(self), indent=2) + "\n")


def default_workers() -> int:
    """Return the number of local worker processes when none is asked for: the CPU count."""
    return os.cpu_count() or 1


def chunk_ranges(first: int, last: int, chunk: int) -> list[tuple[int, int]]:
    """Return the inclusive (first, last) frame ranges of ``chunk``-frame chunks over first..last."""
    return [(start, min(start + chunk - 1, last)) for start in range(first, last + 1, chunk)]


def add_render_tasks(job: Job, key: str, frames: tuple[int, int]) -> list[Task]:
    """Add a shot's render chunks (after its build, before its encode) and return them."""
    shot = job.shot(key)
    shot.frames = (int(frames[0]), int(frames[1]))
    chunks = [Task(f"{key}/render-{a:04d}-{b:04d}", key, "render", (a, b), [f"{key}/build"])
              for a, b in chunk_ranges(*shot.frames, job.chunk)]
    encode = job.task(f"{key}/encode")
    encode.frames = shot.frames
    encode.depends = [task.id for task in chunks]
    at = job.tasks.index(encode)
    job.tasks[at:at] = chunks
    return chunks


def _jobs_root(render_dir: Path) -> Path:
    return render_dir.parent / "jobs"


def plan_job(shots: list[Path], frames: range | None = None, preset: str = "preview",
             res: tuple[int, int] | None = None, spp: int | None = None,
             denoise: bool | None = None, camera: str | None = None, out: Path | None = None,
             chunk: int = 8, engine: str | None = None, retries: int = 2, gpus: int = 0,
             workers: int | None = None, scheduler: str | None = None,
             render_threads: int | None = None) -> Job:
    """Return a new job (not yet saved) rendering ``shots`` as ``crafter-stage render`` would.

    Parameters
    ----------
    shots : list of Path
        Shot root layers; each must exist (it is parsed only by its build task).
    frames : range, optional
        Frames of every shot; default each shot's start..end time codes after its build.
    preset, res, spp, denoise, camera
        As ``crafter-stage render``: the preset's settings unless overridden.
    out : Path, optional
        Render root: shot ``S`` renders into ``out/S/`` (as ``$CRAFTER_RENDERS`` does).
    chunk : int
        Frames per render task.
    engine : str, optional
        ``local`` (process pool) or ``dask``; default dask when ``scheduler`` is given, else local.
    retries : int
        Extra attempts per task after a failure.
    gpus : int
        GPUs each task asks for (a Dask worker resource named ``GPU``).
    workers : int, optional
        Local worker processes (local engine, or a dask ``LocalCluster``).
    scheduler : str, optional
        ``tcp://host:port`` of a running Dask scheduler.
    render_threads : int, optional
        Mitsuba threads per task. Default: with local workers (local engine, ``LocalCluster``)
        this machine's cores divided among them, so workers do not compete for cores; with a
        remote scheduler all cores of each worker machine (one worker per machine).
    """
    from pipeline.render.job import PRESETS, default_render_dir

    engine = engine or ("dask" if scheduler else "local")
    if not shots:
        raise FarmError("give at least one shot", "farm submit")
    if engine not in ENGINES:
        raise FarmError(f"unknown engine {engine!r}; engines are {', '.join(ENGINES)}", "--engine")
    if chunk < 1 or retries < 0 or gpus < 0 or (workers is not None and workers < 1) \
            or (render_threads is not None and render_threads < 1):
        raise FarmError("--chunk, --threads and worker counts must be >= 1, --retries and "
                        "--gpus >= 0", "farm submit")
    if engine == "local" and (gpus or scheduler):
        raise FarmError("--gpus and --scheduler need --engine dask", "farm submit")
    if scheduler and workers:
        raise FarmError("give --scheduler or --local-cluster, not both", "farm submit")
    if render_threads is None and not scheduler:
        render_threads = max(1, default_workers() // (workers or default_workers()))
    chosen = PRESETS[preset]
    settings = {"res": list(res or chosen.resolution), "spp": int(spp or chosen.spp),
                "denoise": chosen.denoise if denoise is None else bool(denoise), "camera": camera}
    entries, tasks, render_dirs = [], [], set()
    for path in shots:
        path = Path(path).resolve()
        if not path.is_file():
            raise FarmError("no such shot; create one with `crafter-stage new`", str(path))
        render_dir = (Path(out).resolve() / path.stem) if out else default_render_dir(path)
        if render_dir in render_dirs:
            raise FarmError(f"two shots render into {render_dir}; give shots distinct file names",
                            str(path))
        render_dirs.add(render_dir)
        key = path.stem
        taken = {entry.key for entry in entries}
        key = next(f"{key}-{n}" for n in range(2, len(shots) + 2) if f"{key}-{n}" not in taken) \
            if key in taken else key
        entries.append(ShotEntry(key, str(path), str(render_dir)))
        tasks += [Task(f"{key}/build", key, "build"), Task(f"{key}/encode", key, "encode", depends=[f"{key}/build"])]
    job_id = time.strftime("%Y%m%d-%H%M%S-") + uuid.uuid4().hex[:6]
    folder = _jobs_root(Path(entries[0].render_dir)) / job_id
    job = Job(job_id, str(folder), settings, chunk, engine, retries, gpus, workers, scheduler,
              entries, tasks, render_threads, created=time.time())
    if frames is not None:
        for entry in entries:
            add_render_tasks(job, entry.key, (frames[0], frames[-1]))
    return job


def load_job(where: Path | str) -> Job:
    """Return the job at ``where``: a job.json, its folder, or a job id under a render root.

    A bare id is looked up under ``$CRAFTER_RENDERS/jobs/`` and ``renders/jobs/`` in the
    current folder and its ancestors.
    """
    where = Path(where)
    candidates = [where, where / JOB_FILE]
    if len(where.parts) == 1:
        roots = [Path(os.environ["CRAFTER_RENDERS"])] if os.environ.get("CRAFTER_RENDERS") else []
        roots += [folder / "renders" for folder in (Path.cwd(), *Path.cwd().parents)]
        candidates += [root / "jobs" / where.name / JOB_FILE for root in roots]
    path = next((c for c in candidates if c.is_file() and c.name == JOB_FILE), None)
    if path is None:
        raise FarmError("no such job; pass the job folder that `farm submit` printed", str(where))
    try:
        record = json.loads(path.read_text())
        record["shots"] = [ShotEntry(**{**s, "frames": _pair(s["frames"])}) for s in record["shots"]]
        record["tasks"] = [Task(**{**t, "frames": _pair(t["frames"])}) for t in record["tasks"]]
        record["folder"] = str(path.parent)
        return Job(**record)
    except (ValueError, KeyError, TypeError) as error:
        raise FarmError(f"unreadable job record ({error}); it was not written by `farm submit`",
                        str(path)) from None


def _pair(value) -> tuple[int, int] | None:
    return None if value is None else (int(value[0]), int(value[1]))


def task_file(job: Job, task_id: str) -> Path:
    """Return the path of the state file a task writes while it runs."""
    return Path(job.folder) / "tasks" / (task_id.replace("/", ".") + ".json")


def task_log(job: Job, task: Task) -> Path:
    """Return the task's log: ``<render dir of its shot>/logs/<job id>.<task>.log``."""
    name = task.id.split("/", 1)[1]
    return Path(job.shot(task.shot).render_dir) / "logs" / f"{job.id}.{name}.log"


def read_task_state(job: Job, task_id: str) -> dict:
    """Return what a task last recorded about itself (empty if it never started)."""
    try:
        return json.loads(task_file(job, task_id).read_text())
    except (OSError, ValueError):
        return {}
