"""Evaluating one sweep sample: the base scenario with the sample's gains, run and measured.

Every follower gets the base scenario's gains for it (`controller.gains` plus its
`controller.per_agent` entry) with the swept gains replaced by the sample's, validated by the
controller's `GainsModel`. The run uses the runner's `abort(t, U)` hook: an upper bound on an
effort metric (`max_abs_u`, `max_u_norm`) is a running maximum over its window, so the first
control step inside the window that breaks it decides the sample is infeasible and the run stops
there (the seed rejects such samples anyway; stopping early saves most of their cost).

Status of a sample:
    ok          ran to the end, no divergence, every constraint met, finite cost (feasible)
    infeasible  a constraint is violated (including an early abort); metrics of the truncated run
    diverged    `Result.divergence` (non-finite or out-of-bound state, bad acceleration)
    error       an exception (its text is the reason); metrics null

A worker process builds one `Context` per base scenario (by digest) and reuses it for every
sample it evaluates. Samples come in batches (`evaluate_batch`): they run as the lanes of one
`Runner` (`mjsync.runner`), which gives each exactly the numbers of its own run; a batch's time
is shared out evenly among its samples (`wall_s`, `cpu_s`). Should a batch fail as a whole, its
samples are evaluated again one by one.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import signal
import threading
import time
from dataclasses import dataclass
from typing import Any

from mjsync import metrics as met
from mjsync.controllers import Gains, get_law
from mjsync.loop.hooks import EffortBound
from mjsync.outputs import json_safe
from mjsync.runner import Result, Runner
from mjsync.scenario import CheckSpec, Loaded, parse, resolve
from mjsync.sweep.cost import cost_of

STATUSES = ("ok", "infeasible", "diverged", "error")


@dataclass(frozen=True)
class EvalConfig:
    """Everything a worker needs, picklable and independent of the driver's file system (a Ray
    node elsewhere gets the base scenario's content, not its path)."""

    base_raw: dict[str, Any]
    base_file: str
    base_digest: str
    cost: str
    constraints: tuple[CheckSpec, ...]


def _fmt(v: float | list[float]) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"
    return f"{v:.4g}"


def effort_hooks(
    constraints: tuple[CheckSpec, ...], windows: dict[str, tuple[float, float]], coords: list[str]
) -> list[EffortBound]:
    """One `EffortBound` hook per upper bound on an effort metric (`max_abs_u`, `max_u_norm`):
    it stops a sample at the first control step inside the metric's window whose u makes the
    metric exceed its bound, which is exactly when that sample's full run would fail."""
    return [
        EffortBound(c.metric, c.max, windows[c.metric], coords)  # type: ignore[arg-type]
        for c in constraints
        if c.max is not None and c.metric in ("max_abs_u", "max_u_norm")
    ]


class Context:
    """The base scenario loaded once per worker process, ready to evaluate samples."""

    def __init__(self, config: EvalConfig) -> None:
        from pathlib import Path

        self.config = config
        file = Path(config.base_file)
        self.base: Loaded = resolve(parse(config.base_raw, file), file)
        ctl = self.base.spec.controller
        self.model: type[Gains] = get_law(ctl.type).GainsModel
        self.raw_gains = {i: {**ctl.gains, **ctl.per_agent.get(i, {})} for i in self.base.followers}
        self.hooks = effort_hooks(
            config.constraints, self.base.windows, list(self.base.plant.coords)
        )

    def with_gains(self, gains: dict[str, float]) -> Loaded:
        """The base scenario with `gains` replacing the swept gains of every follower."""
        new = {i: self.model.model_validate({**raw, **gains}) for i, raw in self.raw_gains.items()}
        return dataclasses.replace(self.base, gains=new)

    def evaluate(self, sid: int, gains: dict[str, float]) -> dict[str, Any]:
        """Run sample `sid` alone; never raises (an exception becomes status "error")."""
        t0, c0 = time.perf_counter(), time.process_time()
        rec = error_record(sid, gains, None)
        try:
            loaded = self.with_gains(gains)
            result = Runner(loaded, hooks=self.hooks, trace=False).run()[0]
            self._fill(rec, result, loaded)
        except Exception as e:  # one bad sample must not kill the sweep
            _fail(rec, e)
        rec["wall_s"] = time.perf_counter() - t0
        rec["cpu_s"] = time.process_time() - c0  # below wall_s: the core was shared
        return rec

    def evaluate_batch(self, tasks: list[tuple[int, dict[str, float]]]) -> list[dict[str, Any]]:
        """Run the samples `tasks` ((id, gains) each), as lanes where the controller serves
        them; never raises. Records in the order of `tasks`."""
        if len(tasks) == 1:
            return [self.evaluate(sid, gains) for sid, gains in tasks]
        out: dict[int, dict[str, Any]] = {}
        members: list[tuple[int, dict[str, float], Loaded]] = []
        for sid, gains in tasks:
            try:
                members.append((sid, gains, self.with_gains(gains)))
            except Exception:  # invalid gains: the single evaluation records why
                out[sid] = self.evaluate(sid, gains)
        if members:
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                runner = Runner(
                    self.base,
                    lanes=[ld.gains for _, _, ld in members],
                    hooks=self.hooks,
                    trace=False,
                )
                results: list[Result] | None = runner.run()
            except Exception:  # the batch failed as a whole: one by one, each says why
                results = None
                for sid, gains, _ in members:
                    out[sid] = self.evaluate(sid, gains)
            if results is not None:
                wall = (time.perf_counter() - t0) / len(members)
                cpu = (time.process_time() - c0) / len(members)
                for (sid, gains, loaded), result in zip(members, results, strict=True):
                    rec = error_record(sid, gains, None)
                    try:
                        self._fill(rec, result, loaded)
                    except Exception as e:
                        _fail(rec, e)
                    rec["wall_s"], rec["cpu_s"] = wall, cpu
                    out[sid] = rec
        return [out[sid] for sid, _ in tasks]

    def _fill(self, rec: dict[str, Any], result: Result, loaded: Loaded) -> None:
        """The record of a finished run: metrics, cost, status and reason."""
        cfg = self.config
        values = met.compute(
            result, loaded.windows, loaded.plant, graph=loaded.graph, instances=loaded.instances
        )
        rec["metrics"] = json_safe(values)
        rec["steps"] = result.steps
        rec["cost"] = json_safe(cost_of(cfg.cost, values))
        failed = [met.evaluate(c, values) for c in cfg.constraints]
        failed = [c for c in failed if not c.passed]
        if result.failed is not None:
            rec["status"], rec["reason"] = "error", result.failed
        elif result.divergence is not None:
            rec["status"], rec["reason"] = "diverged", str(result.divergence)
        elif result.aborted is not None:
            rec["status"], rec["reason"] = "infeasible", f"stopped early: {result.aborted}"
        elif failed:
            c = failed[0]
            rec["status"] = "infeasible"
            rec["reason"] = f"{c.name} = {_fmt(c.value)} violates {c.bound}"  # type: ignore[arg-type]
        elif rec["cost"] is None:
            rec["reason"] = f"cost {cfg.cost} is not finite"
        else:
            rec["status"], rec["feasible"] = "ok", True


def _fail(rec: dict[str, Any], e: Exception) -> None:
    rec["status"], rec["reason"] = "error", f"{type(e).__name__}: {e}".replace("\n", " ")
    rec["metrics"] = rec["cost"] = None
    rec["feasible"] = False


# ------------------------------------------------------------- per-process state (workers)
_CONTEXTS: dict[str, Context] = {}


def context(config: EvalConfig) -> Context:
    """The cached context of this process for `config`'s base scenario."""
    ctx = _CONTEXTS.get(config.base_digest)
    if ctx is None or ctx.config != config:
        ctx = _CONTEXTS[config.base_digest] = Context(config)
    return ctx


_LOCAL: Context | None = None


# the driver's sweep lock as (descriptor, device, inode): a forked worker closes its copy
INHERITED: set[tuple[int, int, int]] = set()


def init_worker(config: EvalConfig) -> None:
    """ProcessPoolExecutor initializer: load the base scenario once for this process. Ctrl-C is
    the driver's business (it flushes and stops the workers), and SIGTERM is a plain kill."""
    global _LOCAL
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    for fd, dev, ino in INHERITED:
        with contextlib.suppress(OSError):
            st = os.fstat(fd)
            if (st.st_dev, st.st_ino) == (dev, ino):  # still the lock file, not a reused number
                os.close(fd)
    _exit_with_parent()
    _LOCAL = context(config)


def _exit_with_parent(period_s: float = 1.0) -> None:
    """End this worker when the driver dies without stopping it (SIGKILL, OOM killer): a
    forked worker holds its own copy of the task pipe, so it would otherwise wait forever."""
    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(period_s)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="mjsync-sweep-parent-watch", daemon=True).start()


Task = tuple[int, dict[str, float]]


def run_local_batch(tasks: list[Task]) -> list[dict[str, Any]]:
    assert _LOCAL is not None, "init_worker did not run in this process"
    return _LOCAL.evaluate_batch(tasks)


def run_config_batch(config: EvalConfig, tasks: list[Task]) -> list[dict[str, Any]]:
    """The same evaluation for backends without an initializer (Ray tasks)."""
    return context(config).evaluate_batch(tasks)


def error_record(sid: int, gains: dict[str, float], reason: str | None) -> dict[str, Any]:
    """The record of a sample whose evaluation could not even report back (a worker died);
    also the starting record of every evaluation (status "error" until it completes)."""
    return {
        "id": sid,
        "gains": gains,
        "status": "error",
        "metrics": None,
        "feasible": False,
        "cost": None,
        "wall_s": 0.0,
        "cpu_s": 0.0,
        "reason": None if reason is None else reason.replace("\n", " "),
        "steps": None,
    }
