"""Speed of the simulation loop against bare `mujoco.mj_step` on the same model, in one run.

    python benchmarks/bench_loop.py [scenario] [--seconds S]

Prints the per-step cost of (a) bare mj_step on the composed world model, (b) the full mjsync
loop (sense, two communication rounds, controllers, disturbances, divergence check, recording
arrays) without the Rerun recording, and their ratio. Not a test: these machines are shared and
noisy, so the numbers are for reading, not asserting.
"""

from __future__ import annotations

import argparse
import time

import mujoco

from mjsync.paths import resolve_scenario
from mjsync.runner import Runner
from mjsync.scenario import load


def bare_step_us(model: mujoco.MjModel, n: int) -> float:
    data = mujoco.MjData(model)
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(model, data)
    return (time.perf_counter() - t0) / n * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default="ch2_sync_rise")
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per repeat")
    ap.add_argument("--repeats", type=int, default=3)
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


if __name__ == "__main__":
    main()
