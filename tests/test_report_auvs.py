"""`mjsync report auvs`: the files it writes and that its numbers are the scenario's."""

from __future__ import annotations

import contextlib
import io

from mjsync import cli
from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.report import auvs
from mjsync.report.text import fmt
from mjsync.scenario import load


def test_report_files_and_numbers(tmp_path) -> None:
    out = tmp_path / "reports"
    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        assert cli.main(["report", "auvs", "--out", str(out)]) == 0
    # progress while it runs, on stderr (stdout is the summary)
    assert err.getvalue() == f"  running {auvs.SCENARIO} (100 s simulated)\n", err.getvalue()
    for f in ("auvs.md", "auvs/fig3-2.png", "auvs/fig3-3.png", "auvs/fig3-4.png"):
        assert (out / f).is_file() and (out / f).stat().st_size > 1_000, f
        assert str(out / f) in buf.getvalue()
    md = (out / "auvs.md").read_text()
    rep = run(load(scenarios_dir() / f"{auvs.SCENARIO}.yaml"), None, record=False)
    for name, *_ in auvs.ROWS:
        assert f"| {fmt(rep.values[name], 3)} |" in md, name
    assert rep.values["hull_distance"] <= 0.005 and rep.values["equilibrium_distance"] <= 0.01
