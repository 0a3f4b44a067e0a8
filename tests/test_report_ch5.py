"""`mjsync report ch5`: the files it writes, and that its Table 5-2 and comparisons are the
scenarios' numbers."""

from __future__ import annotations

import contextlib
import io

from mjsync import cli
from mjsync.report import ch5
from mjsync.report.text import fmt
from tests.test_reputation import _full


def test_report_files_and_numbers(tmp_path) -> None:
    out = tmp_path / "reports"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli.main(["report", "ch5", "--out", str(out), "--sweeps", str(tmp_path)]) == 0
    for f in ["ch5.md", *(f"ch5/fig5-{n}.png" for n in range(2, 7))]:
        assert (out / f).is_file() and (out / f).stat().st_size > 1_000, f
        assert str(out / f) in buf.getvalue()
    md = (out / "ch5.md").read_text()
    runs = [_full(name) for name in ch5.RUNS.values()]
    for name, seed in ch5.SEED_J.items():
        w = runs[0].loaded.windows[name]
        row = " | ".join([f"J({w[0]:g}, {w[1]:g})", fmt(seed, 3),
                          *(fmt(r.values[name], 4) for r in runs)])  # fmt: skip
        assert f"| {row} |" in md, name
    assert "| p_low | 0.119 | 0.1188 (numerical), 0.1066 (Frobenius bound) |" in md
    assert "Assumption 5.1" in md and "no leader reaches f4" in md  # the severed run's checks
