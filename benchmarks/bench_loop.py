"""Speed of the simulation loop against bare `mujoco.mj_step` on the same model, in one run.

    python benchmarks/bench_loop.py [--json] [--repeats N] [--cases a,b,...]

Cases (us per control step; for lanes, per lane):
    ch2_sync_rise           4 arms, B = 1, the scenario's 10 s
    ch2_sync_rise+record    the same with the Rerun recording: the loop's time plus the whole
                            cost of writing recording.rrd after the run (poses included; rerun
                            imported beforehand)
    ch2_sync_rise@32        4 arms, B = 32 lanes (a gain sweep's batch)
    scale_ring_arms_256     256 arms on a ring with chords, B = 1, 2 s
    scale_ring_arms_1024    the same ring with 1,024 arms, B = 1, 2 s; also the time to load the
                            scenario and build the Runner (world, arrays)
    ch2_formation_ships     4 CyberShip II (hydrodynamics hook at every physics step), the 30 s
    scale_formation_ships_32  32 ships on a ring, B = 1, the scenario's 30 s
    ch3_containment_auvs    5 REMUS 100 AUVs, 4 leaders, body-frame disturbances, 20 s of the 100
    ch4_delay_arms_c        4 arms, jittered delays on 9 links (Table 4-2), the delayed PD law
                            with its echo rows, B = 1, the scenario's 20 s
    ch4_delay_arms_c@32     the same, B = 32 lanes (a Table 4-3 grid sweep's batch)
    ch5_reputation          4 Chapter 5 agents (kappa terms as a hook at every physics step),
                            corrupted broadcasts, 20 Hz sensing, the trust and reputation law
                            with its edge trace, B = 1, the scenario's 180 s

`bare_us` is a Python loop of `mujoco.mj_step` on the same compiled model (same integrator and
time step) from the scenario's initial state, `loop_us` mjsync's whole loop (chunks, tables of
leaders and disturbances, kernel, hooks, recorded arrays), both measured in this run, repeats
alternating, medians reported; ratio = loop_us / bare_us. The compiled kernels are loaded
(or compiled) by a warm-up run first. Not a test: these machines are shared and noisy; read
the numbers, do not assert them.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import mujoco

from mjsync.outputs import write_recording
from mjsync.paths import resolve_scenario
from mjsync.runner import Runner
from mjsync.scenario import Loaded, load, parse, read_scenario, resolve


def with_duration(loaded: Loaded, seconds: float | None) -> Loaded:
    if seconds is None:
        return loaded
    spec = loaded.spec.model_copy(
        update={"time": loaded.spec.time.model_copy(update={"duration": seconds})}
    )
    return dataclasses.replace(loaded, spec=spec)


def ring(count: int) -> Loaded:
    """scale_ring_arms_256 with `count` arms (the same generator, seed and gains)."""
    file = resolve_scenario("scale_ring_arms_256")
    raw = read_scenario(file)
    raw["agents"]["count"] = count
    raw["name"] = f"scale_ring_arms_{count}"
    return resolve(parse(raw, file), file)


def bare_us(model: mujoco.MjModel, qpos0, n: int) -> float:
    d = mujoco.MjData(model)
    d.qpos[:] = qpos0
    step = mujoco.mj_step
    t0 = time.perf_counter()
    for _ in range(n):
        step(model, d)
    return (time.perf_counter() - t0) / n * 1e6


def loop_us(loaded: Loaded, lanes: int, record: bool) -> tuple[float, int, Runner]:
    runner = Runner(loaded, lanes=[loaded.gains] * lanes)
    res = runner.run(record_frames=record)[0]
    seconds = res.loop_time_s
    if record:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            write_recording(Path(tmp) / "recording.rrd", runner, res)
            seconds += time.perf_counter() - t0
    n = len(res.t)
    return seconds / n / lanes * 1e6, n, runner


def case(name: str, loaded: Loaded, lanes: int, record: bool, repeats: int) -> dict:
    _, n, runner = loop_us(loaded, lanes, record)  # warm-up: kernels loaded, caches warm
    model, qpos0 = runner.world.model, runner.world.data.qpos.copy()
    n_steps = n * loaded.spec.time.control_every
    bares, loops = [], []
    for _ in range(repeats):
        bares.append(bare_us(model, qpos0, n_steps) * loaded.spec.time.control_every)
        loops.append(loop_us(loaded, lanes, record)[0])
    b, u = statistics.median(bares), statistics.median(loops)
    return {
        "case": name,
        "agents": len(loaded.followers),
        "lanes": lanes,
        "record": record,
        "bare_us": round(b, 3),
        "loop_us": round(u, 3),
        "ratio": round(u / b, 3),
    }


def build_times(make, repeats: int) -> dict:
    loads, builds = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        loaded = make()
        t1 = time.perf_counter()
        Runner(loaded)
        t2 = time.perf_counter()
        loads.append(t1 - t0)
        builds.append(t2 - t1)
    return {"load_s": round(statistics.median(loads), 3),
            "build_s": round(statistics.median(builds), 3)}  # fmt: skip


CASES = ("ch2_sync_rise", "ch2_sync_rise+record", "ch2_sync_rise@32",
         "scale_ring_arms_256", "scale_ring_arms_1024", "ch2_formation_ships",
         "scale_formation_ships_32", "ch3_containment_auvs", "ch4_delay_arms_c",
         "ch4_delay_arms_c@32", "ch5_reputation")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", action="store_true", help="print one JSON list of records")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cases", default=",".join(CASES))
    args = ap.parse_args()
    out = []
    rise = load(resolve_scenario("ch2_sync_rise"))
    for name in args.cases.split(","):
        if name == "ch2_sync_rise":
            rec = case(name, rise, 1, False, args.repeats)
        elif name == "ch2_sync_rise+record":
            rec = case("ch2_sync_rise", rise, 1, True, args.repeats)
        elif name == "ch2_sync_rise@32":
            rec = case("ch2_sync_rise", rise, 32, False, args.repeats)
        elif name == "scale_ring_arms_256":
            rec = case(name, with_duration(ring(256), 2.0), 1, False, args.repeats)
        elif name == "scale_ring_arms_1024":
            rec = case(name, with_duration(ring(1024), 2.0), 1, False, args.repeats)
            rec.update(build_times(lambda: ring(1024), args.repeats))
        elif name in ("ch2_formation_ships", "scale_formation_ships_32", "ch5_reputation"):
            rec = case(name, load(resolve_scenario(name)), 1, False, args.repeats)
        elif name == "ch3_containment_auvs":
            rec = case(name, with_duration(load(resolve_scenario(name)), 20.0), 1, False,
                       args.repeats)  # fmt: skip
        elif name in ("ch4_delay_arms_c", "ch4_delay_arms_c@32"):
            lanes = 32 if name.endswith("@32") else 1
            rec = case("ch4_delay_arms_c", load(resolve_scenario("ch4_delay_arms_c")), lanes,
                       False, args.repeats)  # fmt: skip
        else:
            sys.exit(f"unknown case {name!r} (cases: {', '.join(CASES)})")
        out.append(rec)
        if not args.json:
            extra = (f"  load {rec['load_s']:.2f} s, build {rec['build_s']:.2f} s"
                     if "load_s" in rec else "")  # fmt: skip
            print(
                f"{rec['case']:22s} agents {rec['agents']:5d}  lanes {rec['lanes']:3d}  "
                f"record {'yes' if rec['record'] else 'no ':3s}  bare {rec['bare_us']:8.2f} us  "
                f"loop {rec['loop_us']:8.2f} us  ratio {rec['ratio']:5.2f}x{extra}",
                flush=True,
            )
    if args.json:
        print(json.dumps(out))


if __name__ == "__main__":
    main()
