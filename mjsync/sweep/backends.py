"""Where samples run: a local process pool, or Ray tasks on a cluster.

Both run the same evaluation (`mjsync.sweep.evaluate`) on batches of samples (run as lanes of
one simulation where the controller serves them) and yield one record per finished sample, in
finishing order. A sample's record depends on its id and gains only, so the backend, the worker
count and the batch size never change the numbers.

    local   concurrent.futures.ProcessPoolExecutor, `workers` processes, each loading the base
            scenario once (initializer). A worker process that dies (a crash in native code, the
            OOM killer) breaks the pool: the samples that were in flight are rerun one at a time
            in a fresh pool, so the one that kills its worker is recorded as an error and the
            others complete.
    ray     `ray.init(address=...)` joins a running cluster; with no address a local one is
            started with `workers` CPUs. Ray is optional: `pip install "mjsync[ray]"`.
"""

from __future__ import annotations

import collections
import contextlib
import itertools
import os
import signal
from collections.abc import Generator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from mjsync.sweep.evaluate import (
    EvalConfig,
    error_record,
    init_worker,
    run_config_batch,
    run_local_batch,
)

Task = tuple[int, dict[str, float]]
Record = dict[str, Any]
Stream = Generator[Record, None, None]  # close() stops what is still running
BACKENDS = ("local", "ray")
MAX_BATCH = 32  # samples per batch (lanes of one simulation) at the most


def batch_size(n_tasks: int, workers: int, batch: int | None = None) -> int:
    """Samples per batch: `batch` if given, else as many as keep every worker fed with at least
    4 batches (so that the slowest batch does not leave the others idle at the end), at most
    MAX_BATCH."""
    if batch is not None:
        return max(1, batch)
    return max(1, min(MAX_BATCH, -(-n_tasks // (4 * max(1, workers)))))


def chunks(tasks: Sequence[Task], size: int) -> list[list[Task]]:
    """`tasks` in batches of `size`, grouped first by their gains that are not floats (e.g.
    an NN's hidden units), which the lanes of one batch must share (`controllers.base`)."""

    def key(task: Task) -> tuple:
        return tuple(sorted((k, str(v)) for k, v in task[1].items() if not isinstance(v, float)))

    ordered = sorted(tasks, key=key)  # stable: ids stay in order within a group
    out: list[list[Task]] = []
    for _, group in itertools.groupby(ordered, key=key):
        items = list(group)
        out += [items[i : i + size] for i in range(0, len(items), size)]
    return out


class SweepUsageError(Exception):
    """Bad command-line use (not a file's fault): one line, exit 2."""


def default_workers() -> int:
    return os.cpu_count() or 1


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Shut the pool down now: cancel queued samples and end the running ones (their results
    would be thrown away; a resume reruns them)."""
    procs = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


def run_local(
    config: EvalConfig, tasks: Sequence[Task], workers: int, batch: int | None = None
) -> Stream:
    """Evaluate `tasks` on `workers` local processes, in batches; yield records as they
    finish."""
    workers = max(1, min(workers, len(tasks)))
    queue: collections.deque[list[Task]] = collections.deque(
        chunks(tasks, batch_size(len(tasks), workers, batch))
    )
    suspects: collections.deque[list[Task]] = collections.deque()  # in flight when one died
    while queue or suspects:
        isolate = bool(suspects)  # rerun suspects one sample at a time to find the one that kills
        source = suspects if isolate else queue
        cap = 1 if isolate else 2 * workers
        pool = ProcessPoolExecutor(
            max_workers=1 if isolate else workers, initializer=init_worker, initargs=(config,)
        )
        inflight: dict[Future[list[Record]], list[Task]] = {}
        try:
            broken = False
            while not broken:
                while source and len(inflight) < cap:
                    chunk = source.popleft()
                    try:
                        inflight[pool.submit(run_local_batch, chunk)] = chunk
                    except BrokenProcessPool:  # died between two submissions
                        source.appendleft(chunk)
                        break
                if not inflight:
                    break
                done, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for fut in done:
                    chunk = inflight.pop(fut)
                    try:
                        recs = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        if isolate:
                            yield error_record(
                                *chunk[0], "the worker process died running this sample"
                            )
                        else:
                            suspects.extend([task] for task in chunk)
                        continue
                    except Exception as e:  # pickling trouble and the like
                        recs = [error_record(*task, f"{type(e).__name__}: {e}") for task in chunk]
                    yield from recs
            if broken:  # what was still in flight never ran to the end: suspects too
                for chunk in inflight.values():
                    suspects.extend([task] for task in chunk)
                inflight.clear()
        finally:
            if inflight:
                _stop_pool(pool)
            else:
                pool.shutdown(wait=True)


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise SweepUsageError(
            '--backend ray needs Ray, which is not installed: pip install "mjsync[ray]"'
        ) from None
    return ray


class RayBackend:
    """Ray tasks (one CPU each). Joins the cluster at `address`, or starts a private local one
    with `workers` CPUs (and shuts down only what it started)."""

    def __init__(
        self,
        config: EvalConfig,
        workers: int,
        address: str | None = None,
        batch: int | None = None,
    ) -> None:
        ray = self.ray = _import_ray()
        self.config, self.workers, self.batch = config, workers, batch
        self.started = False
        if ray.is_initialized():
            return
        import logging

        prev_term = signal.getsignal(signal.SIGTERM)
        common: dict[str, Any] = {
            "log_to_driver": False,
            "logging_level": logging.WARNING,
            "include_dashboard": False,
        }
        try:
            if address:
                ray.init(address=address, **common)
            else:  # a private local cluster, even if another one is running
                ray.init(
                    address="local",
                    num_cpus=max(1, workers),
                    object_store_memory=200 * 1024 * 1024,
                    **common,
                )
        except Exception as e:
            where = f"the Ray cluster at {address}" if address else "a local Ray cluster"
            msg = f"{type(e).__name__}: {e}".splitlines()[0]
            raise SweepUsageError(f"cannot start or join {where}: {msg}") from None
        finally:
            signal.signal(signal.SIGTERM, prev_term)  # ray.init replaces the driver's handler
        self.started = True

    def results(self, tasks: Sequence[Task]) -> Stream:
        """Evaluate `tasks` in batches; yield records as they finish (at most 2 batches per
        CPU in flight)."""
        ray = self.ray
        remote = ray.remote(num_cpus=1, max_retries=1)(run_config_batch)
        inflight: dict[Any, list[Task]] = {}
        try:
            cfg_ref = ray.put(self.config)
            cpus = int(ray.cluster_resources().get("CPU", self.workers) or self.workers)
            queue = collections.deque(chunks(tasks, batch_size(len(tasks), cpus, self.batch)))
            cap = 2 * max(1, cpus)
            while queue or inflight:
                while queue and len(inflight) < cap:
                    chunk = queue.popleft()
                    inflight[remote.remote(cfg_ref, chunk)] = chunk
                ready, _ = ray.wait(list(inflight), num_returns=1)
                for ref in ready:
                    chunk = inflight.pop(ref)
                    try:
                        recs = ray.get(ref)
                    except Exception as e:  # the worker died or the task could not run
                        msg = f"{type(e).__name__}: {e}".splitlines()[0]
                        recs = [error_record(*task, f"ray: {msg}") for task in chunk]
                    yield from recs
        finally:
            for ref in inflight:
                with contextlib.suppress(Exception):  # best effort on the way out
                    ray.cancel(ref, force=True)

    def close(self) -> None:
        if self.started:
            self.ray.shutdown()
            self.started = False


class LocalBackend:
    """`run_local` behind the same interface as RayBackend."""

    def __init__(self, config: EvalConfig, workers: int, batch: int | None = None) -> None:
        self.config, self.workers, self.batch = config, workers, batch

    def results(self, tasks: Sequence[Task]) -> Stream:
        return run_local(self.config, tasks, self.workers, self.batch)

    def close(self) -> None:
        pass  # the pool lives and dies with its generator


def start_backend(
    backend: str,
    config: EvalConfig,
    workers: int,
    address: str | None = None,
    batch: int | None = None,
) -> LocalBackend | RayBackend:
    """The backend, started (Ray: cluster joined or started), or SweepUsageError."""
    if batch is not None and batch < 1:
        raise SweepUsageError(f"--batch must be at least 1, not {batch}")
    if backend == "local":
        if address:
            raise SweepUsageError("--address is for --backend ray")
        return LocalBackend(config, workers, batch)
    if backend == "ray":
        return RayBackend(config, workers, address, batch)
    raise SweepUsageError(f"unknown backend '{backend}' (backends: {', '.join(BACKENDS)})")
