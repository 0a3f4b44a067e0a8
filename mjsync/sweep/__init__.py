"""Gain-tuning sweeps: the seed's Chapter 2 protocol on a local pool or a Ray cluster.

Klotz (2015), Sec. 2.4, tunes each control law by drawing 10,000 random gain vectors inside
hand-chosen ranges, rejecting every sample whose effort leaves |u| <= [500, 150] N m entry-wise
for t in [0.2, 10] s, and keeping the feasible one of least J, the (2-37) cost over [2, 10] s.
`mjsync sweep FILE.yaml` runs such a sweep file:

    spec.py      the sweep file format and deterministic sampling (sample k <- seed, k)
    evaluate.py  one sample: base scenario + gains -> run (aborted at the first effort
                 violation) -> metrics -> status ok | infeasible | diverged | error
    backends.py  local ProcessPoolExecutor, or Ray tasks
    results.py   results.jsonl (streamed, resumable), sweep.yaml (the spec a resume checks)
    progress.py  the progress line on stderr
    report.py    summary.json, best.yaml, the printed summary
    core.py      run_sweep: all of it end to end
"""

from __future__ import annotations

from mjsync.sweep.backends import BACKENDS, SweepUsageError, default_workers
from mjsync.sweep.core import Interrupted, Outcome, default_out, run_sweep
from mjsync.sweep.evaluate import STATUSES, Context, EvalConfig
from mjsync.sweep.report import summary_lines
from mjsync.sweep.spec import Sweep, SweepSpec, load_sweep, sample_gains

__all__ = [
    "BACKENDS",
    "STATUSES",
    "Context",
    "EvalConfig",
    "Interrupted",
    "Outcome",
    "Sweep",
    "SweepSpec",
    "SweepUsageError",
    "default_out",
    "default_workers",
    "load_sweep",
    "run_sweep",
    "sample_gains",
    "summary_lines",
]
