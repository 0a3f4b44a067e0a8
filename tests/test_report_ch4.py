"""`mjsync report ch4`: the files it writes, that its numbers are the scenarios', and that the
grids it reads from sweep folders are kept and read back without them."""

from __future__ import annotations

import contextlib
import io
import json
import re

import numpy as np

from mjsync import cli
from mjsync.report import ch4
from mjsync.report.text import fmt


def _fake_grid(folder, ids_costs) -> None:
    folder.mkdir(parents=True)
    with (folder / "results.jsonl").open("w") as f:
        for sid, cost, status in ids_costs:
            f.write(json.dumps({"id": sid, "gains": {}, "status": status, "metrics": {},
                                "feasible": status == "ok", "cost": cost, "wall_s": 0.0,
                                "reason": None, "steps": 1}) + "\n")  # fmt: skip


def test_grids_are_kept_and_read_back(tmp_path) -> None:
    sweeps = tmp_path / "sweeps"
    _fake_grid(sweeps / "ch4_grid_a", [(0, 5.0, "ok"), (151, 2.5, "ok"), (152, None, "diverged")])
    keep = tmp_path / "out" / "grid_a.npz"
    g = ch4.read_grid(sweeps, keep, "ch4_grid_a")
    assert g is not None and g.J.shape == (300, 150) and not g.complete
    assert g.best() == (0.2, 0.2, 2.5)  # id 151: k index 1, lambda index 1
    assert g.status[1, 2] == ch4.STATUS["diverged"] and (g.status == -1).sum() == 45000 - 3
    again = ch4.read_grid(tmp_path / "nowhere", keep, "ch4_grid_a")
    assert again is not None and np.array_equal(again.J, g.J, equal_nan=True)
    assert ch4.read_grid(tmp_path / "nowhere", tmp_path / "none.npz", "ch4_grid_a") is None


def test_report_files_and_numbers(tmp_path) -> None:
    out = tmp_path / "reports"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli.main(["report", "ch4", "--out", str(out), "--sweeps", str(tmp_path)]) == 0
    figs = ["fig4-2", "fig4-2_tau05", "fig4-4", "fig4-5", "fig4-6", "stability_b", "kappa_c"]
    for f in ["ch4.md", *(f"ch4/{n}.png" for n in figs)]:
        assert (out / f).is_file() and (out / f).stat().st_size > 1_000, f
        assert str(out / f) in buf.getvalue()
    md = (out / "ch4.md").read_text()
    for v in "abc":
        J = ch4._run(f"ch4_delay_arms_{v}").values["J"]
        assert f"| {fmt(J)} |" in md, v
    assert "grid not run" in md and "refinement not run" in md  # no sweeps in tmp_path
    k = float(re.search(r"smallest unstable k = \*\*([0-9.]+)\*\*", md).group(1))  # type: ignore[union-attr]
    assert 3.5 <= k <= 5.0  # the window; the seed says 3.6
    for v in "bc":  # the example at tau = 0.5: (b) and (c) diverge within the run
        t = float(re.search(rf"\| \({v}\) \| 0.5 \| n/a \| at t = ([0-9.]+) s \|", md).group(1))  # type: ignore[union-attr]
        assert 0 < t < 20
