"""Speed of the simulation loop against bare `mujoco.mj_step` on the same model, in one run.

    python benchmarks/bench_loop.py [scenario] [--seconds S] [--repeats N] [--no-phases]
                                    [--lanes 1,8,32]

Prints the per-step cost of (a) bare mj_step on the composed world model, (b) the full mjsync
loop (sense, two communication rounds, controllers, disturbances, divergence check, recording
arrays) without the Rerun recording, and their ratio; then (c) where a control step's time goes,
from one more, instrumented run (each phase's timer overhead, calibrated on an empty call, is
subtracted); then (d) the loop with lanes (the scenario B times side by side, as a gain sweep
runs it): us per control step for all lanes, per lane, and per lane against bare mj_step.
Not a test: these machines are shared and noisy, so the numbers are for reading, not
asserting; the best of `--repeats` runs is reported.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import mujoco

from mjsync.controllers import CONTROLLERS
from mjsync.paths import resolve_scenario
from mjsync.runner import Runner
from mjsync.scenario import Loaded, load


def bare_step_us(model: mujoco.MjModel, n: int) -> float:
    data = mujoco.MjData(model)
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(model, data)
    return (time.perf_counter() - t0) / n * 1e6


class Phase:
    """Accumulated wall time and calls of the functions wrapped with `wrap`."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.calls = 0

    def wrap(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        clock = time.perf_counter

        def timed(*args: Any) -> Any:
            t0 = clock()
            out = fn(*args)
            self.seconds += clock() - t0
            self.calls += 1
            return out

        return timed


def _wrapper_overhead_s() -> float:
    """Seconds one `Phase.wrap` call adds (timed on an empty function)."""
    p = Phase()
    f = p.wrap(lambda *a: None)
    n = 200_000
    t0 = time.perf_counter()
    for _ in range(n):
        f(1)
    wrapped = (time.perf_counter() - t0) / n
    g = lambda *a: None  # noqa: E731
    t0 = time.perf_counter()
    for _ in range(n):
        g(1)
    return max(0.0, wrapped - (time.perf_counter() - t0) / n)


def phases(loaded: Loaded, bare_us: float, loop_us: float) -> None:
    """One instrumented run: per control step, where the time goes."""
    runner = Runner(loaded)
    leaders, control, publish, law, dist = Phase(), Phase(), Phase(), Phase(), Phase()
    # instance attributes shadow the methods the loop looks up
    runner._leader_message = leaders.wrap(runner._leader_message)  # type: ignore[method-assign]
    runner._control = control.wrap(runner._control)  # type: ignore[method-assign]
    runner._disturbance = dist.wrap(runner._disturbance)  # type: ignore[method-assign]
    for c in runner.controllers.values():
        c.publish = publish.wrap(c.publish)  # type: ignore[method-assign]
        c.control = law.wrap(c.control)  # type: ignore[method-assign]
    res = runner.run(record_frames=False)
    over = _wrapper_overhead_s()
    n = len(res.t)

    def us(p: Phase, minus: float = 0.0) -> float:
        return (p.seconds - p.calls * over - minus) / n * 1e6

    total = (
        res.loop_time_s / n * 1e6
        - (leaders.calls + control.calls + publish.calls + law.calls + dist.calls) * over / n * 1e6
    )
    inner = publish.seconds + law.seconds + (publish.calls + law.calls) * over
    rows = [
        ("leaders: evaluate q_L, q_L', q_L'' + message", us(leaders)),
        ("controllers: publish (round 1 fields)", us(publish)),
        ("controllers: control (u_i)", us(law)),
        ("comms: sends, receives, inboxes, freeze", us(control, inner)),
        ("disturbance d_i(t)", us(dist)),
        ("mj_step (bare, from above)", bare_us * res.steps / n),
    ]
    rows.append(("loop rest: sensing, recording, checks", total - sum(v for _, v in rows)))
    print(f"  per control step (instrumented run, {n} steps, timer overhead subtracted):")
    for label, v in rows:
        print(f"    {label:45s} {v:7.1f} us  {100 * v / total:5.1f} %")
    print(f"    {'total':45s} {total:7.1f} us")
    print(
        f"  (the un-instrumented loop above: {loop_us:.1f} us/step; the timers slow every phase, "
        "so read the shares)"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default="ch2_sync_rise")
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per repeat")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-phases", action="store_true", help="skip the per-phase breakdown")
    ap.add_argument("--lanes", default="1,8,32", help="lane counts to time (comma-separated)")
    args = ap.parse_args()
    loaded = load(resolve_scenario(args.scenario))
    spec = loaded.spec.model_copy(
        update={"time": loaded.spec.time.model_copy(update={"duration": args.seconds})}
    )
    loaded = type(loaded)(**{**loaded.__dict__, "spec": spec})
    best_loop, best_bare = float("inf"), float("inf")
    for _ in range(args.repeats):
        runner = Runner(loaded)
        res = runner.run(record_frames=False)
        best_loop = min(best_loop, res.loop_time_s / res.steps * 1e6)
        best_bare = min(best_bare, bare_step_us(runner.world.model, res.steps))
    print(
        f"scenario {loaded.spec.name}: {len(loaded.followers)} agents, nv={runner.world.model.nv}"
    )
    print(f"  bare mj_step        {best_bare:8.1f} us/step")
    print(
        f"  mjsync loop         {best_loop:8.1f} us/step (control every {spec.time.control_every})"
    )
    print(f"  ratio loop / bare   {best_loop / best_bare:8.1f}x")
    print(f"  real-time factor    {1e6 * spec.time.dt / best_loop:8.1f}x")
    if not args.no_phases:
        phases(loaded, best_bare, best_loop)
    counts = [int(x) for x in args.lanes.split(",") if x.strip()]
    if counts and CONTROLLERS[loaded.spec.controller.type].lanes:
        print("  lanes (one Runner, B copies of the scenario; per control step):")
        for B in counts:
            best = float("inf")
            for _ in range(args.repeats):
                res = Runner(loaded, lanes=[loaded.gains] * B).run_lanes()
                best = min(best, res[0].loop_time_s / res[0].steps * 1e6)
            print(
                f"    B = {B:3d}  {best:9.1f} us all lanes  {best / B:7.1f} us per lane  "
                f"{best / B / best_bare:5.1f}x bare mj_step per lane"
            )


if __name__ == "__main__":
    main()
