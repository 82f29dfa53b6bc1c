"""Engines that run a job's tasks: a local process pool, or Dask distributed.

Both give the same small interface to the job runner: ``submit(task_id) -> future`` whose
result is the task's result after its retries, ``wait(futures, timeout) -> done`` and
``outcome(future) -> (result, error)``. Dask is imported only when the dask engine is used.
"""
from __future__ import annotations

import logging
import threading
import uuid
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context
from pathlib import Path

from pipeline.farm.job import FarmError, Job, default_workers
from pipeline.farm.tasks import run_task


class LocalEngine:
    """Tasks in a pool of ``workers`` spawned processes; a failed task is retried ``retries`` times.

    A worker that dies breaks a process pool, so the pool is replaced and the tasks that were
    running in it are retried (their finished frames are kept).
    """

    def __init__(self, job: Job):
        self.folder = job.folder
        self.retries = job.retries
        self.workers = job.workers or default_workers()
        self._lock = threading.Lock()
        self._pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"))

    def submit(self, task_id: str) -> Future:
        """Return a future of ``run_task(job, task_id)`` that resolves after the task's retries."""
        outer: Future = Future()
        self._attempt(outer, task_id, self.retries)
        return outer

    def _attempt(self, outer: Future, task_id: str, retries_left: int) -> None:
        with self._lock:
            pool = self._pool
        try:
            inner = pool.submit(run_task, self.folder, task_id)
        except (BrokenProcessPool, RuntimeError):
            pool = self._replace(pool)
            inner = pool.submit(run_task, self.folder, task_id)
        inner.add_done_callback(lambda done: self._finished(outer, task_id, retries_left, pool, done))

    def _finished(self, outer: Future, task_id: str, retries_left: int, pool, inner: Future) -> None:
        error = inner.exception()
        if error is None:
            outer.set_result(inner.result())
            return
        if isinstance(error, BrokenProcessPool):
            self._replace(pool)
        if retries_left > 0:
            self._attempt(outer, task_id, retries_left - 1)
        else:
            outer.set_exception(error)

    def _replace(self, broken: ProcessPoolExecutor) -> ProcessPoolExecutor:
        with self._lock:
            if self._pool is broken:
                broken.shutdown(wait=False)
                self._pool = self._new_pool()
            return self._pool

    @staticmethod
    def wait(futures: list, timeout: float) -> set:
        """Return the futures that are done, waiting up to ``timeout`` seconds for the first."""
        return wait(futures, timeout=timeout, return_when=FIRST_COMPLETED).done

    @staticmethod
    def outcome(future) -> tuple[dict | None, BaseException | None]:
        """Return (result, None) of a finished task or (None, the error that failed it)."""
        error = future.exception()
        return (None, error) if error is not None else (future.result(), None)

    def close(self) -> None:
        """Stop the worker processes (waiting for running tasks)."""
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskEngine:
    """Tasks on a Dask cluster: a running scheduler, or a ``LocalCluster`` bound to 127.0.0.1.

    Dask retries a failed task ``retries`` times, possibly on another worker, and reschedules
    the task of a worker that dies (up to ``distributed.scheduler.allowed-failures``). With
    ``gpus``, a task needs that much of the worker resource ``GPU``
    (``dask worker ... --resources GPU=1``).
    """

    def __init__(self, job: Job):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise FarmError("the dask engine needs Dask distributed: "
                            "pip install 'dask[distributed]'", "--engine dask") from None
        self.folder = job.folder
        self.retries = job.retries
        self.resources = {"GPU": job.gpus} if job.gpus else None
        self.cluster = None
        if job.scheduler:
            try:
                self.client = Client(job.scheduler, timeout=30)
            except OSError as error:
                raise FarmError(f"cannot reach the Dask scheduler ({error}); start one with "
                                "`dask scheduler` and workers with `dask worker ADDRESS`",
                                job.scheduler) from None
        else:
            scratch = Path(job.folder).parents[1] / ".dask-scratch"
            self.cluster = LocalCluster(n_workers=job.workers or default_workers(),
                                        threads_per_worker=1, host="127.0.0.1",
                                        dashboard_address=None, local_directory=str(scratch),
                                        resources=self.resources, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)

    def submit(self, task_id: str):
        """Return a Dask future of ``run_task(job, task_id)``."""
        return self.client.submit(run_task, self.folder, task_id, key=f"{task_id}-{uuid.uuid4().hex[:8]}",
                                  pure=False, retries=self.retries, resources=self.resources)

    @staticmethod
    def wait(futures: list, timeout: float) -> set:
        """Return the futures that are done, waiting up to ``timeout`` seconds for the first."""
        from distributed import wait as dask_wait

        try:
            return set(dask_wait(futures, timeout=timeout, return_when="FIRST_COMPLETED").done)
        except TimeoutError:
            return set()

    @staticmethod
    def outcome(future) -> tuple[dict | None, BaseException | None]:
        """Return (result, None) of a finished task or (None, the error that failed it)."""
        if future.status == "finished":
            return future.result(), None
        if future.status == "cancelled":
            return None, FarmError("cancelled by the Dask scheduler", future.key)
        return None, future.exception()

    def close(self) -> None:
        """Disconnect; stop the LocalCluster and its worker processes if this engine started it."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def open_engine(job: Job) -> LocalEngine | DaskEngine:
    """Return the engine the job names, started."""
    return DaskEngine(job) if job.engine == "dask" else LocalEngine(job)
