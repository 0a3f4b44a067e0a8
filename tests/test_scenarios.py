"""Every scenario file that ships: it validates, runs, and its checks pass (VMAS style: the
files are discovered, not listed)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from mjsync.cli import main
from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.scenario import load
from tests.conftest import SHORT

SCENARIOS = sorted(scenarios_dir().glob("*.yaml"))


def test_scenarios_are_found() -> None:
    assert SCENARIOS, f"no scenario files under {scenarios_dir()}"


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_scenario_validates(path: Path) -> None:
    assert main(["validate", str(path)]) == 0


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_scenario_runs_and_checks_pass(path: Path) -> None:
    loaded = load(path)
    assert loaded.spec.checks, f"{path.name} has no checks"
    rep = run(loaded, out=None, record=False)
    if not rep.expects_divergence:  # a check on diverged_at: the run shows an instability
        assert rep.result.divergence is None, str(rep.result.divergence)
    failed = [f"{c.name}={c.value} ({c.bound})" for c in rep.checks if not c.passed]
    assert not failed, failed


def test_recording_holds_the_scene(variant, tmp_path: Path) -> None:
    """A real run's .rrd verifies with the rerun CLI and holds the entities a user looks at."""
    p = variant(SHORT)
    out = tmp_path / "rec"
    assert main(["run", str(p), "--out", str(out)]) == 0
    rrd = out / "recording.rrd"
    rerun_cli = str(Path(sys.executable).parent / "rerun")
    if not Path(rerun_cli).exists():
        rerun_cli = shutil.which("rerun") or rerun_cli
    assert subprocess.run([rerun_cli, "rrd", "verify", str(rrd)], timeout=120).returncode == 0
    paths = {str(c.entity_path) for c in RrdReader(rrd).stream().to_chunks()}
    expected = [
        "/world/agents/f1/link1",
        "/world/agents/f4/link2",
        "/world/leaders/L/ghost/link2",
        "/world/network/edges",
        "/world/network/pins",
        "/plots/error/f1/q1",
        "/plots/error/f4/q2",
        "/plots/effort/f2/q1",
    ]
    missing = [e for e in expected if e not in paths]
    assert not missing, f"missing {missing}; have {sorted(paths)[:20]}"
