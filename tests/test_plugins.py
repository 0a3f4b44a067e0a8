"""A user's law without forking (mjsync.plugins): `controller.type: package.module:Class` or an
installed entry point of "mjsync.controllers"; names that do not load are input errors; and
`mjsync list` shows what this install knows."""

from __future__ import annotations

import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
import yaml
from consensus_pd.law import ConsensusPD

from mjsync import plugins
from mjsync.cli import main
from mjsync.controllers import LAWS, get_law
from mjsync.listing import KINDS, metric_descriptions
from mjsync.metrics import J
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import METRIC_NAMES, ScenarioError, load
from tests.plugins import EXAMPLE_SRC

USER = "consensus_pd.law:ConsensusPD"
ROOT = Path(__file__).resolve().parents[1]
# subprocesses find the example package and tests.plugins as a user's installed packages would be
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(EXAMPLE_SRC), str(ROOT)])}


def scenario(tmp_path: Path, law: str, gains: dict | None = None) -> Path:
    raw = yaml.safe_load((scenarios_dir() / "ch2_sync_rise.yaml").read_text())
    raw["time"]["duration"] = 2.0
    raw["metrics"] = {"J": {"window": [1.0, 2.0]}}
    raw["controller"] = {"type": law, "gains": gains or {"kp": 200, "kd": 40}}
    raw["checks"] = []
    p = tmp_path / "user.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def test_a_user_law_runs_by_module_path(tmp_path: Path) -> None:
    loaded = load(scenario(tmp_path, USER))
    assert type(loaded.law()) is ConsensusPD
    res = Runner(loaded).run()[0]
    assert res.divergence is None and np.all(np.isfinite(res.u))
    assert J(res, (1.0, 2.0)) < J(res, (0.0, 0.5))  # it tracks: the error decays


@pytest.fixture
def entry_point(monkeypatch):
    """An installed entry point "consensus_pd" of group mjsync.controllers, as a user package's
    pyproject.toml declares it."""
    ep = metadata.EntryPoint(name="consensus_pd", value=USER, group="mjsync.controllers")
    real = metadata.entry_points

    def fake(**kw):  # type: ignore[no-untyped-def]
        return [ep] if kw.get("group") == "mjsync.controllers" else real(**kw)

    monkeypatch.setattr(plugins.metadata, "entry_points", fake)
    plugins._load.cache_clear()
    yield ep
    plugins._load.cache_clear()


def test_a_user_law_runs_by_entry_point(tmp_path: Path, entry_point, capsys) -> None:
    assert get_law("consensus_pd") is ConsensusPD
    assert "consensus_pd" in LAWS.names()
    assert type(load(scenario(tmp_path, "consensus_pd")).law()) is ConsensusPD
    assert main(["list", "controllers"]) == 0
    out = capsys.readouterr().out
    assert "consensus_pd" in out and "entry point" in out and "rise" in out


@pytest.mark.parametrize(
    ("law", "words"),
    [
        ("rsie", "unknown controller 'rsie' (did you mean 'rise'?"),
        ("no_such_package.laws:Law", "cannot import 'no_such_package.laws'"),
        ("consensus_pd.law:Nope", "has no 'Nope'"),
        ("consensus_pd.law:PDGains", "is not a controller"),
    ],
)
def test_a_law_that_does_not_load_is_a_clear_error(tmp_path: Path, law: str, words: str) -> None:
    f = scenario(tmp_path, law)
    with pytest.raises(ScenarioError, match=r"controller\.type: ") as e:
        load(f)
    assert words in str(e.value), str(e.value)
    out = subprocess.run([sys.executable, "-m", "mjsync", "validate", str(f)], cwd=ROOT, env=ENV,
                         capture_output=True, text=True)  # fmt: skip
    assert out.returncode == 2 and "Traceback" not in out.stderr and words in out.stderr


def test_user_gains_are_validated_like_built_in_ones(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match=r"controller\.gains\.kp"):
        load(scenario(tmp_path, USER, {"kp": -1, "kd": 1}))


@pytest.mark.parametrize("kind", KINDS)
def test_list_names_every_entry_with_a_description(kind: str, capsys) -> None:
    assert main(["list", kind]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"{kind} (")
    n = int(lines[0].split("(")[1].split(")")[0])
    assert n == len(lines) - 1 > 0
    assert all("[" in ln and ln.rstrip().endswith("]") for ln in lines[1:])


def test_every_metric_has_a_stated_definition() -> None:
    desc = metric_descriptions()
    from mjsync.scenario import CONTAINMENT_METRICS, FORMATION_METRICS, ON_REQUEST_METRICS

    for name in METRIC_NAMES + FORMATION_METRICS + CONTAINMENT_METRICS + ON_REQUEST_METRICS:
        assert desc.get(name), name


# ---------------------------------------------------------------- check-locality on a user law
def ring_of_8(tmp_path: Path, law: str) -> Path:
    raw = yaml.safe_load(scenario(tmp_path, law).read_text())
    params = raw["agents"][0]["params"]
    raw["agents"] = {"count": 8, "params": params}
    raw["network"] = {"generator": {"kind": "ring"}, "pins": {"f1": {"L": 4.0}}}
    raw["disturbance"] = {}
    p = tmp_path / f"ring_{law.rsplit(':')[-1]}.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def check_locality(*paths: Path) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "mjsync", "check-locality", *map(str, paths)]
    return subprocess.run(cmd, cwd=ROOT, env=ENV, capture_output=True, text=True)


def test_check_locality_passes_a_local_user_law_and_fails_one_that_peeks(tmp_path: Path) -> None:
    ok = check_locality(ring_of_8(tmp_path, USER))
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert "8 shifted: local" in ok.stdout
    peeking = ring_of_8(tmp_path, "tests.plugins.peeking:Peeking")
    bad = check_locality(peeking, ring_of_8(tmp_path, USER))  # each scenario judged on its own
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert "FAIL" in bad.stdout and "which do not hear it" in bad.stdout
    verdicts = [ln for ln in bad.stdout.splitlines() if "shifted:" in ln]
    assert "NOT local" in verdicts[0] and "8 shifted: local" in verdicts[1]


def test_reach_is_the_inbox_and_for_a_publishing_law_its_senders_inboxes(tmp_path: Path) -> None:
    from mjsync.locality import reach

    pd = load(ring_of_8(tmp_path, USER))
    assert reach(pd)[0] == {0, 1, 7}  # on a ring f1 hears f2 and f8
    rise = yaml.safe_load(ring_of_8(tmp_path, USER).read_text())
    rise["controller"] = {"type": "rise", "gains": {"k": 20, "alpha1": 2, "alpha2": 2, "chi": 1}}
    (tmp_path / "rise.yaml").write_text(yaml.safe_dump(rise))
    assert reach(load(tmp_path / "rise.yaml"))[0] == {0, 1, 2, 6, 7}


@pytest.mark.parametrize("path", sorted(scenarios_dir().glob("*.yaml")), ids=lambda p: p.stem)
def test_every_packaged_scenario_is_local_on_its_own_network(path: Path) -> None:
    from mjsync.locality import check, spread

    loaded = load(path)
    findings = check(loaded, spread(len(loaded.followers), 3))
    assert findings and all(not f.outside and not f.own_unchanged for f in findings)


# ---------------------------------------------------------------- the example package
EXAMPLE = ROOT / "examples" / "consensus_pd"


def test_the_example_package_passes_its_checks_as_installed(entry_point, tmp_path: Path) -> None:
    """examples/consensus_pd as a user installs it (its entry point): its scenario, which
    extends the packaged ch2_sync_rise by name, passes its checks; its sweep runs."""
    scen = EXAMPLE / "scenarios" / "ch2_sync_consensus_pd.yaml"
    loaded = load(scen)
    assert loaded.spec.controller.type == "consensus_pd" and type(loaded.law()) is ConsensusPD
    assert loaded.graph.followers == load(scenarios_dir() / "ch2_sync_rise.yaml").graph.followers
    assert main(["check", str(scen), "--out", str(tmp_path / "runs")]) == 0
    sweep = EXAMPLE / "scenarios" / "sweep_consensus_pd.yaml"
    out = tmp_path / "sweep"
    assert main(["sweep", str(sweep), "--budget", "2", "--workers", "1", "--out", str(out)]) == 0
    assert len((out / "results.jsonl").read_text().splitlines()) == 2
