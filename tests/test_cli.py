"""The command line as a user meets it: exit codes, one-line errors, outputs, determinism."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mjsync.cli import main
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import SHORT, SHORT_METRICS, error_line


def mjsync(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mjsync", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_failing_check_exits_1_naming_check(variant, capsys) -> None:
    p = variant({**SHORT, "checks": [{"metric": "J", "max": 1e-6}]})
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert "check J = " in err and "violates <= 1e-06" in err


def test_passing_check_exits_0(variant) -> None:
    p = variant({**SHORT, "checks": [{"metric": "max_abs_u", "max": [1e4, 1e4]}]})
    assert main(["check", str(p)]) == 0


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("schema_version: 1\nname: x\n  bad: [indent\n", "invalid YAML"),
        ("- just\n- a list\n", "must be a YAML mapping"),
    ],
)
def test_malformed_yaml_exit_2_one_line(tmp_path: Path, text: str, needle: str) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    for cmd in ("check", "run", "validate"):
        r = mjsync(cmd, str(p))
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in r.stderr
        assert str(p) in lines[0] and needle in lines[0]


@pytest.mark.parametrize(
    ("overrides", "path", "reason"),
    [
        ({"time": {"duraton": 3}}, "time.duraton", "unknown key"),
        ({"controller": {"gains": {"k": -1}}}, "controller.gains.k", "greater than 0"),
        ({"controller": {"gains": {"kk": 1}}}, "controller.gains.kk", "unknown key"),
        ({"network": {"edges": [["f1", "f9"]]}}, "network.edges[0]", "unknown follower 'f9'"),
        ({"network": {"pins": {}}}, "network", "no follower is pinned"),
        (
            {"network": {"edges": [["f1", "f2"], ["f3", "f4"]]}},
            "network",
            "not connected: components {f1, f2} | {f3, f4}",
        ),
        (
            {"leaders": [{"name": "L", "trajectory": {"expr": ["2*sin(2*t)", "foo(t)"]}}]},
            "leaders[0].trajectory.expr",
            "foo",
        ),
        ({"disturbance": {"f1": {"expr": ["1"]}}}, "disturbance.f1.expr", "needs 2 expressions"),
        ({"plant": {"kind": "tank"}}, "plant.kind", "unknown plant kind 'tank'"),
        ({"schema_version": 7}, "schema_version", "1"),
        ({"time": {"duration": float("inf")}}, "time.duration", "finite"),
        ({"time": {"duration": 1e9, "dt": 1e-6}}, "time.duration", "more than the 100,000,000"),
    ],
)
def test_bad_input_names_file_key_and_reason(variant, overrides, path, reason) -> None:
    p = variant(overrides)
    r = mjsync("validate", str(p))
    assert r.returncode == 2
    line = r.stderr.strip()
    assert "\n" not in line and "Traceback" not in line
    assert error_line(line, p, path, "error: "), line
    assert reason in line, line


def test_duplicate_yaml_key_is_an_error(tmp_path: Path, variant) -> None:
    p = variant()
    p.write_text(p.read_text() + "seed: 3\n")
    r = mjsync("validate", str(p))
    assert r.returncode == 2 and "duplicate key 'seed'" in r.stderr


def test_run_writes_outputs_and_metrics_fields(variant, tmp_path: Path) -> None:
    p = variant(SHORT)
    out = tmp_path / "out"
    assert main(["run", str(p), "--out", str(out)]) == 0
    m = json.loads((out / "metrics.json").read_text())
    for key in (
        "J",
        "max_u_norm",
        "max_abs_u",
        "final_tracking_error",
        "diverged",
        "wall_time_s",
        "loop_time_s",
        "steps",
        "checks",
    ):
        assert key in m, key
    assert m["steps"] == 1000 and m["diverged"] is False and len(m["max_abs_u"]) == 2
    z = np.load(out / "trajectory.npz")
    assert z["q"].shape == (1000, 4, 2) and z["u"].shape == (1000, 4, 2)
    assert list(z["agents"]) == ["f1", "f2", "f3", "f4"]
    assert (out / "recording.rrd").stat().st_size > 0


def test_same_seed_bit_identical_trajectory(variant, tmp_path: Path) -> None:
    p = variant(SHORT)
    for k in (1, 2):
        assert (
            main(["run", str(p), "--out", str(tmp_path / f"r{k}"), "--no-record", "--seed", "5"])
            == 0
        )
    a = (tmp_path / "r1" / "trajectory.npz").read_bytes()
    b = (tmp_path / "r2" / "trajectory.npz").read_bytes()
    assert a == b


def test_divergence_detected_reported_and_outputs_kept(variant, tmp_path: Path) -> None:
    p = variant(
        {"time": {"duration": 3.0}, "metrics": SHORT_METRICS, "controller": {"gains": {"k": 400}}}
    )
    out = tmp_path / "div"
    r = mjsync("run", str(p), "--out", str(out))
    assert r.returncode == 3
    assert "DIVERGED: diverged at t = " in r.stdout and "agent f" in r.stdout
    m = json.loads((out / "metrics.json").read_text())
    assert m["diverged"] is True and 0 < m["divergence"]["t"] < 3.0 and m["partial"] is True
    z = np.load(out / "trajectory.npz")
    assert 0 < len(z["t"]) < 3000  # what ran before the divergence is kept
    assert (out / "recording.rrd").exists()


@pytest.mark.parametrize(
    ("expr", "t_fail"), [("log(0.5 - t)", 0.5), ("sqrt(t - 2)", 0.0), ("sqrt(0.25 - t)", 0.25)]
)
def test_an_expression_failing_at_run_time_exits_3_and_keeps_what_ran(
    variant, tmp_path: Path, expr: str, t_fail: float
) -> None:
    p = variant({**SHORT, "leaders": [{"name": "L", "trajectory": {"expr": [expr, "cos(t)"]}}]})
    out = tmp_path / "fail"
    assert main(["run", str(p), "--out", str(out)]) == 3
    m = json.loads((out / "metrics.json").read_text())
    assert m["failed"].startswith(f"failed at t = {t_fail:g} s: leader L: entry 0: ")
    assert expr in m["failed"] and m["partial"] is True and m["passed"] is False
    z = np.load(out / "trajectory.npz")
    assert len(z["t"]) == round(t_fail / 0.001)  # every step before the failure
    assert (out / "recording.rrd").exists()


def test_a_disturbance_failing_at_run_time_names_its_agents(variant) -> None:
    p = variant({**SHORT, "disturbance": {"f2": {"expr": ["1/(t - 0.25)", "0"]},
                                          "f3": {"expr": ["1/(t - 0.25)", "0"]}}})  # fmt: skip
    res = Runner(load(p)).run()[0]
    assert res.failed is not None and res.failed.startswith(
        "failed at t = 0.25 s: the disturbance of f2, f3: entry 0: "
    )
    assert len(res.t) == 250


def test_packaged_scenario_by_name_from_any_directory(tmp_path: Path) -> None:
    r = mjsync("validate", "ch2_sync_rise", cwd=tmp_path)
    assert r.returncode == 0, r.stderr


def test_view_missing_file_exit_2(tmp_path: Path) -> None:
    r = mjsync("view", str(tmp_path / "nope.rrd"))
    assert r.returncode == 2 and "no such recording file" in r.stderr


def test_extends_merges_parent_and_replaces_controller(tmp_path: Path) -> None:
    from mjsync.paths import scenarios_dir
    from mjsync.scenario import load

    child = tmp_path / "child.yaml"
    child.write_text(
        f"schema_version: 1\nextends: {scenarios_dir() / 'ch2_sync_rise.yaml'}\nname: child\n"
        "time: {control_every: 2}\n"
        "controller: {type: sliding_mode, gains: {alpha: 1, beta: 10, K: 5, beta_s: 1}}\n"
    )
    loaded = load(child)
    assert loaded.spec.name == "child" and loaded.spec.time.control_every == 2
    assert loaded.spec.time.dt == 0.001  # merged from the parent's time mapping
    assert loaded.spec.controller.type == "sliding_mode" and "k" not in loaded.spec.controller.gains
    assert len(loaded.spec.agents) == 4


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("extends: nope.yaml\n", "extends: no such scenario file 'nope.yaml'"),
        ("extends: loop.yaml\n", "extends: circular"),
        ("extends: [1]\n", "extends: must be a path"),
    ],
)
def test_extends_errors(tmp_path: Path, text: str, reason: str) -> None:
    p = tmp_path / "loop.yaml"
    p.write_text(text)
    r = mjsync("validate", str(p))
    assert r.returncode == 2 and reason in r.stderr, r.stderr


@pytest.mark.parametrize("web", [False, True])
def test_view_listens_on_loopback_unless_told(tmp_path: Path, monkeypatch, capsys, web) -> None:
    import mjsync.cli as cli

    rrd = tmp_path / "r.rrd"
    rrd.write_bytes(b"")
    calls: list[list[str]] = []
    monkeypatch.setattr(cli.subprocess, "call", lambda cmd: calls.append(cmd) or 0)
    monkeypatch.setenv("DISPLAY", ":0")
    extra = ["--web"] if web else []
    assert main(["view", str(rrd), *extra]) == 0
    cmd = calls[-1]
    assert cmd[cmd.index("--bind") + 1] == "127.0.0.1" and ("--web-viewer" in cmd) == web
    assert capsys.readouterr().err == ""
    assert main(["view", str(rrd), *extra, "--bind", "0.0.0.0"]) == 0
    assert calls[-1][calls[-1].index("--bind") + 1] == "0.0.0.0"
    err = capsys.readouterr().err
    assert err.startswith("note: the viewer's servers listen on 0.0.0.0") and err.count("\n") == 1


def test_ctrl_c_writes_the_run_so_far_and_exits_130(variant, tmp_path, monkeypatch) -> None:
    import mjsync.runner as runner

    calls = {"n": 0}
    rows = runner.Runner.leader_rows

    def interrupt_on_third(self, *a, **k):
        calls["n"] += 1
        if calls["n"] == 3:  # the warm-up, the first chunk, then Ctrl-C
            raise KeyboardInterrupt
        return rows(self, *a, **k)

    monkeypatch.setattr(runner, "MAX_CHUNK", 500)
    monkeypatch.setattr(runner.Runner, "leader_rows", interrupt_on_third)
    p = variant(SHORT)
    out = tmp_path / "out"
    assert main(["run", str(p), "--out", str(out), "--no-record"]) == 130
    m = json.loads((out / "metrics.json").read_text())
    assert m["interrupted"] == "interrupted at t = 0.5 s" and m["partial"] is True
    tr = np.load(out / "trajectory.npz")
    assert len(tr["t"]) == 500 and np.isfinite(tr["q"]).all()


def test_view_without_a_display_says_use_web(tmp_path: Path, monkeypatch, capsys) -> None:
    import mjsync.cli as cli

    rrd = tmp_path / "r.rrd"
    rrd.write_bytes(b"")
    monkeypatch.setattr(cli.sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(cli.subprocess, "call", lambda cmd: pytest.fail("viewer started"))
    assert main(["view", str(rrd)]) == 2
    err = capsys.readouterr().err
    assert (
        err == f"error: {rrd}: no display here (DISPLAY is unset): use `mjsync view --web {rrd}`\n"
    )


def test_run_prints_the_view_command(variant, tmp_path, capsys) -> None:
    out = tmp_path / "out"
    assert main(["run", str(variant(SHORT)), "--out", str(out)]) == 0
    assert f"  view:  mjsync view {out / 'recording.rrd'}\n" in capsys.readouterr().out


def test_two_runs_are_two_recordings_and_open_together(variant, tmp_path, monkeypatch) -> None:
    from rerun.chunk import RrdReader

    import mjsync.cli as cli

    p = variant(SHORT)
    outs = [tmp_path / "a", tmp_path / "b"]
    for out in outs:
        assert main(["run", str(p), "--out", str(out)]) == 0
    ids = [RrdReader(o / "recording.rrd").recordings()[0].recording_id for o in outs]
    assert ids[0] != ids[1]
    calls: list[list[str]] = []
    monkeypatch.setattr(cli.subprocess, "call", lambda cmd: calls.append(cmd) or 0)
    monkeypatch.setenv("DISPLAY", ":0")
    files = [str(o / "recording.rrd") for o in outs]
    assert main(["view", *files]) == 0
    assert calls[-1][3:5] == files


def test_a_recording_is_named_by_scenario_seed_gains_and_folder(variant, tmp_path) -> None:
    from mjsync.outputs import recording_name
    from mjsync.scenario import load as load_scenario

    p = variant(SHORT)
    a = recording_name(load_scenario(p), tmp_path / "run1" / "recording.rrd")
    b = recording_name(load_scenario(p, seed=9), tmp_path / "run1" / "recording.rrd")
    c = recording_name(
        load_scenario(variant({**SHORT, "controller": {"gains": {"k": 51}}}, name="v2.yaml")),
        tmp_path / "run1" / "recording.rrd",
    )
    assert a.startswith("ch2_sync_rise seed 1 gains ") and a.endswith(" (run1)")
    assert a.replace("seed 1", "seed 9") == b and a.split()[4] != c.split()[4]
