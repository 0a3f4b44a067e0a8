"""Running a sweep end to end: check the folder, schedule the missing samples on a backend,
stream their records to results.jsonl, show progress, and write summary.json and best.yaml.

Interrupting (Ctrl-C, SIGTERM) stops the workers, keeps every record that finished (each is on
disk before it is counted), writes the summary of what is there and re-raises; a `--resume`
then runs only the samples without a record.
"""

from __future__ import annotations

import contextlib
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, TextIO

from mjsync.outputs import write_json
from mjsync.scenario import ScenarioError
from mjsync.sweep import results as res
from mjsync.sweep.backends import default_workers, start_backend
from mjsync.sweep.evaluate import INHERITED, Context, EvalConfig
from mjsync.sweep.progress import Progress
from mjsync.sweep.report import best_of, best_yaml, summary
from mjsync.sweep.spec import Sweep


@dataclass
class Outcome:
    sweep: Sweep
    out: Path
    records: dict[int, dict[str, Any]]  # ids 0 .. budget-1 that have a record
    summary: dict[str, Any]
    files: list[Path] = field(default_factory=list)
    interrupted: bool = False
    ran_now: int = 0
    notes: list[str] = field(default_factory=list)


def default_out(sweep: Sweep) -> Path:
    return Path("runs") / "sweeps" / sweep.spec.name


def eval_config(sweep: Sweep) -> EvalConfig:
    return EvalConfig(
        base_raw=sweep.base_raw,
        base_file=str(sweep.base_file),
        base_digest=sweep.base_digest,
        cost=sweep.spec.cost,
        constraints=tuple(sweep.spec.constraints),
    )


def run_sweep(
    sweep: Sweep,
    out: Path | None = None,
    *,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    resume: bool = False,
    progress: TextIO | None = None,
    tty: bool | None = None,
    batch: int | None = None,
) -> Outcome:
    """Run samples 0 .. sweep.budget-1 that have no record in `out` yet (see module doc).

    Raises ScenarioError for a folder that holds another sweep (or results without --resume),
    SweepUsageError for a backend that cannot start, KeyboardInterrupt after flushing."""
    out = out if out is not None else default_out(sweep)
    workers = workers or default_workers()
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        return _run(sweep, out, backend, workers, address, resume, progress, tty, batch)
    except BaseException:
        if created and not (out / res.RESULTS).exists():  # leave no empty folder behind
            (out / ".lock").unlink(missing_ok=True)
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    finally:
        if lock is not None:
            INHERITED.clear()
            lock.close()


def _lock(out: Path) -> IO[str] | None:
    """Hold `out/.lock` for the whole sweep: two sweeps writing one folder would interleave
    their records (POSIX only; elsewhere this is a no-op). Workers forked from this process
    close their copy of it, so that those left running a moment after a SIGKILL of the driver
    do not keep it from a `--resume`."""
    try:
        import fcntl
    except ImportError:
        return None
    f = (out / ".lock").open("w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        raise ScenarioError(out, "", "another mjsync sweep is running in this folder") from None
    st = os.fstat(f.fileno())
    INHERITED.add((f.fileno(), st.st_dev, st.st_ino))
    return f


def _run(
    sweep: Sweep,
    out: Path,
    backend: str,
    workers: int,
    address: str | None,
    resume: bool,
    progress: TextIO | None,
    tty: bool | None,
    batch: int | None = None,
) -> Outcome:
    results_path, meta_path = out / res.RESULTS, out / res.META
    notes: list[str] = []
    records: dict[int, dict[str, Any]] = {}
    if results_path.exists():
        if not resume:
            raise ScenarioError(
                results_path,
                "",
                "results of an earlier sweep are here; pass --resume to continue it, "
                "or --out DIR for a new sweep",
            )
        res.check_same_sweep(meta_path, sweep)
        records, dropped = res.read_results(results_path)
        if dropped:
            notes.append(
                f"dropped {dropped} incomplete or repeated line(s) of {results_path}; "
                "their samples run again"
            )
            res.repair(results_path, records)
    elif resume:
        notes.append(f"nothing to resume in {out}: starting the sweep")
    config = eval_config(sweep)
    Context(config)  # fail here, once, if the workers could not load the base scenario
    todo = [(k, sweep.gains(k)) for k in range(sweep.budget) if k not in records]
    # start the backend before writing anything: a cluster that cannot be joined leaves no
    # folder behind that would then ask for --resume
    engine = start_backend(backend, config, workers, address, batch) if todo else None
    interrupted = False
    ran = 0
    try:
        res.write_meta(meta_path, sweep)
        mine = {k: r for k, r in records.items() if k < sweep.budget}
        beyond = len(records) - len(mine)
        if beyond:
            notes.append(
                f"{beyond} recorded sample(s) beyond the budget {sweep.budget} are ignored"
            )
        best = best_of(mine)
        bar = Progress(
            sweep.budget,
            done=len(mine),
            label=f"sweep {sweep.spec.name}",
            cost_name=sweep.spec.cost,
            stream=progress,
            tty=tty,
        )
        bar.best = None if best is None else (best["cost"], best["id"])
        t0 = time.perf_counter()
        try:
            bar.start()
            with results_path.open("a") as f:
                if engine is not None:
                    stream = engine.results(todo)
                    try:
                        for rec in stream:
                            res.append(f, rec)
                            mine[rec["id"]] = rec
                            ran += 1
                            key = (rec["cost"], rec["id"])
                            if rec["feasible"] and (bar.best is None or key < bar.best):
                                bar.best = key
                            bar.update(len(mine), bar.best)
                    finally:
                        stream.close()  # stops the workers now, also on Ctrl-C
        except KeyboardInterrupt:
            interrupted = True
        finally:
            wall = time.perf_counter() - t0
            bar.close()
    finally:
        if engine is not None:
            engine.close()
    outcome = finish(sweep, out, mine, interrupted, backend, workers, ran, wall)
    outcome.notes = notes
    if interrupted:
        raise Interrupted(outcome)
    return outcome


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM) during a sweep, after its records and summary were written."""

    def __init__(self, outcome: Outcome) -> None:
        super().__init__("sweep interrupted")
        self.outcome = outcome


def finish(
    sweep: Sweep,
    out: Path,
    records: dict[int, dict[str, Any]],
    interrupted: bool,
    backend: str,
    workers: int,
    ran: int,
    wall: float,
) -> Outcome:
    records = dict(sorted(records.items()))
    complete = not interrupted and len(records) == sweep.budget
    s = summary(
        sweep,
        records,
        complete=complete,
        backend=backend,
        workers=workers,
        ran_now=ran,
        wall_s=wall,
    )
    files = [out / res.RESULTS, out / res.META, out / res.SUMMARY]
    write_json(out / res.SUMMARY, s)
    best = best_of(records)
    best_path = out / res.BEST
    if best is not None:
        tmp = best_path.with_suffix(".yaml.tmp")
        tmp.write_text(best_yaml(sweep, best))
        tmp.replace(best_path)
        files.append(best_path)
    elif best_path.exists():
        best_path.unlink()  # a stale best of another run must not pose as this one's
    return Outcome(sweep, out, records, s, files, interrupted, ran)
