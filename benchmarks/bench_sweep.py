"""Sweep throughput with 1 worker against N workers on the same samples, in one run.

    python benchmarks/bench_sweep.py [SWEEP.yaml] [--budget 128] [--batch 16] [--workers 2]
                                     [--repeats 3] [--backend local]

Runs samples 0 .. budget-1 of the sweep (default: the seed's Sec. 2.4 RISE sweep,
scenarios/sweeps/ch2_rise.yaml, 10 s per sample), in batches of `--batch` lanes (the same for
both, so that the ratio is the pool's alone), with 1 worker and with `--workers`, alternately
`--repeats` times (the machine's background load drifts; alternating exposes both settings to
it alike), each into a fresh temporary folder. For every repeat it prints samples/s for both
(wall time of the whole `run_sweep`, pool start-up included), their ratio, the parallel
efficiency (sum of the samples' own run times over workers x wall time: how well the pool keeps
its workers fed), the CPU time the samples got over their wall time (below 100 %: the cores
were shared with other processes), and from those the speed-up the pool would give on cores of
its own (an estimate, labelled as such); then the median speed-up over the repeats. The issue's
target is a ratio >= 1.8 with 2 workers on the 2-core development machine. Not a test: these
machines are shared and noisy, so the numbers are for reading, not asserting; the per-sample
metrics are checked to be equal.
"""

from __future__ import annotations

import argparse
import io
import statistics
import tempfile
import time
from pathlib import Path

from mjsync.sweep import load_sweep, run_sweep

ROOT = Path(__file__).resolve().parents[1]


TIMES = ("wall_s", "cpu_s")


def measure(
    sweep_file: Path, budget: int, workers: int, backend: str, batch: int
) -> tuple[float, float, float, dict[int, dict]]:
    sweep = load_sweep(sweep_file, budget=budget)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        outcome = run_sweep(
            sweep,
            Path(tmp),
            backend=backend,
            workers=workers,
            progress=io.StringIO(),
            tty=False,
            batch=batch,
        )
        wall = time.perf_counter() - t0
    busy = sum(r["wall_s"] for r in outcome.records.values())
    cpu = sum(r["cpu_s"] for r in outcome.records.values())
    return wall, busy, cpu, outcome.records


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep", nargs="?", default=str(ROOT / "scenarios/sweeps/ch2_rise.yaml"))
    ap.add_argument("--budget", type=int, default=128)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--backend", choices=("local", "ray"), default="local")
    args = ap.parse_args()
    sweep_file = Path(args.sweep)
    print(
        f"sweep {sweep_file.name}: {args.budget} samples in batches of {args.batch}, "
        f"backend {args.backend}"
    )
    ratios, equal = [], True
    for rep in range(args.repeats):
        rows = []
        records = []
        for w in (1, args.workers):
            wall, busy, cpu, recs = measure(sweep_file, args.budget, w, args.backend, args.batch)
            rows.append((w, wall, busy, cpu))
            records.append(
                {k: {x: v for x, v in r.items() if x not in TIMES} for k, r in recs.items()}
            )
        print(f" repeat {rep + 1} of {args.repeats}")
        for w, wall, busy, cpu in rows:
            print(
                f"  {w} worker{'s' if w > 1 else ' '}  {wall:7.1f} s  {args.budget / wall:6.3f} "
                f"samples/s  {busy / args.budget:5.2f} s/sample  workers busy "
                f"{busy / (w * wall):4.0%}  CPU/wall in samples {cpu / busy:4.0%}"
            )
        (_, w1, b1, c1), (n, wn, bn, cn) = rows
        ratios.append(w1 / wn)
        print(f"  speed-up {args.workers} vs 1 worker: {w1 / wn:.2f}x (measured)")
        # what the pool would give on cores of its own: n workers, each busy bn / (n wn) of the
        # time, each sample costing cn / budget CPU seconds instead of c1 / budget
        idle = n * (bn / (n * wn)) / (b1 / w1) * (c1 / cn)
        print(
            f"  CPU s/sample {c1 / args.budget:.2f} (1 worker) vs {cn / args.budget:.2f} "
            f"({n} workers): on unshared cores the speed-up would be about {idle:.2f}x"
        )
        equal = equal and records[0] == records[1]
    print(
        f"median speed-up {args.workers} vs 1 worker over {args.repeats} repeats: "
        f"{statistics.median(ratios):.2f}x (each: {', '.join(f'{r:.2f}' for r in ratios)})"
    )
    print(f"per-sample metrics equal across worker counts: {equal}")


if __name__ == "__main__":
    main()
