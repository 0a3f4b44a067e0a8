"""The ch2 report's effort section (mjsync.report.effort): Pareto fronts, the best sample per
method and protocol, the sentence it states, and a section from sweep folders on disk."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from mjsync.report import effort
from mjsync.report.ch2 import METHODS


def test_pareto_front_keeps_exactly_the_undominated_points() -> None:
    x = np.array([1.0, 2.0, 3.0, 2.5, 0.5, np.nan, 4.0])
    y = np.array([5.0, 3.0, 1.0, 4.0, 6.0, 0.1, 1.0])
    front = effort.pareto_front(x, y)
    assert front.tolist() == [4, 0, 1, 2]  # (0.5, 6), (1, 5), (2, 3), (3, 1); NaN never
    rng = np.random.default_rng(3)
    x, y = rng.random(300), rng.random(300)
    front = set(effort.pareto_front(x, y).tolist())
    for i in range(300):
        dominated = np.any((x <= x[i]) & (y <= y[i]) & ((x < x[i]) | (y < y[i])))
        assert (i not in front) == bool(dominated)


def _folder(root: Path, name: str, rows: list[tuple[float, float, float | None, bool]]) -> None:
    d = root / name
    d.mkdir(parents=True)
    with (d / "results.jsonl").open("w") as f:
        for k, (J, u, tv, ok) in enumerate(rows):
            rec = {"id": k, "gains": {"g": k}, "status": "ok" if ok else "infeasible",
                   "metrics": {"J": J, "max_u_norm": u} | ({} if tv is None else {"effort_tv": tv}),
                   "feasible": ok,
                   "cost": J, "wall_s": 0.1}  # fmt: skip
            f.write(json.dumps(rec) + "\n")


def test_section_compares_the_protocols_from_the_records(tmp_path: Path) -> None:
    sweeps = tmp_path / "sweeps"
    J = {"nn": 0.02, "smc": 0.005, "rise": 0.01}
    for m in METHODS:
        j = J[m.key]
        _folder(sweeps, m.sweep, [(j, 100, 1e3, True), (j / 2, 900, 1e3, False)])
        _folder(sweeps, f"{m.sweep}_motor", [(j * (30 if m.key == "smc" else 10), 100, 2e3, True)])
    sec = effort.section(sweeps, tmp_path / "out", METHODS, "ch2/pareto.png")
    text = "\n".join(sec.markdown)
    assert sec.figures[0].is_file()
    assert "sliding mode < RISE < NN-adaptive with ideal actuators" in text
    assert "RISE < sliding mode < NN-adaptive on the motor and encoder (changed)" in text
    assert "sliding mode x30" in text and "RISE x10" in text
    assert "Not run yet" not in text and "Records without" not in text
    # the best is the feasible sample of least J, not the infeasible one below it
    best = {(b.method, b.protocol): b for b in effort.bests(
        {(m.key, p): effort.read_samples(sweeps / f"{m.sweep}{s}")
         for m in METHODS for p, s in effort.PROTOCOLS}, METHODS)}  # fmt: skip
    assert best["rise", "ideal"].J == 0.01


def test_section_says_which_sweeps_have_not_run(tmp_path: Path) -> None:
    sweeps = tmp_path / "sweeps"
    for m in METHODS:
        _folder(sweeps, m.sweep, [(0.01, 100, None, True), (0.1, 100, float("nan"), True)])
    text = "\n".join(effort.section(sweeps, tmp_path / "out", METHODS, "p.png").markdown)
    assert "The motor sweeps have not run yet." in text
    assert "Not run yet: `ch2_nn_motor`" in text
    assert "Records without `effort_tv`" in text
