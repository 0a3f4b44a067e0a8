"""Gain-tuning sweeps (`mjsync sweep`): the file format, deterministic sampling, the local and
Ray backends, streaming results, resume, early abort on the effort bound, summary and best.yaml.

Every sweep here runs on the default scenario shortened to 1 s (`SHORT`), 4-6 samples, 2 workers.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from mjsync.cli import main
from mjsync.paths import scenarios_dir
from mjsync.scenario import ScenarioError
from mjsync.sweep import Sweep, load_sweep, run_sweep, sample_gains
from mjsync.sweep.spec import grid_axis, grid_points
from tests.conftest import SHORT, error_line

GAINS = {
    "k": {"low": 20, "high": 50},
    "alpha1": {"low": 1, "high": 8, "scale": "log"},
    "alpha2": {"low": 1, "high": 10, "scale": "log"},
    "chi": {"low": 50, "high": 300},
}


@pytest.fixture
def sweep_file(tmp_path: Path, variant):
    """sweep_file(**overrides) -> path of a sweep over a 1 s base scenario."""
    base = variant(SHORT, name="base.yaml")

    def make(name: str = "sweep.yaml", **over: Any) -> Path:
        raw = {
            "schema_version": 1,
            "name": "t_sweep",
            "base": base.name,  # relative to the sweep file
            "seed": 7,
            "sampler": "random",
            "budget": 4,
            "gains": GAINS,
            "cost": "J",
            "constraints": [{"metric": "max_abs_u", "max": [500, 150]}],
        }
        raw.update(over)
        p = tmp_path / name
        p.write_text(yaml.safe_dump(raw, sort_keys=False))
        return p

    return make


def lines(path: Path) -> list[dict[str, Any]]:
    return [json.loads(ln) for ln in path.read_text().splitlines() if ln.strip()]


def mjsync(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mjsync", *args], capture_output=True, text=True, timeout=300
    )


def run(sw: Sweep, out: Path, **kw: Any):
    return run_sweep(sw, out, workers=kw.pop("workers", 2), tty=False, **kw)


# ---------------------------------------------------------------- sampling
def test_sampling_is_deterministic_per_id(sweep_file) -> None:
    spec = load_sweep(sweep_file()).spec
    forward = [sample_gains(spec, k) for k in range(50)]
    backward = [sample_gains(spec, k) for k in reversed(range(50))][::-1]
    assert forward == backward
    assert len({tuple(g.values()) for g in forward}) == 50
    for g in forward:
        for name, r in GAINS.items():
            assert r["low"] <= g[name] < r["high"]
    other_seed = load_sweep(sweep_file(name="s2.yaml", seed=8)).spec
    assert sample_gains(other_seed, 0) != forward[0]


def test_grid_enumerates_the_product_in_order(sweep_file) -> None:
    sw = load_sweep(
        sweep_file(
            sampler="grid",
            budget=None,
            gains={"k": {"values": [30, 40]}, "chi": {"low": 100, "high": 300, "num": 3}},
        )
    )
    assert sw.budget == 6 and sw.grid_size == 6
    pts = [sw.gains(k) for k in range(6)]
    assert pts == grid_points(sw.spec)
    assert pts[:3] == [{"k": 30.0, "chi": c} for c in (100.0, 200.0, 300.0)]
    assert load_sweep(sw.file, budget=100).budget == 6  # a grid is capped at its size


# ---------------------------------------------------------------- running
def test_local_run_writes_results_summary_and_best(sweep_file, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file()), "--workers", "2", "--out", str(out)]) == 0
    recs = lines(out / "results.jsonl")
    assert sorted(r["id"] for r in recs) == [0, 1, 2, 3]
    for r in recs:
        assert set(r) >= {"id", "gains", "status", "metrics", "feasible", "cost", "wall_s"}
        assert r["status"] == "ok" and r["feasible"] and r["cost"] == r["metrics"]["J"]
        assert r["steps"] == 1000
    s = json.loads((out / "summary.json").read_text())
    best = min(recs, key=lambda r: r["cost"])
    assert s["samples"] == 4 and s["counts"]["ok"] == 4 and s["feasible_fraction"] == 1.0
    assert s["best"]["id"] == best["id"] and s["best"]["gains"] == best["gains"]
    assert s["best"]["constraints"][0]["metric"] == "max_abs_u"
    meta = yaml.safe_load((out / "sweep.yaml").read_text())
    assert meta["spec"]["budget"] == 4 and Path(meta["spec"]["base"]).is_absolute()
    # best.yaml: the base file with the best gains, validating and reproducing the sample
    text = (out / "best.yaml").read_text()
    assert text.startswith("# Best feasible sample of gain sweep 't_sweep'")
    assert main(["validate", str(out / "best.yaml")]) == 0
    from mjsync.scenario import load

    loaded = load(out / "best.yaml")
    assert all(g.model_dump() == best["gains"] for g in loaded.gains.values())
    assert main(["run", str(out / "best.yaml"), "--out", str(tmp_path / "b"), "--no-record"]) == 0
    again = json.loads((tmp_path / "b" / "metrics.json").read_text())
    assert again["J"] == best["cost"]


TIMES = ("wall_s", "cpu_s")


def _numbers(out: Path) -> dict[int, dict[str, Any]]:
    return {
        r["id"]: {k: v for k, v in r.items() if k not in TIMES}
        for r in lines(out / "results.jsonl")
    }


def test_batches_of_lanes_give_the_numbers_of_single_runs(sweep_file, tmp_path: Path) -> None:
    """The batch size (samples run as lanes of one simulation) never changes a record; the
    sweep's samples include an infeasible (aborted) and a diverging one, which stop their lane
    only. --batch 1 runs every sample alone."""
    sw = sweep_file(budget=7, gains={"k": {"low": 5, "high": 400}, "alpha1": {"low": 1, "high": 8}})
    rc = [
        main(
            [
                "sweep",
                str(sw),
                "--workers",
                "1",
                "--batch",
                str(b),
                "--out",
                str(tmp_path / f"b{b}"),
            ]
        )
        for b in (1, 7, 3)
    ]
    assert rc == [0, 0, 0]
    one = _numbers(tmp_path / "b1")
    assert {r["status"] for r in one.values()} >= {"ok", "diverged"}, one
    assert _numbers(tmp_path / "b7") == one and _numbers(tmp_path / "b3") == one


def test_worker_counts_do_not_change_a_record(sweep_file, tmp_path: Path) -> None:
    sw = load_sweep(sweep_file(budget=6))
    run(sw, tmp_path / "w1", workers=1)
    run(sw, tmp_path / "w2", workers=2, batch=1)
    assert _numbers(tmp_path / "w1") == _numbers(tmp_path / "w2")


def test_batch_size_defaults() -> None:
    from mjsync.sweep.backends import MAX_BATCH, batch_size, chunks

    assert batch_size(10000, 2) == MAX_BATCH and batch_size(20, 2) == 3 and batch_size(1, 8) == 1
    assert batch_size(10000, 2, batch=5) == 5
    assert chunks([(k, {}) for k in range(7)], 3) == [
        [(0, {}), (1, {}), (2, {})],
        [(3, {}), (4, {}), (5, {})],
        [(6, {})],
    ]
    mixed = [(k, {"lam": 1.0 + k, "hidden": 6 + 2 * (k % 2)}) for k in range(7)]
    batches = chunks(mixed, 3)
    assert [[sid for sid, _ in b] for b in batches] == [[0, 2, 4], [6], [1, 3, 5]]


def test_existing_results_need_resume(sweep_file, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.jsonl").write_text("")
    with pytest.raises(ScenarioError, match="pass --resume"):
        run(load_sweep(sweep_file()), out)


def test_resume_after_kill_runs_only_missing_ids(sweep_file, tmp_path: Path) -> None:
    path = sweep_file(budget=5)
    out = tmp_path / "out"
    first = run(load_sweep(path, budget=2), out)  # ids 0, 1
    assert sorted(first.records) == [0, 1]
    # simulate a kill: a half-written line for id 3 after the finished ones
    done = (out / "results.jsonl").read_text()
    cut = json.dumps({"id": 3, "gains": {}, "status": "ok"})[:25]
    (out / "results.jsonl").write_text(done + cut)
    again = run(load_sweep(path), out, resume=True)
    assert again.ran_now == 3 and sorted(again.records) == [0, 1, 2, 3, 4]
    recs = lines(out / "results.jsonl")
    ids = [r["id"] for r in recs]
    assert sorted(ids) == [0, 1, 2, 3, 4] and len(ids) == len(set(ids))  # no id twice
    kept = {r["id"]: r for r in recs if r["id"] in (0, 1)}  # lines come in finishing order
    assert kept == {0: first.records[0], 1: first.records[1]}
    assert any("incomplete or repeated line" in n for n in again.notes)
    # nothing left to do: a resume runs nothing and says the same
    third = run(load_sweep(path), out, resume=True)
    assert third.ran_now == 0 and third.summary["complete"]


def test_resume_with_changed_spec_is_refused(sweep_file, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file()), "--budget", "1", "--out", str(out)]) == 0
    changed = sweep_file(gains={**GAINS, "k": {"low": 20, "high": 45}})
    r = mjsync("sweep", str(changed), "--out", str(out), "--resume")
    assert r.returncode == 2
    err = r.stderr.strip()
    assert "\n" not in err and "Traceback" not in err
    assert err.startswith(f"error: {out / 'sweep.yaml'}: gains.k.high: differs from"), err
    assert "--out" in err
    # the budget is not part of the identity: a bigger one extends the same sequence
    assert main(["sweep", str(sweep_file()), "--budget", "2", "--out", str(out), "--resume"]) == 0
    assert sorted(r["id"] for r in lines(out / "results.jsonl")) == [0, 1]


@pytest.mark.parametrize(
    ("over", "path", "reason"),
    [
        ({"gains": {"kk": {"low": 1, "high": 2}}}, "gains.kk", "unknown gain of controller 'rise'"),
        ({"gains": {"k": {"low": 5, "high": 5}}}, "gains.k", "needs low < high"),
        ({"gains": {"k": {"low": 0, "high": 5, "scale": "log"}}}, "gains.k.low", "log needs low"),
        ({"gains": {"k": {"low": 0, "high": 5}}}, "gains.k.low", "greater than 0"),
        ({"gains": {"k": {"low": 1, "hihg": 5}}}, "gains.k.hihg", "unknown key"),
        ({"gains": {"k": {"low": 1, "high": 5, "scale": "exp"}}}, "gains.k.scale", "linear"),
        ({"cost": "max_abs_u"}, "cost", "must be a number"),
        ({"cost": "JJ"}, "cost", "unknown metric 'JJ'"),
        ({"cost": "min_separation"}, "cost", "unknown metric 'min_separation'"),  # arms
        ({"constraints": [{"metric": "JJ", "max": 1}]}, "constraints[0].metric", "unknown metric"),
        ({"constraints": [{"metric": "max_abs_u", "max": [1, 2, 3]}]}, "constraints[0].max", "2"),
        ({"base": "nope.yaml"}, "base", "no scenario 'nope.yaml'"),
        ({"sampler": "grid"}, "gains.k", "grid needs num"),
        ({"budgett": 3}, "budgett", "unknown key"),
    ],
)
def test_bad_sweep_file_exit_2_one_line(sweep_file, capsys, over, path, reason) -> None:
    p = sweep_file(**over)
    assert main(["sweep", str(p)]) == 2
    line = capsys.readouterr().err.strip()
    assert "\n" not in line and "Traceback" not in line
    assert error_line(line, p, path, "error: "), line
    assert reason in line, line


def test_a_ship_sweep_may_cost_the_formation_error(tmp_path: Path) -> None:
    """A vehicle's metrics are costs and constraints of a sweep (not contacts: samples are not
    replayed through collision detection)."""
    base = yaml.safe_load((scenarios_dir() / "ch2_formation_ships.yaml").read_text())
    base["time"]["duration"] = 1.0
    base["metrics"] = {"formation_error_pos": {"window": [0.5, 1.0]}}
    base["checks"] = []
    (tmp_path / "ships.yaml").write_text(yaml.safe_dump(base))
    raw = {"schema_version": 1, "name": "t_ships", "base": "ships.yaml", "seed": 1,
           "budget": 2, "gains": {"chi": {"low": 50, "high": 150}},
           "cost": "formation_error_pos",
           "constraints": [{"metric": "max_force_norm", "max": 1e6}]}  # fmt: skip
    p = tmp_path / "sweep.yaml"
    p.write_text(yaml.safe_dump(raw))
    recs = list(run_sweep(load_sweep(p), tmp_path / "out", workers=1, tty=False).records.values())
    assert len(recs) == 2 and all(r["status"] == "ok" for r in recs)
    assert all(r["cost"] == r["metrics"]["formation_error_pos"] > 0 for r in recs)
    raw["cost"] = "contacts"
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(ScenarioError, match="cost: unknown metric 'contacts'"):
        load_sweep(p)


def test_infeasible_constraint_aborts_samples_early(sweep_file, tmp_path: Path, capsys) -> None:
    p = sweep_file(constraints=[{"metric": "max_abs_u", "max": [1, 1]}])
    out = tmp_path / "out"
    assert main(["sweep", str(p), "--workers", "2", "--out", str(out)]) == 0
    recs = lines(out / "results.jsonl")
    assert len(recs) == 4
    for r in recs:
        assert r["status"] == "infeasible" and not r["feasible"]
        assert r["reason"].startswith("stopped early: max_abs_u[")
        assert r["steps"] == 201  # the first control step inside the window [0.2, 1] s
    s = json.loads((out / "summary.json").read_text())
    assert s["best"] is None and s["counts"]["infeasible"] == 4
    assert not (out / "best.yaml").exists()
    captured = capsys.readouterr()
    assert "NO FEASIBLE SAMPLE" in captured.out and "no feasible sample" in captured.err


def test_ray_backend_matches_local(sweep_file, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    sw = load_sweep(sweep_file(budget=4))
    local = run(sw, tmp_path / "local")
    remote = run(sw, tmp_path / "ray", backend="ray")
    assert sorted(remote.records) == [0, 1, 2, 3]

    def strip(r: dict[str, Any]) -> dict[str, Any]:
        return {k: v for k, v in r.items() if k not in ("wall_s", "cpu_s")}

    assert [strip(r) for r in remote.records.values()] == [strip(r) for r in local.records.values()]


def test_base_that_extends_gives_a_standalone_best(sweep_file, tmp_path: Path) -> None:
    import mjsync.scenario as scenario

    if not hasattr(scenario, "read_scenario"):
        pytest.skip("this mjsync has no `extends:` in scenario files")
    child = tmp_path / "child.yaml"
    child.write_text(
        "schema_version: 1\nextends: base.yaml\nname: child\n"
        "controller: {type: rise, gains: {k: 40, alpha1: 5, alpha2: 8, chi: 150}}\n"
    )
    out = tmp_path / "out"
    p = sweep_file(base="child.yaml", budget=2)
    assert main(["sweep", str(p), "--workers", "2", "--out", str(out)]) == 0
    best = out / "best.yaml"
    assert "extends" not in yaml.safe_load(best.read_text())  # must stand alone in out/
    assert main(["validate", str(best)]) == 0


def test_progress_line_on_a_terminal_and_in_logs() -> None:
    import io

    from mjsync.sweep.progress import Progress

    tty, log = io.StringIO(), io.StringIO()
    for buf, is_tty in ((tty, True), (log, False)):
        bar = Progress(40, label="sweep x", cost_name="J", stream=buf, tty=is_tty)
        bar.start()
        for k in range(1, 41):
            bar.update(k, (0.5, 3) if k > 10 else None)
        bar.close()
    assert "\r" in tty.getvalue() and "40/40" in tty.getvalue()
    rows = log.getvalue().splitlines()
    assert "\r" not in log.getvalue() and len(rows) == 21  # start + every 5 %
    assert "best J 0.5 (#3)" in rows[-1] and "samples/s" in rows[-1] and "ETA" in rows[-1]


def test_statuses_diverged_and_error_are_caught_per_sample(sweep_file) -> None:
    from mjsync.sweep.core import eval_config
    from mjsync.sweep.evaluate import Context

    ctx = Context(eval_config(load_sweep(sweep_file())))
    div = ctx.evaluate(0, {"k": 400.0})  # far past the 1 ms stability limit
    assert div["status"] == "diverged" and not div["feasible"]
    assert div["reason"].startswith("diverged at t = ") and div["steps"] < 100
    bad = ctx.evaluate(1, {"k": -1.0})  # rejected by the controller's Gains model
    assert bad["status"] == "error" and bad["metrics"] is None and not bad["feasible"]
    assert "greater than 0" in bad["reason"] and "\n" not in bad["reason"]


def test_a_sample_that_kills_its_worker_is_an_error_and_the_rest_complete(
    sweep_file, monkeypatch
) -> None:
    import multiprocessing
    import os

    from mjsync.sweep.backends import run_local
    from mjsync.sweep.core import eval_config
    from mjsync.sweep.evaluate import Context

    if multiprocessing.get_start_method() != "fork":
        pytest.skip("the patched evaluation reaches the workers by fork only")
    real = Context.evaluate

    def evaluate(self: Context, sid: int, gains: dict[str, float]) -> dict[str, Any]:
        if sid == 2:
            os._exit(3)  # what a segfault or the OOM killer looks like to the pool
        return real(self, sid, gains)

    monkeypatch.setattr(Context, "evaluate", evaluate)
    sw = load_sweep(sweep_file(budget=5))
    recs = {r["id"]: r for r in run_local(eval_config(sw), [(k, sw.gains(k)) for k in range(5)], 2)}
    assert sorted(recs) == [0, 1, 2, 3, 4]
    assert recs[2]["status"] == "error" and "worker process died" in recs[2]["reason"]
    assert all(recs[k]["status"] == "ok" for k in (0, 1, 3, 4))


def test_integer_gains_are_sampled_as_integers(sweep_file, monkeypatch) -> None:
    from typing import ClassVar

    from mjsync import controllers
    from mjsync.controllers.rise import Rise, RiseGains

    class CountGains(RiseGains):
        n: int = 1

    class CountingRise(Rise):
        GainsModel: ClassVar[type[controllers.Gains]] = CountGains

    monkeypatch.setitem(controllers.CONTROLLERS, "rise", CountingRise)
    sw = load_sweep(sweep_file(gains={"n": {"low": 1, "high": 9}, "k": {"low": 20, "high": 50}}))
    assert sw.integer_gains == {"n"}
    got = [sw.gains(k) for k in range(20)]
    assert all(type(g["n"]) is int and 1 <= g["n"] <= 9 for g in got)
    assert all(isinstance(g["k"], float) for g in got)


def test_one_sweep_per_folder_and_no_folder_left_by_a_failed_start(
    sweep_file, tmp_path: Path, monkeypatch
) -> None:
    from mjsync.sweep import SweepUsageError
    from mjsync.sweep.core import _lock

    sw = load_sweep(sweep_file(budget=1))
    busy = tmp_path / "busy"
    busy.mkdir()
    held = _lock(busy)
    try:
        with pytest.raises(ScenarioError, match="another mjsync sweep is running"):
            run(sw, busy)
    finally:
        assert held is not None
        held.close()
    monkeypatch.setitem(sys.modules, "ray", None)  # as if Ray were not installed
    fresh = tmp_path / "fresh"
    with pytest.raises(SweepUsageError, match=r'pip install "mjsync\[ray\]"'):
        run(sw, fresh, backend="ray")
    assert not fresh.exists()


SWEEP_FILES = sorted((scenarios_dir() / "sweeps").glob("*.yaml"))
# the seed's protocol: one 10,000-sample random sweep per Table 2-2 law
PROTOCOL = {"ch2_rise", "ch2_nn", "ch2_smc"}


def test_every_table_2_2_law_has_a_protocol_sweep() -> None:
    assert {p.stem for p in SWEEP_FILES} >= PROTOCOL


def test_packaged_sweeps_by_name(tmp_path: Path, monkeypatch, capsys) -> None:
    """`mjsync sweep ch2_smc` finds the packaged sweep file from any directory."""
    monkeypatch.chdir(tmp_path)
    assert load_sweep("ch2_smc").file == scenarios_dir() / "sweeps" / "ch2_smc.yaml"
    assert main(["sweep", "no_such_sweep", "--budget", "1"]) == 2
    err = capsys.readouterr().err
    assert "no_such_sweep" in err and err.count("\n") == 1, err


@pytest.mark.parametrize("path", SWEEP_FILES, ids=lambda p: p.stem)
def test_packaged_sweep_files_load(path: Path) -> None:
    """Every shipped sweep file is valid against its base scenario's controller; the Chapter 2
    protocol sweeps follow the seed's Sec. 2.4 (10,000 random samples, cost J, the [500, 150]
    N m effort bound), the others there (probes) at least its cost and bound; Chapter 4's are
    Table 4-3's grids (k in 0.1 .. 30 and lambda in 0.1 .. 15 in steps of 0.1, kappa1 in
    0.01 .. 0.99 for (c), cost J, no constraint)."""
    sweep = load_sweep(path)
    assert sweep.spec.cost == "J"
    if path.stem.startswith("ch4_"):
        axes = {n: grid_axis(g) for n, g in sweep.spec.gains.items()}
        assert sweep.spec.sampler == "grid" and not sweep.spec.constraints
        assert np.allclose(axes["k"], np.arange(1, 301) / 10, rtol=0, atol=1e-12)
        assert np.allclose(axes["lam"], np.arange(1, 151) / 10, rtol=0, atol=1e-12)
        if "kappa1" in axes:
            assert np.allclose(axes["kappa1"], np.arange(1, 100) / 100, rtol=0, atol=1e-12)
        return
    assert [(c.metric, c.max) for c in sweep.spec.constraints] == [("max_abs_u", [500.0, 150.0])]
    if path.stem in PROTOCOL:
        assert sweep.spec.budget == 10000 and sweep.spec.sampler == "random"


REPORTS = Path(__file__).resolve().parents[1] / "reports" / "sweeps"
# tuned scenario -> the sweep whose best feasible sample it carries
TUNED = {
    "ch2_sync_rise_tuned": "ch2_rise",
    "ch2_sync_smc_tuned": "ch2_smc",
    "ch2_sync_nn_tuned": "ch2_nn",
}


@pytest.mark.parametrize("name", sorted(TUNED))
def test_tuned_scenario_reproduces_its_sweep_record(name: str) -> None:
    """A committed tuned scenario is its sweep's record, bit for bit: running it gives the J
    and efforts the sweep wrote for the sample with the same gains, and that sample is the best
    feasible one of the committed results file (a resumed sweep that finds a better one fails
    this until the scenario is updated)."""
    from mjsync.job import run
    from mjsync.scenario import load

    path = scenarios_dir() / f"{name}.yaml"
    if not path.exists():
        pytest.skip(f"no {name}.yaml yet (its sweep {TUNED[name]} has not run far enough)")
    loaded = load(path)
    gains = loaded.spec.controller.gains
    results = (REPORTS / TUNED[name] / "results.jsonl").read_text().splitlines()
    records = [json.loads(ln) for ln in results if ln.endswith("}")]
    (rec,) = [r for r in records if r["gains"] == gains]
    values = run(loaded, out=None, record=False).values
    assert rec["feasible"] and values["J"] == rec["metrics"]["J"]
    assert values["max_abs_u"] == rec["metrics"]["max_abs_u"]
    feasible = [r["cost"] for r in records if r["feasible"]]
    assert rec["cost"] == min(feasible)
    assert f"#{rec['id']}" in path.read_text()  # the file names the sample it comes from


@pytest.mark.parametrize("name", sorted(set(TUNED.values())))
def test_committed_sweep_folders_resume_with_their_sweep_files(name: str, tmp_path: Path) -> None:
    """A committed sweep folder is accepted by `--resume` with the packaged sweep file (its
    spec and base scenario's digest unchanged) and, being complete, runs nothing."""
    import shutil

    out = tmp_path / name
    shutil.copytree(REPORTS / name, out)
    outcome = run(load_sweep(scenarios_dir() / "sweeps" / f"{name}.yaml"), out, resume=True)
    assert outcome.ran_now == 0 and len(outcome.records) == 10000


# ---------------------------------------------------------------- a cost that charges for effort
def test_a_cost_may_price_effort(sweep_file, tmp_path: Path) -> None:
    """`cost: J + w * effort_tv` is computed from each sample's own metrics."""
    sw = load_sweep(sweep_file(cost="J + 1e-4 * effort_tv", budget=2))
    recs = list(run(sw, tmp_path / "out", workers=1).records.values())
    assert len(recs) == 2
    for r in recs:
        m = r["metrics"]
        assert r["cost"] == pytest.approx(m["J"] + 1e-4 * m["effort_tv"], rel=1e-12)
        assert r["cost"] > m["J"]


@pytest.mark.parametrize(
    ("cost", "words"),
    [
        ("J + w * effort_tv", "unknown name 'w'"),
        ("J + 1e-4 * t", "not t"),
        ("J + max_abs_u", "unknown name 'max_abs_u'"),
        ("J +", "syntax error"),
        ("Jx", "unknown metric 'Jx'"),
    ],
)
def test_a_bad_cost_is_a_clear_error(sweep_file, cost: str, words: str) -> None:
    p = sweep_file(cost=cost)
    with pytest.raises(ScenarioError, match="cost: ") as e:
        load_sweep(p)
    assert words in str(e.value), str(e.value)
    out = mjsync("sweep", str(p), "--budget", "1", "--out", str(p.parent / "o"))
    assert out.returncode == 2 and "Traceback" not in out.stderr and words in out.stderr


def test_cost_of_a_sample_with_a_missing_value_is_nan() -> None:
    from mjsync.sweep.cost import cost_of

    assert cost_of("J", {"J": 0.5}) == 0.5
    assert math.isnan(cost_of("J", {"J": None}))
    assert math.isnan(cost_of("J + effort_tv", {"J": 0.5, "effort_tv": None}))
    assert cost_of("J + 2 * effort_tv", {"J": 0.5, "effort_tv": 1.0}) == 2.5
