"""Plant kinds, channel models, disturbance models and metrics without forking, as for laws:
by `package.module:Class` or an installed entry point; each user class (tests/plugins/kinds.py)
runs as a built-in does and equals its built-in twin where it has one."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync import plugins
from mjsync.cli import main
from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from tests.plugins import kinds
from tests.test_plugins import ENV, ROOT

K = "tests.plugins.kinds"


def ch4(tmp_path: Path, name: str = "s", **changes: object) -> Path:
    """The seed's Sec. 4.2.2 example (two point masses) for 3 s, with `changes` at top level."""
    raw = yaml.safe_load((scenarios_dir() / "ch4_example_a.yaml").read_text())
    raw["time"]["duration"] = 3.0
    raw["metrics"] = {}
    raw["checks"] = []
    raw.update(changes)
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def result(path: Path):  # type: ignore[no-untyped-def]
    return Runner(load(path)).run()[0]


@pytest.fixture
def installed(monkeypatch):
    """Entry points of a user package for every plugin group."""
    eps = {
        "mjsync.plants": ("slider", f"{K}:Slider"),
        "mjsync.channels": ("hold", f"{K}:Hold"),
        "mjsync.disturbances": ("sines", f"{K}:Sines"),
        "mjsync.metrics": ("worst_rms", f"{K}:WorstRms"),
    }
    real = metadata.entry_points

    def fake(**kw):  # type: ignore[no-untyped-def]
        g = kw.get("group")
        if g in eps:
            return [metadata.EntryPoint(name=eps[g][0], value=eps[g][1], group=g)]
        return real(**kw)

    monkeypatch.setattr(plugins.metadata, "entry_points", fake)
    plugins._load.cache_clear()
    yield eps
    plugins._load.cache_clear()


# ---------------------------------------------------------------- plants
def test_a_user_plant_equals_the_built_in_it_copies(tmp_path: Path) -> None:
    """A slider without damping and of the point masses' 3 kg is the point mass, bit for bit."""
    ref = result(ch4(tmp_path, "ref"))
    agents = yaml.safe_load((scenarios_dir() / "ch4_example_a.yaml").read_text())["agents"]
    for a in agents:
        a["params"] = {"mass": 3.0, "damping": 0.0}
    user = result(ch4(tmp_path, "user", plant={"kind": f"{K}:Slider"}, agents=agents))
    assert np.array_equal(user.q, ref.q) and np.array_equal(user.u, ref.u)
    for a in agents:
        a["params"] = {"mass": 3.0, "damping": 5.0}
    damped = result(ch4(tmp_path, "damped", plant={"kind": f"{K}:Slider"}, agents=agents))
    assert not np.array_equal(damped.q, ref.q)


def test_a_user_plant_by_entry_point(tmp_path: Path, installed, capsys) -> None:
    loaded = load(ch4(tmp_path, plant={"kind": "slider"}))
    assert type(loaded.plant) is kinds.Slider
    assert main(["list", "plants"]) == 0
    assert "slider" in capsys.readouterr().out


# ---------------------------------------------------------------- channels
def test_a_user_channel_equals_ideal_when_it_delivers_every_step(tmp_path: Path) -> None:
    ref = result(ch4(tmp_path, "ref", comms={"default": {"model": "ideal"}}))
    every1 = {"default": {"model": f"{K}:Hold", "every": 1}}
    assert np.array_equal(result(ch4(tmp_path, "h1", comms=every1)).q, ref.q)
    every5 = {"default": {"model": f"{K}:Hold", "every": 5}}
    assert not np.array_equal(result(ch4(tmp_path, "h5", comms=every5)).q, ref.q)


def test_a_user_channel_spec_is_validated_by_its_own_model(tmp_path: Path) -> None:
    bad = ch4(tmp_path, comms={"default": {"model": f"{K}:Hold", "every": 0}})
    with pytest.raises(ScenarioError, match=r"comms\.default: .*every.*greater than or equal"):
        load(bad)
    missing = ch4(tmp_path, "m", comms={"default": {"model": f"{K}:Nope"}})
    with pytest.raises(ScenarioError, match=r"comms\.default: .*has no 'Nope'"):
        load(missing)


def test_a_user_channel_by_entry_point_and_its_locality(tmp_path: Path, installed) -> None:
    p = ch4(tmp_path, comms={"default": {"model": "hold", "every": 2}})
    loaded = load(p)
    assert loaded.links[("f1", "f2")].model == "hold"
    from mjsync.locality import check, spread

    findings = check(loaded, spread(len(loaded.followers), 2))
    assert findings and all(not f.outside and not f.own_unchanged for f in findings)


# ---------------------------------------------------------------- disturbances
def test_a_user_disturbance_equals_the_same_expression(tmp_path: Path) -> None:
    expr = {"*": {"expr": ["2*sin(3*t)"]}}
    user = {"*": {"type": f"{K}:Sines", "params": {"amplitude": [2.0], "omega": 3.0}}}
    a = result(ch4(tmp_path, "e", disturbance=expr))
    b = result(ch4(tmp_path, "u", disturbance=user))
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-12)
    assert not np.array_equal(b.q, result(ch4(tmp_path, "none")).q)


def test_a_user_disturbance_draws_from_its_followers_streams(tmp_path: Path) -> None:
    user = {"*": {"type": f"{K}:Sines",
                  "params": {"amplitude": [2.0], "omega": 3.0, "random_phase": True}}}  # fmt: skip

    def phases(p: Path) -> list[float]:
        L = load(p)
        return [float(L.disturbances[i].make(1).phi[0]) for i in L.followers]  # type: ignore[union-attr]

    ph = phases(ch4(tmp_path, "u", disturbance=user))
    assert ph[0] != ph[1]  # each follower its own stream
    assert ph == phases(ch4(tmp_path, "u2", disturbance=user))
    assert ph != phases(ch4(tmp_path, "u3", disturbance=user, seed=2))


def test_a_drawing_disturbance_is_the_same_in_every_run_and_recorded_as_applied(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Noise drawn inside d(t): two runs of one loaded scenario, a run in small chunks and
    each lane of a batch apply the same bits, and Result.d is what was applied."""
    from mjsync import runner as rn

    user = {"*": {"type": f"{K}:Noise", "params": {"sigma": 5.0}}}
    L = load(ch4(tmp_path, disturbance=user))
    a, b = Runner(L).run()[0], Runner(L).run()[0]
    assert np.array_equal(a.q, b.q) and np.array_equal(a.d, b.d)
    monkeypatch.setattr(rn, "CHUNK_BYTES", 8 * 7 * 37)  # 37-step chunks
    c = Runner(L).run()[0]
    assert np.array_equal(a.q, c.q) and np.array_equal(a.d, c.d)
    lanes = Runner(L, lanes=[L.gains] * 2).run()
    assert all(np.array_equal(a.q, r.q) for r in lanes)
    monkeypatch.undo()
    # the applied force: the first physics step of each control step drew these
    model = L.disturbances["f1"].make(1)  # type: ignore[union-attr]
    drawn = model.at_steps(0, len(a.t), L.spec.time.dt)
    assert np.array_equal(a.d[:, 0, :], drawn) and np.abs(drawn).max() > 5.0
    quiet = Runner(load(ch4(tmp_path, "q"))).run()[0]
    assert not np.allclose(a.q, quiet.q)


@pytest.mark.parametrize(
    ("entry", "where", "words"),
    [
        ({"type": f"{K}:Sines", "params": {"amplitude": [1.0], "omega": -1}},
         "disturbance.f1.params.omega", "greater than 0"),
        ({"type": f"{K}:Sines", "params": {"amplitude": [1.0], "omegaa": 1}},
         "disturbance.f1.params.omegaa", "unknown key"),
        ({"type": f"{K}:Sines", "expr": ["t"], "params": {"amplitude": [1.0], "omega": 1}},
         "disturbance.f1.expr", "belongs to expr"),
        ({"expr": ["t"], "params": {}}, "disturbance.f1.params", "not expr"),
        ({"type": "gust"}, "disturbance.f1.type", "unknown disturbance model 'gust'"),
        ({"type": "expr"}, "disturbance.f1.expr", "required key missing"),
    ],
)  # fmt: skip
def test_a_bad_disturbance_model_is_an_input_error(tmp_path: Path, entry, where, words) -> None:
    p = ch4(tmp_path, disturbance={"f1": entry})
    with pytest.raises(ScenarioError) as e:
        load(p)
    assert f"{where}: " in str(e.value) and words in str(e.value), str(e.value)


def test_a_user_disturbance_that_is_not_finite_is_reported(tmp_path: Path) -> None:
    """As an expression that stops being finite: a run-time failure (exit 3) at its time,
    naming the follower, without a traceback."""
    user = {"f1": {"type": f"{K}:Sines", "params": {"amplitude": [1.0], "omega": 1.0}}}
    p = ch4(tmp_path, disturbance=user)
    code = ("import sys, numpy as np; import tests.plugins.kinds as k; "
            "k.Sines.d = lambda self, t: np.where(t[:, None] < 1.5, 0.0, np.inf); "
            "from mjsync.cli import main; "
            f"sys.exit(main(['run', {str(p)!r}, '--out', {str(tmp_path)!r}]))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=ENV, capture_output=True,
                         text=True)  # fmt: skip
    assert out.returncode == 3, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    assert "the disturbance of f1: sines: d(t) is not finite at t = 1.5" in out.stderr, out.stderr


# ---------------------------------------------------------------- metrics
def test_a_user_metric_is_reported_and_checkable(tmp_path: Path) -> None:
    metrics = {"worst": {"metric": f"{K}:WorstRms", "window": [1.0, 3.0]},
               "worst_f2": {"metric": f"{K}:WorstRms", "agents": ["f2"]}}  # fmt: skip
    checks = [{"metric": "worst", "max": 100.0}, {"metric": "worst", "min": 100.0}]
    p = ch4(tmp_path, metrics=metrics, checks=checks)
    loaded = load(p)
    assert loaded.windows["worst_f2"] == loaded.windows["J"]  # WorstRms.window
    rep = run(loaded, tmp_path / "out", record=False)
    r = rep.result
    keep = (r.t >= 1.0 - 1e-9) & (r.t <= 3.0 + 1e-9)
    expect = max(np.sqrt(np.mean(r.error[keep, i, 0] ** 2)) for i in range(2))
    assert rep.values["worst"] == pytest.approx(expect, rel=1e-15)
    j0, j1 = loaded.windows["J"]
    keep = (r.t >= j0 - 1e-9) & (r.t <= j1 + 1e-9)
    assert rep.values["worst_f2"] == pytest.approx(np.sqrt(np.mean(r.error[keep, 1, 0] ** 2)))
    assert [c.passed for c in rep.checks] == [True, False]  # checked as a built-in is


def test_a_user_metric_by_entry_point_key(tmp_path: Path, installed, capsys) -> None:
    p = ch4(tmp_path, metrics={"worst_rms": {"window": [2.0, 3.0]}},
            checks=[{"metric": "worst_rms", "max": 1e-9}])  # fmt: skip
    rep = run(load(p), tmp_path / "out", record=False)
    assert rep.values["worst_rms"] > 1e-9 and not rep.checks[0].passed  # a check can fail
    assert main(["list", "metrics"]) == 0
    assert "worst_rms" in capsys.readouterr().out


def test_an_unknown_metric_still_lists_the_known_ones(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match=r"metrics\.worst: unknown metric 'worst'"):
        load(ch4(tmp_path, metrics={"worst": {"window": [1, 2]}}))


# ---------------------------------------------------------------- plugins that do not load
@pytest.mark.parametrize(
    ("changes", "where", "words"),
    [
        ({"plant": {"kind": "tests.plugins.broken:Plant"}}, "plant.kind",
         "cannot import 'tests.plugins.broken' (this module is broken)"),
        ({"plant": {"kind": f"{K}:Hold"}}, "plant.kind", "is not a plant kind"),
        ({"comms": {"default": {"model": f"{K}:Slider"}}}, "comms.default",
         "is not a channel model"),
        ({"comms": {"default": {"model": f"{K}:NoSpec"}}}, "comms.default",
         "NoSpec.Spec is not a mjsync.channels.ChannelSpec subclass"),
        ({"comms": {"default": {"model": f"{K}:Hold", "evry": 2}}}, "comms.default",
         "evry: unknown key (did you mean 'every'?)"),
        ({"comms": {"default": {"model": "hodl"}}}, "comms.default.model",
         "unknown model 'hodl'"),
        ({"disturbance": {"f1": {"type": f"{K}:NoD"}}}, "disturbance.f1.type",
         "NoD does not define d(t)"),
        ({"metrics": {"w": {"metric": f"{K}:BadWindow"}}}, "metrics.w.metric",
         "its window 'bogus' is no built-in metric's"),
        ({"metrics": {"J": {"metric": f"{K}:WorstRms"}}}, "metrics.J",
         "'J' is a metric's name: an instance needs its own"),
        ({"metrics": {"w": {"metric": f"{K}:WorstRms"}},
          "checks": [{"metric": "w", "max": [1.0]}]}, "checks[0].max", "w takes one number"),
        ({"metrics": {"w": {"metric": f"{K}:PerCoordinate"}, "J2": {"metric": "J"}},
          "checks": [{"metric": "w", "relative_to": "J2", "max": 1.0}]}, "checks[0].relative_to",
         "a ratio of two metrics of one number each"),
    ],
)  # fmt: skip
def test_a_plugin_that_does_not_load_is_an_input_error(tmp_path: Path, changes, where,
                                                       words) -> None:  # fmt: skip
    p = ch4(tmp_path, **changes)
    with pytest.raises(ScenarioError) as e:
        load(p)
    assert f"{where}: " in str(e.value) and words in str(e.value), str(e.value)
    out = subprocess.run([sys.executable, "-m", "mjsync", "validate", str(p)], cwd=ROOT, env=ENV,
                         capture_output=True, text=True)  # fmt: skip
    assert out.returncode == 2 and "Traceback" not in out.stderr and words in out.stderr


@pytest.mark.parametrize(
    ("metric", "words"),
    [("Garbage", "returned 'abc', not a number"),
     ("Raises", "raised RuntimeError: no such data")],
)  # fmt: skip
def test_a_user_metric_that_fails_fails_the_run_in_one_line(tmp_path: Path, metric: str,
                                                            words: str) -> None:  # fmt: skip
    p = ch4(tmp_path, metrics={"bad": {"metric": f"{K}:{metric}"}})
    out = subprocess.run([sys.executable, "-m", "mjsync", "run", str(p), "--out",
                          str(tmp_path / "o"), "--no-record"], cwd=ROOT, env=ENV,
                         capture_output=True, text=True)  # fmt: skip
    assert out.returncode == 3, out.stdout + out.stderr
    assert "Traceback" not in out.stderr and f"metric bad ({K}:{metric}) {words}" in out.stderr


def test_a_vector_user_metric_takes_per_coordinate_bounds_and_is_a_sweep_constraint(
    tmp_path: Path,
) -> None:
    metrics = {"pc": {"metric": f"{K}:PerCoordinate"}, "worst": {"metric": f"{K}:WorstRms"}}
    p = ch4(tmp_path, metrics=metrics, checks=[{"metric": "pc", "max": [10.0]}])
    rep = run(load(p), None, record=False)
    assert isinstance(rep.values["pc"], list) and len(rep.values["pc"]) == 1
    assert rep.checks[0].passed
    sweep = tmp_path / "sw.yaml"
    sweep.write_text(yaml.safe_dump({
        "schema_version": 1, "name": "sw", "base": str(p), "budget": 2, "seed": 1,
        "sampler": "random", "cost": "worst",
        "gains": {"k": {"low": 5.0, "high": 15.0}},
        "constraints": [{"metric": "pc", "max": [100.0]}],
    }))  # fmt: skip
    assert main(["sweep", str(sweep), "--workers", "1", "--out", str(tmp_path / "s")]) == 0
    lines = (tmp_path / "s" / "results.jsonl").read_text().splitlines()
    assert len(lines) == 2 and all('"worst"' in ln for ln in lines)
