"""What a gain sweep's folder says so far, read without touching it.

A finished (or interrupted) `mjsync sweep` writes `summary.json` (mjsync/sweep/report.py); a
running one only appends to `results.jsonl`, so a partial state is read from there (a line cut
short is ignored, as `--resume` would). Nothing in the folder is written, locked or removed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mjsync.sweep import results as res
from mjsync.sweep.report import best_of, counts

SEED_BUDGET = 10_000  # the seed's protocol (Sec. 2.4)


@dataclass(frozen=True)
class SweepStatus:
    """One sweep folder's state. `source` is "summary.json", "results.jsonl" or None (none)."""

    folder: Path
    source: str | None
    samples: int = 0
    budget: int | None = None
    complete: bool = False
    counts: dict[str, int] = field(default_factory=dict)
    feasible_fraction: float | None = None
    best: dict[str, Any] | None = None  # {id, gains, cost, metrics}
    note: str | None = None

    @property
    def state(self) -> str:
        """ "none", "partial" or "complete"."""
        if self.source is None or self.samples == 0:
            return "none"
        return "complete" if self.complete else "partial"


def _budget_from_meta(folder: Path) -> int | None:
    try:
        meta = yaml.safe_load((folder / res.META).read_text())
        b = meta["spec"]["budget"]
        return int(b) if b is not None else None
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError):
        return None


def read_sweep_status(folder: Path) -> SweepStatus:
    """The sweep in `folder`: from summary.json when it is there and not older than
    results.jsonl (a resumed sweep appends past its old summary), else from results.jsonl."""
    summary = None
    try:
        summary = json.loads((folder / res.SUMMARY).read_text())
    except (OSError, json.JSONDecodeError):
        summary = None
    records: dict[int, dict[str, Any]] = {}
    if (folder / res.RESULTS).exists():
        records, _ = res.read_results(folder / res.RESULTS)
    if isinstance(summary, dict) and summary.get("samples", 0) >= len(records):
        best = summary.get("best")
        return SweepStatus(
            folder=folder,
            source=res.SUMMARY,
            samples=int(summary.get("samples", 0)),
            budget=summary.get("budget"),
            complete=bool(summary.get("complete")),
            counts=dict(summary.get("counts") or {}),
            feasible_fraction=summary.get("feasible_fraction"),
            best=None
            if best is None
            else {k: best.get(k) for k in ("id", "gains", "cost", "metrics")},
        )
    if not records:
        return SweepStatus(folder=folder, source=None, budget=_budget_from_meta(folder))
    c = counts(records)
    best = best_of(records)
    note = "no summary.json yet: the sweep is running or was killed"
    if summary is not None:
        note = "summary.json is older than results.jsonl: the sweep is running again (--resume)"
    return SweepStatus(
        folder=folder,
        source=res.RESULTS,
        samples=len(records),
        budget=_budget_from_meta(folder),
        complete=False,
        counts=c,
        feasible_fraction=c.get("ok", 0) / len(records),
        best=None if best is None else {k: best[k] for k in ("id", "gains", "cost", "metrics")},
        note=note,
    )


def describe(s: SweepStatus) -> str:
    """One phrase: "no sweep results yet", "partial: 95 of 10000", "complete: 10000 of 10000"
    (and a word when the budget is short of the seed's 10,000)."""
    if s.state == "none":
        return "no sweep results yet"
    budget = "?" if s.budget is None else str(s.budget)
    text = f"{s.state}: {s.samples} of {budget}"
    if s.budget is not None and s.budget < SEED_BUDGET:
        text += f" (budget below the seed's {SEED_BUDGET})"
    return text


def gains_match(
    tuned: Mapping[str, Any], best: Mapping[str, Any], rel: float = 1e-9
) -> tuple[bool, list[str]]:
    """Whether the scenario's gains equal the sweep's best on every swept gain, and the names
    of those that differ (a swept gain missing from `tuned` differs)."""
    differ = []
    for k, v in best.items():
        mine = tuned.get(k)
        same = (
            isinstance(mine, int | float)
            and isinstance(v, int | float)
            and math.isclose(float(mine), float(v), rel_tol=rel, abs_tol=1e-12)
        )
        if not same:
            differ.append(k)
    return not differ, differ
