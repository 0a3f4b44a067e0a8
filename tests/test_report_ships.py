"""`mjsync report ships`: the files it writes and that its numbers are those of the scenarios
run on their own."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from mjsync import cli
from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.report import ships
from mjsync.report.text import fmt
from mjsync.scenario import load


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("reports")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli.main(["report", "ships", "--out", str(out)]) == 0
    return out, buf.getvalue()


def test_files(built) -> None:
    out, printed = built
    for f in ("ships.md", "ships/fig2-7.png", "ships/fig2-8.png"):
        assert (out / f).is_file() and (out / f).stat().st_size > 2_000, f
        assert str(out / f) in printed
    png = (out / "ships/fig2-7.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_numbers_are_the_scenarios(built) -> None:
    out, _ = built
    md = (out / "ships.md").read_text()
    for name, col in ((ships.SCENARIO, 2), (ships.CONTACTS, 3)):
        rep = run(load(scenarios_dir() / f"{name}.yaml"), None, record=False)
        rows = {r.split("|")[1].strip(): r.split("|") for r in md.splitlines()
                if r.startswith("| `")}  # fmt: skip
        for row in ships.ROWS:
            cells = rows[f"`{row.metric}` ({row.unit})"]
            assert cells[col + 1].strip() == fmt(rep.values[row.metric], 3), row.metric
    assert "(met)" in md


def test_closest_pass_is_the_crossing() -> None:
    rep = run(load(scenarios_dir() / f"{ships.SCENARIO}.yaml"), None, record=False)
    a, b, dist, when = ships.closest_pass(rep)
    assert {a, b} == {"f1", "f4"} and dist == pytest.approx(rep.values["min_separation"])
    assert 0.3 < when < 0.7
    assert ships.settling(rep) < 10.0
    peak_t, peak_m_t, late_f, late_m = ships.efforts(rep)
    assert late_f < rep.values["max_force_norm"] and late_m < rep.values["max_moment"]
    assert peak_t < 1.0 and peak_m_t < 1.0
    n, (t0, t1) = ships.touching(rep)
    assert n > 0 and 0.3 < t0 < when < t1 < 0.7
    assert n < rep.values["contacts"]  # several contact points per step
