"""A 200-sample sweep whose driver is killed (SIGKILL) three times at random moments and
resumed each time ends with the records of an uninterrupted sweep: a kill at any instant leaves
results.jsonl readable, and a resume repeats no finished sample."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mjsync.sweep.results import read_results
from tests.conftest import DEFAULT, deep_update

BUDGET = 200
TIMES = ("wall_s", "cpu_s")
BASE = {  # the default scenario over 0.3 s: a sample is a few milliseconds of simulation
    "time": {"duration": 0.3},
    "metrics": {
        "J": {"window": [0.1, 0.3]},
        "max_u_norm": {"window": [0.05, 0.3]},
        "max_abs_u": {"window": [0.05, 0.3]},
        "final_tracking_error": {"window": [0.2, 0.3]},
    },
    "checks": [],
}


def _sweep(tmp: Path) -> Path:
    base = deep_update(yaml.safe_load(DEFAULT.read_text()), BASE)
    (tmp / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    sweep = {
        "schema_version": 1, "name": "kill", "base": "base.yaml", "seed": 3,
        "sampler": "random", "budget": BUDGET, "cost": "J",
        "gains": {"k": {"low": 5, "high": 60}, "alpha1": {"low": 1, "high": 8},
                  "alpha2": {"low": 1, "high": 10}, "chi": {"low": 0, "high": 300}},
        "constraints": [{"metric": "max_abs_u", "max": [500, 150]}],
    }  # fmt: skip
    (tmp / "sweep.yaml").write_text(yaml.safe_dump(sweep, sort_keys=False))
    return tmp / "sweep.yaml"


def _start(sweep: Path, out: Path, resume: bool) -> subprocess.Popen[bytes]:
    args = [sys.executable, "-m", "mjsync", "sweep", str(sweep), "--out", str(out)]
    args += ["--workers", "2", "--batch", "2"] + (["--resume"] if resume else [])
    return subprocess.Popen(
        args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True
    )


def _tail(proc: subprocess.Popen[bytes]) -> str:
    return proc.stderr.read().decode()[-2000:] if proc.stderr else ""


def _lines(path: Path) -> int:
    return path.read_bytes().count(b"\n") if path.exists() else 0


def _numbers(out: Path) -> dict[int, dict[str, Any]]:
    recs = [json.loads(ln) for ln in (out / "results.jsonl").read_text().splitlines()]
    ids = [r["id"] for r in recs]
    assert len(ids) == len(set(ids)), "a sample ran twice"
    return {r["id"]: {k: v for k, v in r.items() if k not in TIMES} for r in recs}


def test_three_kills_and_resumes_give_the_uninterrupted_records(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path)
    whole = _start(sweep, tmp_path / "whole", resume=False)
    assert whole.wait(timeout=600) == 0, (
        whole.stderr.read().decode()[-2000:] if whole.stderr else ""
    )

    out = tmp_path / "killed"
    rng = np.random.default_rng(2015)  # the test's own: where the kills fall
    targets = sorted(rng.integers(5, BUDGET - 20, size=3))
    results = out / "results.jsonl"
    sessions: list[int] = []
    for k, target in enumerate(targets):
        proc = _start(sweep, out, resume=k > 0)
        deadline = time.monotonic() + 300
        while _lines(results) < target and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        time.sleep(float(rng.uniform(0, 0.05)))  # then a random instant
        before = _lines(results)
        os.kill(proc.pid, signal.SIGKILL)  # the driver only: its workers may live on a while
        proc.wait(timeout=60)
        sessions.append(proc.pid)
        records, _ = read_results(results)  # readable whatever the instant
        assert len(records) >= min(before, BUDGET) - 1
    last = _start(sweep, out, resume=True)
    assert last.wait(timeout=600) == 0, _tail(last)
    for pid in sessions:  # workers of a killed driver still running (they end within 1 s)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(pid, signal.SIGKILL)
    assert _numbers(out) == _numbers(tmp_path / "whole")
    assert len(_numbers(out)) == BUDGET
