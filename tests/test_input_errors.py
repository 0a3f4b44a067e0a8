"""Inputs that used to get through the loader (a traceback, or a run that "diverged"), each now
a one-line error naming the file, the key and the reason (exit 2)."""

from __future__ import annotations

import math

import pytest
import yaml

from mjsync.cli import main
from mjsync.scenario import ScenarioError, load
from tests.conftest import DEFAULT

INF, NAN = math.inf, math.nan
ARM = {"p1": 3.7, "p2": 0.22, "p3": 0.19, "fd1": 5.3, "fd2": 1.1}


def _agents(**changes) -> list[dict]:
    raw = yaml.safe_load(DEFAULT.read_text())["agents"]
    raw[0] = {**raw[0], **changes}
    return raw


@pytest.mark.parametrize(
    ("overrides", "path", "reason"),
    [
        ({"network": {"edges": [["f1", "f2", INF], ["f1", "f3"], ["f2", "f3"], ["f3", "f4"]]}},
         "network.edges[0]", "finite and > 0, got inf"),
        ({"network": {"pins": {"f1": {"L": NAN}}}}, "network.pins.f1.L", "finite and > 0"),
        ({"network": {"pins": {"f1": {"L": INF}}}}, "network.pins.f1.L", "finite and > 0"),
        ({"network": {"weights": {"a": INF}}}, "network.weights.a", "finite number"),
        ({"controller": {"gains": {"k": INF}}}, "controller.gains.k", "finite number"),
        ({"controller": {"gains": {"k": "50"}}}, "controller.gains.k", "valid number (got '50')"),
        ({"controller": {"gains": {"k": True}}}, "controller.gains.k", "valid number (got True)"),
        ({"agents": _agents(params={**ARM, "p1": INF})}, "agents[0].params.p1", "finite number"),
        ({"agents": _agents(q0=[1e308, 0.0])}, "agents[0].q0", "beyond divergence.max_abs_state"),
        ({"checks": [{"metric": "max_abs_u", "max": [500, NAN]}]}, "checks[0].max",
         "bound must be finite"),
        ({"seed": -1}, "seed", "greater than or equal to 0"),
        ({"time": {"control_every": 10**60}}, "time.control_every", "less than or equal"),
        ({"time": {"control_every": 20000}}, "time.control_every", "longer than the run"),
        ({"agents": _agents(params={**ARM, "p2": 1e308})}, "agents[0].params",
         "no finite positive masses"),
        ({"comms": {"default": {"model": "constant", "tau": 0.0, "estimate": 10**400}}},
         "comms.default.estimate", "too large for a float"),
    ],
)  # fmt: skip
def test_bad_values_are_input_errors(variant, overrides, path, reason) -> None:
    with pytest.raises(ScenarioError) as err:
        load(variant(overrides))
    assert err.value.path == path, str(err.value)
    assert reason in err.value.reason, str(err.value)


def test_not_utf8_is_one_line(tmp_path, capsys) -> None:
    p = tmp_path / "latin1.yaml"
    p.write_bytes(DEFAULT.read_bytes().replace(b"Seed", b"S\xe9ed", 1))
    assert main(["validate", str(p)]) == 2
    err = capsys.readouterr().err
    data = p.read_bytes()
    at = data.index(b"\xe9")
    line = data.count(b"\n", 0, at) + 1
    assert err == f"error: {p}:{line}: not UTF-8 text: byte 0xe9 at offset {at}\n"


def test_negative_seed_on_the_command_line(capsys) -> None:
    assert main(["run", str(DEFAULT), "--seed", "-1", "--no-record"]) == 2
    assert capsys.readouterr().err == f"error: {DEFAULT}: seed: --seed must be >= 0, got -1\n"


def test_no_mujoco_log_is_written(variant, tmp_path, monkeypatch) -> None:
    """An infinite plant parameter is refused before MuJoCo sees it (it would write
    MUJOCO_LOG.TXT into the working directory)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ScenarioError):
        load(variant({"agents": _agents(params={**ARM, "fd1": INF})}))
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


@pytest.mark.parametrize(
    "overrides",
    [
        {"controller": {"gains": {"k": "x" * 1_000_000}}},
        {"network": {"edges": [["f1", "y" * 1_000_000]]}},
        {"time": {"z" * 100_000: 1}},
    ],
)
def test_long_values_are_cut_in_the_error(variant, capsys, overrides) -> None:
    p = variant(overrides)
    assert main(["validate", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and len(err) < 800 and "more characters)" in err


def test_an_endless_file_is_refused(capsys) -> None:
    assert main(["validate", "/dev/zero"]) == 2
    assert capsys.readouterr().err == "error: /dev/zero: larger than 4 MiB: not a scenario\n"


def test_the_documented_default_windows_are_the_codes() -> None:
    """docs/scenario.md states default_windows as formulas of T: the same as the code's."""
    from pathlib import Path

    from mjsync.scenario import default_windows

    doc = " ".join((Path(__file__).parents[1] / "docs" / "scenario.md").read_text().split())
    stated = {
        "J": ("[min(2, T/5), T]", lambda T: (min(2, T / 5), T)),
        "max_u_norm": ("[min(0.2, T/50), T]", lambda T: (min(0.2, T / 50), T)),
        "final_tracking_error": ("[max(0, T - 1), T]", lambda T: (max(0, T - 1), T)),
        "formation_error_pos": ("[max(0, T - 5), T]", lambda T: (max(0, T - 5), T)),
        "hull_distance": ("[max(0, T - 10), T]", lambda T: (max(0, T - 10), T)),
        "contacts": ("[0, T]", lambda T: (0, T)),
    }
    for name, (text, window) in stated.items():
        assert text in doc, (name, text)
        for T in (0.5, 10.0, 100.0):
            assert default_windows(T)[name] == pytest.approx(window(T)), (name, T)


@pytest.mark.parametrize(
    ("overrides", "path", "suggestion"),
    [
        ({"time": {"duraton": 3}}, "time.duraton", "duration"),
        ({"leader": []}, "leader", "leaders"),
        ({"controller": {"gains": {"alpha11": 1}}}, "controller.gains.alpha11", "alpha1"),
        ({"metrics": {"J": {"windw": [0, 1]}}}, "metrics.J.windw", "window"),
        ({"agents": _agents(paramss={})}, "agents[0].paramss", "params"),
        ({"agents": _agents(params={**ARM, "fdd1": 1.0})}, "agents[0].params.fdd1", "fd1"),
        ({"comms": {"links": [{"from": "f1", "to": "f2",
                               "channel": {"model": "jitter", "alhpa": 0.1, "beta": 0.0}}]}},
         "comms.links[0].channel.alhpa", "alpha"),
    ],
)  # fmt: skip
def test_a_misspelled_key_gets_a_suggestion(variant, overrides, path, suggestion) -> None:
    with pytest.raises(ScenarioError) as err:
        load(variant(overrides))
    assert err.value.path == path, str(err.value)
    assert err.value.reason.startswith(f"unknown key (did you mean '{suggestion}'?)"), str(
        err.value
    )


def test_no_suggestion_when_nothing_is_close(variant) -> None:
    with pytest.raises(ScenarioError) as err:
        load(variant({"time": {"qqqq": 3}}))
    assert err.value.reason == "unknown key"
