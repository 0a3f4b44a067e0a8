"""A sweep's folder: `sweep.yaml` (the resolved spec), `results.jsonl` (one line per finished
sample, appended and flushed as samples finish, in any order), and the resume rules.

A kill can leave the last line of results.jsonl half written: `read_results` drops any line
that is not a complete record (and a repeated id), and `repair` rewrites the file without them
so that appended lines start on a line of their own; those samples simply run again.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import IO, Any

import yaml

from mjsync import __version__
from mjsync.scenario import ScenarioError, key_path, read_yaml
from mjsync.sweep.spec import Sweep, parse_sweep

RESULTS, META, SUMMARY, BEST = "results.jsonl", "sweep.yaml", "summary.json", "best.yaml"
_REQUIRED = ("id", "gains", "status", "metrics", "feasible", "cost", "wall_s")


def _valid(rec: Any) -> bool:
    return (
        isinstance(rec, dict)
        and all(k in rec for k in _REQUIRED)
        and isinstance(rec["id"], int)
        and not isinstance(rec["id"], bool)
        and rec["id"] >= 0
    )


def read_results(path: Path) -> tuple[dict[int, dict[str, Any]], int]:
    """Records by id (first one wins), and how many lines were dropped as incomplete."""
    records: dict[int, dict[str, Any]] = {}
    dropped = 0
    if not path.exists():
        return records, dropped
    with path.open("rb") as f:
        for raw in f:
            line = raw.strip()
            if not line:
                continue
            try:
                rec = json.loads(line)
            except (json.JSONDecodeError, UnicodeDecodeError):
                dropped += 1
                continue
            if not raw.endswith(b"\n") or not _valid(rec) or rec["id"] in records:
                dropped += 1  # a line cut short by a kill may still happen to parse
                continue
            records[rec["id"]] = rec
    return records, dropped


def repair(path: Path, records: dict[int, dict[str, Any]]) -> None:
    """Rewrite results.jsonl with exactly `records` (atomic replace)."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    with tmp.open("w") as f:
        for rec in records.values():
            f.write(json.dumps(rec) + "\n")
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


def append(f: IO[str], rec: dict[str, Any]) -> None:
    """One record, one line, on disk before the next sample is reported."""
    f.write(json.dumps(rec, allow_nan=False) + "\n")
    f.flush()
    os.fsync(f.fileno())


def meta(sweep: Sweep) -> dict[str, Any]:
    return {
        "mjsync_version": __version__,
        "sweep_file": str(sweep.file.resolve()),
        "base_file": str(sweep.base_file.resolve()),
        "base_digest": sweep.base_digest,
        "spec": sweep.resolved(),
    }


def write_meta(path: Path, sweep: Sweep) -> None:
    header = (
        f"# The resolved spec of sweep '{sweep.spec.name}', written by `mjsync sweep` at start.\n"
        "# `--resume` refuses to continue when the sweep file or its base scenario changed\n"
        "# (anything but the budget, the description and where the base file lives).\n"
        "# `spec` alone is a valid sweep file.\n"
    )
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(header + yaml.safe_dump(meta(sweep), sort_keys=False))
    tmp.replace(path)


def _first_difference(old: Any, new: Any, loc: tuple[Any, ...] = ()) -> tuple[str, str] | None:
    if isinstance(old, dict) and isinstance(new, dict):
        for k in list(old) + [k for k in new if k not in old]:
            if k not in old or k not in new:
                return key_path((*loc, k)), f"{old.get(k)!r} -> {new.get(k)!r}"
            d = _first_difference(old[k], new[k], (*loc, k))
            if d:
                return d
        return None
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            d = _first_difference(a, b, (*loc, i))
            if d:
                return d
        return None
    return None if old == new else (key_path(loc), f"{old!r} -> {new!r}")


def check_same_sweep(path: Path, sweep: Sweep) -> None:
    """Refuse to resume a sweep whose spec or base scenario differ from the recorded ones."""
    if not path.exists():
        raise ScenarioError(
            path, "", "missing: cannot check the spec of the results here; use --out elsewhere"
        )
    raw = read_yaml(path)
    if not isinstance(raw, dict) or not isinstance(raw.get("spec"), dict):
        raise ScenarioError(path, "", "not a sweep record written by mjsync sweep")
    # compare in canonical form: the recorded spec parsed again, like the current one
    recorded = parse_sweep(raw["spec"], path).model_dump(mode="json")
    for key in ("budget", "base", "description"):
        recorded.pop(key)
    old = {**recorded, "base_digest": raw.get("base_digest")}
    new = sweep.identity()
    diff = _first_difference(old, new)
    if diff is not None:
        where, change = diff
        if where == "base_digest":
            where, change = "base", f"the base scenario {sweep.base_file} changed"
        raise ScenarioError(
            path,
            where,
            f"differs from {sweep.file} ({change}); a resume needs the same sweep "
            "(use --out DIR for a new one)",
        )
