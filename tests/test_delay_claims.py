"""The seed's Chapter 4 claims, as a new user runs them (the issue's acceptance):

- Sec. 4.2.2, tau = 0.2: (b) exact self-delay converges, (a) keeps a bounded nonzero error,
  (c) inexact self-delay ends below (a); tau = 0.5: (b) and (c) diverge (detected, with the
  time), (a) stays bounded.
- Sec. 4.5, the Table 4-3 gains on the arms: J(c) < J(a) < J(b), (c) 8-20 % better than (a) and
  50-70 % better than (b) (the seed: 12.5 % and 58.8 %).
"""

from __future__ import annotations

import json
from functools import cache

import pytest

from mjsync.cli import main
from mjsync.job import RunReport, run
from mjsync.paths import scenarios_dir
from mjsync.scenario import load


@cache
def report(name: str) -> RunReport:
    return run(load(scenarios_dir() / f"{name}.yaml"), out=None, record=False)


def final(name: str) -> float:
    return float(report(name).values["final_tracking_error"])  # type: ignore[arg-type]


def test_example_tau_02() -> None:
    assert final("ch4_example_b") <= 1e-3
    a = final("ch4_example_a")
    assert 1e-3 < a < 1.0 and report("ch4_example_a").result.divergence is None
    assert final("ch4_example_c") < a


def test_example_tau_05(tmp_path) -> None:
    a = report("ch4_example_a_tau05")
    assert a.result.divergence is None and 1e-3 < final("ch4_example_a_tau05") < 3.0
    for v in ("b", "c"):
        name = f"ch4_example_{v}_tau05"
        out = tmp_path / name
        assert main(["run", str(scenarios_dir() / f"{name}.yaml"), "--out", str(out),
                     "--no-record"]) == 0  # fmt: skip
        m = json.loads((out / "metrics.json").read_text())
        assert m["diverged"] is True and m["passed"] is True
        assert 0 < m["divergence"]["t"] < 20 and m["diverged_at"] == m["divergence"]["t"]


def test_arms_table_4_3_ordering() -> None:
    J = {v: float(report(f"ch4_delay_arms_{v}").values["J"]) for v in "abc"}  # type: ignore[arg-type]
    assert J["c"] < J["a"] < J["b"]
    assert 0.08 <= 1 - J["c"] / J["a"] <= 0.20
    assert 0.50 <= 1 - J["c"] / J["b"] <= 0.70


@pytest.mark.parametrize("v", ["a", "b", "c"])
def test_arms_do_not_diverge(v: str) -> None:
    assert report(f"ch4_delay_arms_{v}").result.divergence is None
