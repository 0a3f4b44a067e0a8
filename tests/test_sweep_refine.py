"""Successive grid refinement (`mjsync sweep --refine`): every point it evaluates is a point of
the full grid, each level's box shrinks around the last best, the last level is exhaustive in
its box, and on a landscape with one minimum it lands on the grid's minimum with a small
fraction of the grid's points."""

from __future__ import annotations

import itertools
import json
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from mjsync.cli import main
from mjsync.paths import scenarios_dir
from mjsync.sweep import SweepUsageError, load_sweep
from mjsync.sweep.refine import level_indices, refine
from mjsync.sweep.spec import grid_axis


def test_level_indices_spread_and_end_exhaustive() -> None:
    assert level_indices(0, 298, 7) == [0, 50, 99, 149, 199, 248, 298]
    assert level_indices(10, 14, 7) == [10, 11, 12, 13, 14]


def _bowl(opt: dict[str, float]):
    """A fake level runner: J = a quadratic bowl with its minimum at `opt`; records every
    level's points."""
    seen: list[list[dict[str, float]]] = []

    def run_level(lvl, folder):
        recs = {}
        pts = []
        for sid in range(lvl.budget):
            g = lvl.gains(sid)
            pts.append(g)
            cost = sum(((g[n] - opt[n]) / (1.0 + opt[n])) ** 2 for n in opt)
            recs[sid] = {"id": sid, "gains": g, "cost": cost, "feasible": True}
        seen.append(pts)
        return SimpleNamespace(records=recs)

    return run_level, seen


def test_refinement_finds_the_grid_minimum_of_a_bowl(tmp_path) -> None:
    sweep = load_sweep(scenarios_dir() / "sweeps" / "ch4_grid_c.yaml")
    axes = {n: grid_axis(g) for n, g in sweep.spec.gains.items()}
    opt = {"k": axes["k"][173], "lam": axes["lam"][41], "kappa1": axes["kappa1"][66]}
    run_level, seen = _bowl(opt)
    summary = refine(sweep, tmp_path, run_level, points=7, shrink=3.0)
    assert summary["best"]["gains"] == opt and summary["best"]["cost"] == 0.0
    assert summary["full_grid"] == 300 * 150 * 99
    assert summary["samples"] == sum(len(p) for p in seen) < 3000
    for pts in seen:  # every point is a point of the full grid
        for g in pts:
            assert all(g[n] in axes[n] for n in axes)
    widths = [[b[1] - b[0] for b in lv["box"].values()] for lv in summary["levels"]]
    assert all(all(x <= y for x, y in zip(w1, w0, strict=True))
               for w0, w1 in itertools.pairwise(widths))  # fmt: skip
    last = summary["levels"][-1]["points"]
    assert all(v <= 7 for v in last.values())
    assert json.loads((tmp_path / "refine.json").read_text()) == json.loads(json.dumps(summary))


@pytest.mark.parametrize(("points", "shrink"), [(3, 1.5), (4, 1.9), (3, 1.01), (7, 3.0)])
def test_every_box_is_smaller_than_the_last_and_the_search_ends(tmp_path, points, shrink) -> None:
    sweep = load_sweep(scenarios_dir() / "sweeps" / "ch4_grid_c.yaml")
    axes = {n: grid_axis(g) for n, g in sweep.spec.gains.items()}
    opt = {"k": axes["k"][1], "lam": axes["lam"][148], "kappa1": axes["kappa1"][50]}
    run_level, _ = _bowl(opt)
    summary = refine(sweep, tmp_path, run_level, points=points, shrink=shrink)
    assert len(summary["levels"]) < 64
    assert all(v <= points for v in summary["levels"][-1]["points"].values())
    sizes = [np.prod([b[1] - b[0] + 1 for b in lv["box"].values()]) for lv in summary["levels"]]
    assert all(b < a for a, b in itertools.pairwise(sizes))
    # each level holds the best point so far, so the levels' bests never get worse
    costs = [lv["best"]["cost"] for lv in summary["levels"]]
    assert all(b <= a for a, b in itertools.pairwise(costs))
    assert summary["best"]["cost"] == min(costs)


def test_level_indices_keep_the_centre() -> None:
    assert level_indices(10, 14, 4) == [10, 11, 13, 14]
    assert level_indices(10, 14, 4, centre=12) == [10, 11, 12, 13, 14]
    assert 1 in level_indices(0, 51, 7, centre=1)
    assert level_indices(0, 51, 7, centre=1)[:3] == [0, 1, 8]


def test_refine_needs_a_grid_sweep(tmp_path) -> None:
    sweep = load_sweep("ch2_rise")
    with pytest.raises(SweepUsageError, match="refines a grid sweep"):
        refine(sweep, tmp_path, _bowl({})[0])
    grid = load_sweep(scenarios_dir() / "sweeps" / "ch4_grid_c.yaml")
    with pytest.raises(SweepUsageError, match="points >= 3"):
        refine(grid, tmp_path, _bowl({})[0], points=2)


@pytest.mark.parametrize(
    "extra", [["--refine-points", "5"], ["--refine", "--budget", "9"], ["--refine-shrink", "2"]]
)
def test_refine_options_are_checked(extra, capsys) -> None:
    args = ["sweep", str(scenarios_dir() / "sweeps" / "ch4_grid_c.yaml"), *extra]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1


def test_refine_runs_real_levels_through_the_cli(tmp_path) -> None:
    """A 1 s example run on a small grid: two levels, the refine.json and each level's
    ordinary sweep folder."""
    raw = yaml.safe_load((scenarios_dir() / "ch4_example_c.yaml").read_text())
    base = tmp_path / "base.yaml"
    raw["extends"] = str(scenarios_dir() / "ch4_example_a.yaml")
    raw["time"] = {"duration": 1.0}
    raw["metrics"] = {"J": {"window": [0, 1]}, "final_tracking_error": {"window": [0.9, 1.0]}}
    raw["checks"] = []
    base.write_text(yaml.safe_dump(raw))
    sw = tmp_path / "grid.yaml"
    sw.write_text(yaml.safe_dump({
        "schema_version": 1, "name": "tiny", "base": str(base), "sampler": "grid",
        "gains": {"k": {"low": 2, "high": 12, "num": 11}, "lam": {"values": [0.5, 1.0]}},
        "cost": "J",
    }))  # fmt: skip
    out = tmp_path / "out"
    args = ["sweep", str(sw), "--refine", "--refine-points", "3", "--out", str(out),
            "--workers", "1"]  # fmt: skip
    assert main(args) == 0
    summary = json.loads((out / "refine.json").read_text())
    assert len(summary["levels"]) >= 2 and (out / "level0" / "results.jsonl").exists()
    ks = np.array(grid_axis(load_sweep(sw).spec.gains["k"]))
    assert summary["best"]["gains"]["k"] in ks
    assert main([*args, "--resume"]) == 0  # a resume finds every level done
