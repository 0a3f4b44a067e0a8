"""Same scenario and seed, same bits: every committed scenario (shortened to its first control
steps) gives byte-identical trajectory.npz arrays and metrics.json (less wall times) when run
again, in another process under another hash seed, and as each lane of a batch."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import Loaded, load, resolve

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted(scenarios_dir().glob("*.yaml"))
STEPS = 150  # control steps of each shortened run
WALL = ("wall_time_s", "loop_time_s")
FIELDS = ("t", "q", "qd", "u", "d", "q_leaders", "qd_leaders")


def shortened(path: Path) -> Loaded:
    """The scenario over its first STEPS control steps, with its default metrics, no checks."""
    spec = load(path).spec
    ts = spec.time
    T = min(ts.duration, STEPS * ts.dt * ts.control_every)
    time = ts.model_copy(update={"duration": T})
    return resolve(spec.model_copy(update={"time": time, "metrics": {}, "checks": []}), path)


def digest(out: Path) -> dict[str, str]:
    """sha256 of every trajectory.npz array (dtype, shape and bytes) and of metrics.json."""
    with np.load(out / "trajectory.npz") as z:
        d = {
            k: hashlib.sha256(f"{z[k].dtype}{z[k].shape}".encode() + z[k].tobytes()).hexdigest()
            for k in sorted(z.files)
        }
    m = {k: v for k, v in json.loads((out / "metrics.json").read_text()).items() if k not in WALL}
    d["metrics.json"] = hashlib.sha256(json.dumps(m, sort_keys=True).encode()).hexdigest()
    return d


def digests(tmp: Path) -> dict[str, dict[str, str]]:
    """The digests of every committed scenario's shortened run, written under `tmp`."""
    out = {}
    for path in SCENARIOS:
        run(shortened(path), tmp / path.stem, record=False)
        out[path.stem] = digest(tmp / path.stem)
    return out


@pytest.fixture(scope="module")
def first(tmp_path_factory) -> dict[str, dict[str, str]]:
    return digests(tmp_path_factory.mktemp("first"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_a_second_run_gives_the_same_bits(path: Path, first, tmp_path: Path) -> None:
    run(shortened(path), tmp_path, record=False)
    assert digest(tmp_path) == first[path.stem]


def test_another_process_and_hash_seed_give_the_same_bits(first, tmp_path: Path) -> None:
    code = (
        "import json, sys; from pathlib import Path; from tests.test_determinism import digests;"
        "print(json.dumps(digests(Path(sys.argv[1]))))"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    r = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=900,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    assert json.loads(r.stdout.splitlines()[-1]) == first


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_each_lane_of_a_batch_is_the_single_run(path: Path) -> None:
    loaded = shortened(path)
    (alone,) = Runner(loaded).run()
    lanes = Runner(loaded, lanes=[loaded.gains] * 3).run()
    for lane in lanes:
        for f in FIELDS:
            assert np.array_equal(getattr(lane, f), getattr(alone, f), equal_nan=True), f
