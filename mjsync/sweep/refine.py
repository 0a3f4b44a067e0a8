"""Successive grid refinement: the optimum region of a grid too large for one machine.

A grid sweep file (`sampler: grid`) names the full grid, e.g. Table 4-3 (c)'s 300 x 150 x 99
= 4.45 million points. `mjsync sweep FILE --refine` evaluates it level by level instead:

    level 0   `points` grid points per axis spread over the whole grid (ends included)
    level l   `points` per axis over a box around the best sample of level l - 1: the box's
              half-width is the previous one's divided by `shrink`, clamped to the grid
    last      the level whose box holds at most `points` grid points per axis: all of them

A level's points always include the best point so far, and the summary's best is the best of
all levels (a level never loses what an earlier one found); each box is strictly smaller than
the last, so the search ends.

Every point evaluated is a point of the full grid (indices into its axes), so a level's
records mean what the full sweep's would. Each level is an ordinary grid sweep (explicit
values per axis) in OUT/level<l>/, resumable as any sweep; OUT/refine.json lists the levels,
their boxes and bests. The search finds a local optimum of the sampled landscape: a region a
level's spacing steps over can be missed (docs/delays.md says what that means for Table 4-3).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from mjsync.outputs import write_json
from mjsync.sweep.backends import SweepUsageError
from mjsync.sweep.report import best_of
from mjsync.sweep.spec import GainSpec, Sweep, grid_axis

REFINE_FILE = "refine.json"


MAX_LEVELS = 64


def level_indices(lo: int, hi: int, points: int, centre: int | None = None) -> list[int]:
    """`points` indices spread over lo..hi (ends included), or all of them if fewer; with the
    `centre` (the best so far) always among them."""
    if hi - lo + 1 <= points:
        return list(range(lo, hi + 1))
    spread = {round(x) for x in np.linspace(lo, hi, points)}
    return sorted(spread if centre is None else spread | {centre})


def shrunk(box: list[tuple[int, int]], centre: list[int], sizes: list[int], shrink: float
           ) -> list[tuple[int, int]]:  # fmt: skip
    """The next box: around `centre`, each half-width the last one's / shrink, at least 1 and
    less than the last (so that the search ends), clamped to the axes (`sizes` points)."""
    out = []
    for (lo, hi), c, n in zip(box, centre, sizes, strict=True):
        w = hi - lo
        h = max(1, min(math.ceil(w / 2 / shrink), (w - 1) // 2))
        out.append((max(0, c - h), min(n - 1, c + h)))
    return out


def refine(
    sweep: Sweep,
    out: Path,
    run_level: Callable[[Sweep, Path], Any],
    points: int = 7,
    shrink: float = 3.0,
) -> dict[str, Any]:
    """Run the levels (`run_level(level_sweep, folder)` returns the level's Outcome); the
    summary written to OUT/refine.json. Its `best` is the best over all levels."""
    if sweep.spec.sampler != "grid":
        raise SweepUsageError(f"{sweep.file}: --refine refines a grid sweep (sampler: grid)")
    if points < 3 or not shrink > 1:
        raise SweepUsageError("--refine needs --refine-points >= 3 and --refine-shrink > 1")
    names = list(sweep.spec.gains)
    axes = [grid_axis(g) for g in sweep.spec.gains.values()]
    box = [(0, len(ax) - 1) for ax in axes]
    levels: list[dict[str, Any]] = []
    total = 0
    best_all: dict[str, Any] | None = None
    centre: list[int] | None = None
    for level in range(MAX_LEVELS):
        idx = [
            level_indices(lo, hi, points, None if centre is None else centre[a])
            for a, (lo, hi) in enumerate(box)
        ]
        gains = {
            n: GainSpec(values=[ax[i] for i in ix])
            for n, ax, ix in zip(names, axes, idx, strict=True)
        }
        spec = sweep.spec.model_copy(
            update={"name": f"{sweep.spec.name}_level{level}", "gains": gains, "budget": None}
        )
        size = math.prod(len(ix) for ix in idx)
        lvl = dataclasses.replace(sweep, spec=spec, budget=size, grid_size=size)
        outcome = run_level(lvl, out / f"level{level}")
        total += size
        best = best_of(outcome.records)
        found = None if best is None else {"gains": best["gains"], "cost": best["cost"]}
        if found is not None and (best_all is None or found["cost"] < best_all["cost"]):
            best_all = found
        levels.append({
            "level": level,
            "box": _box(names, axes, box),
            "points": {n: len(ix) for n, ix in zip(names, idx, strict=True)},
            "samples": size,
            "best": found,
        })  # fmt: skip
        if best_all is None or all(hi - lo + 1 <= points for lo, hi in box):
            break
        centre = [
            int(np.argmin(np.abs(np.asarray(ax) - best_all["gains"][n])))
            for n, ax in zip(names, axes, strict=True)
        ]
        box = shrunk(box, centre, [len(ax) for ax in axes], shrink)
    summary = {
        "sweep": sweep.spec.name,
        "full_grid": math.prod(len(ax) for ax in axes),
        "samples": total,
        "points": points,
        "shrink": shrink,
        "levels": levels,
        "best": best_all,
        "best_box": levels[-1]["box"],
    }
    write_json(out / REFINE_FILE, summary)
    return summary


def _box(names: list[str], axes: list[list[float]], box: list[tuple[int, int]]) -> dict:
    """{gain: [low, high]} of a box of indices."""
    return {n: [ax[lo], ax[hi]] for n, ax, (lo, hi) in zip(names, axes, box, strict=True)}
