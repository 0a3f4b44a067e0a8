"""Successive grid refinement: the optimum region of a grid too large for one machine.

A grid sweep file (`sampler: grid`) names the full grid, e.g. Table 4-3 (c)'s 300 x 150 x 99
= 4.45 million points. `mjsync sweep FILE --refine` evaluates it level by level instead:

    level 0   `points` grid points per axis spread over the whole grid (ends included)
    level l   `points` per axis over a box around the best sample of level l - 1: the box's
              half-width is the previous one's divided by `shrink`, clamped to the grid
    last      the level whose box holds at most `points` grid points per axis: all of them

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
from mjsync.scenario import ScenarioError
from mjsync.sweep.report import best_of
from mjsync.sweep.spec import GainSpec, Sweep, grid_axis

REFINE_FILE = "refine.json"


def level_indices(lo: int, hi: int, points: int) -> list[int]:
    """`points` indices spread over lo..hi (ends included), or all of them if fewer."""
    if hi - lo + 1 <= points:
        return list(range(lo, hi + 1))
    return sorted({round(x) for x in np.linspace(lo, hi, points)})


def refine(
    sweep: Sweep,
    out: Path,
    run_level: Callable[[Sweep, Path], Any],
    points: int = 7,
    shrink: float = 3.0,
) -> dict[str, Any]:
    """Run the levels (`run_level(level_sweep, folder)` returns the level's Outcome); the
    summary written to OUT/refine.json."""
    if sweep.spec.sampler != "grid":
        raise ScenarioError(sweep.file, "sampler", "--refine refines a grid sweep")
    if points < 3 or not shrink > 1:
        raise ScenarioError(sweep.file, "", "--refine needs points >= 3 and shrink > 1")
    names = list(sweep.spec.gains)
    axes = [grid_axis(g) for g in sweep.spec.gains.values()]
    box = [(0, len(ax) - 1) for ax in axes]
    levels: list[dict[str, Any]] = []
    total = 0
    for level in range(64):
        idx = [level_indices(lo, hi, points) for lo, hi in box]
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
        entry: dict[str, Any] = {
            "level": level,
            "box": _box(names, axes, box),
            "points": {n: len(ix) for n, ix in zip(names, idx, strict=True)},
            "samples": size,
            "best": None if best is None else {"gains": best["gains"], "cost": best["cost"]},
        }
        levels.append(entry)
        last = all(hi - lo + 1 <= points for lo, hi in box)
        if best is None or last:
            break
        centre = [int(np.argmin(np.abs(np.asarray(ax) - best["gains"][n]))) for n, ax in
                  zip(names, axes, strict=True)]  # fmt: skip
        box = [
            (max(0, c - h), min(len(ax) - 1, c + h))
            for c, ax, h in zip(
                centre, axes,
                [max(1, math.ceil((hi - lo) / 2 / shrink)) for lo, hi in box], strict=True,
            )
        ]  # fmt: skip
    full = math.prod(len(ax) for ax in axes)
    final = levels[-1]["best"]
    summary = {
        "sweep": sweep.spec.name,
        "full_grid": full,
        "samples": total,
        "points": points,
        "shrink": shrink,
        "levels": levels,
        "best": final,
        "best_box": levels[-1]["box"],
    }
    write_json(out / REFINE_FILE, summary)
    return summary


def _box(names: list[str], axes: list[list[float]], box: list[tuple[int, int]]) -> dict:
    """{gain: [low, high]} of a box of indices."""
    return {n: [ax[lo], ax[hi]] for n, ax, (lo, hi) in zip(names, axes, box, strict=True)}
