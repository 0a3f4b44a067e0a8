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
sample it evaluates.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from mjsync import metrics as met
from mjsync.controllers import CONTROLLERS, Gains
from mjsync.outputs import json_safe
from mjsync.runner import Runner
from mjsync.scenario import CheckSpec, Loaded, parse, resolve

STATUSES = ("ok", "infeasible", "diverged", "error")
AbortHook = Callable[[float, np.ndarray], str | None]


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


def make_abort(
    constraints: tuple[CheckSpec, ...], windows: dict[str, tuple[float, float]], coords: list[str]
) -> AbortHook | None:
    """An abort hook for the upper bounds on effort metrics; None if there are none.

    It fires at a control step inside the metric's window (`metrics.window_mask`) whose u makes
    the metric exceed its bound, which is exactly when the full run's metric would fail."""
    eps = met.WINDOW_EPS  # the closed-window tolerance of metrics.window_mask
    tests: list[tuple[float, float, Callable[[np.ndarray], str | None]]] = []
    m = len(coords)
    for c in constraints:
        if c.max is None:
            continue
        if c.metric == "max_abs_u":
            bound = [float(b) for b in (c.max if isinstance(c.max, list) else [c.max] * m)]
            tiled: dict[int, list[float]] = {}

            def test(U: np.ndarray, bound: list[float] = bound, tiled: dict = tiled) -> str | None:
                # plain floats: on a (agents x m) array this is ~4x faster than numpy ufuncs
                vals = U.ravel().tolist()
                flat = tiled.get(len(vals)) or tiled.setdefault(len(vals), bound * U.shape[0])
                for k, (x, b) in enumerate(zip(vals, flat, strict=True)):
                    if x > b or -x > b:
                        j = k % m
                        peak = float(np.abs(U[:, j]).max())
                        return f"max_abs_u[{coords[j]}] = {peak:.4g} > {bound[j]:g}"
                return None

        elif c.metric == "max_u_norm":
            b = float(c.max)  # type: ignore[arg-type]

            def test(U: np.ndarray, b: float = b) -> str | None:
                peak = float(np.linalg.norm(U, axis=1).max())  # as metrics.max_u_norm
                return f"max_u_norm = {peak:.4g} > {b:g}" if peak > b else None

        else:
            continue
        w = windows[c.metric]
        tests.append((w[0] - eps, w[1] + eps, test))
    if not tests:
        return None

    def abort(t: float, U: np.ndarray) -> str | None:
        for lo, hi, test in tests:
            if lo <= t <= hi:
                why = test(U)
                if why is not None:
                    return f"{why} at t = {t:.4g} s"
        return None

    return abort


class Context:
    """The base scenario loaded once per worker process, ready to evaluate samples."""

    def __init__(self, config: EvalConfig) -> None:
        from pathlib import Path

        self.config = config
        file = Path(config.base_file)
        self.base: Loaded = resolve(parse(config.base_raw, file), file)
        ctl = self.base.spec.controller
        self.model: type[Gains] = CONTROLLERS[ctl.type].GainsModel
        self.raw_gains = {i: {**ctl.gains, **ctl.per_agent.get(i, {})} for i in self.base.followers}
        self.abort = make_abort(config.constraints, self.base.windows, list(self.base.plant.coords))

    def with_gains(self, gains: dict[str, float]) -> Loaded:
        """The base scenario with `gains` replacing the swept gains of every follower."""
        new = {i: self.model.model_validate({**raw, **gains}) for i, raw in self.raw_gains.items()}
        return dataclasses.replace(self.base, gains=new)

    def evaluate(self, sid: int, gains: dict[str, float]) -> dict[str, Any]:
        """Run sample `sid`; never raises (an exception becomes status "error")."""
        t0, c0 = time.perf_counter(), time.process_time()
        cfg = self.config
        rec = error_record(sid, gains, None)
        try:
            loaded = self.with_gains(gains)
            result = Runner(loaded).run(record_frames=False, abort=self.abort)
            values = met.compute(result, loaded.windows)
            cost = values[cfg.cost]
            rec["metrics"] = json_safe(values)
            rec["steps"] = result.steps
            rec["cost"] = json_safe(float(cost))  # type: ignore[arg-type]
            failed = [met.evaluate(c, values) for c in cfg.constraints]
            failed = [c for c in failed if not c.passed]
            if result.divergence is not None:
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
        except Exception as e:  # one bad sample must not kill the sweep
            rec["status"], rec["reason"] = "error", f"{type(e).__name__}: {e}".replace("\n", " ")
            rec["metrics"] = rec["cost"] = None
            rec["feasible"] = False
        rec["wall_s"] = time.perf_counter() - t0
        rec["cpu_s"] = time.process_time() - c0  # below wall_s: the core was shared
        return rec


# ------------------------------------------------------------- per-process state (workers)
_CONTEXTS: dict[str, Context] = {}


def context(config: EvalConfig) -> Context:
    """The cached context of this process for `config`'s base scenario."""
    ctx = _CONTEXTS.get(config.base_digest)
    if ctx is None or ctx.config != config:
        ctx = _CONTEXTS[config.base_digest] = Context(config)
    return ctx


_LOCAL: Context | None = None


def init_worker(config: EvalConfig) -> None:
    """ProcessPoolExecutor initializer: load the base scenario once for this process. Ctrl-C is
    the driver's business (it flushes and stops the workers), and SIGTERM is a plain kill."""
    global _LOCAL
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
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


def run_local_task(sid: int, gains: dict[str, float]) -> dict[str, Any]:
    assert _LOCAL is not None, "init_worker did not run in this process"
    return _LOCAL.evaluate(sid, gains)


def run_config_task(config: EvalConfig, sid: int, gains: dict[str, float]) -> dict[str, Any]:
    """The same evaluation for backends without an initializer (Ray tasks)."""
    return context(config).evaluate(sid, gains)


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
