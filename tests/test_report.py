"""`mjsync report ch2`: the files it writes, the numbers in ch2.md (seed's and ours), the
chattering and residual-error findings, the sweep summary, and the measures on synthetic
signals.

The three 10 s scenarios run twice in this module: once through the command (module fixture
`built`) and once independently through `mjsync.job.run` (`independent`), ~1.5-3 s each.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from mjsync import __version__, cli
from mjsync import report as rp
from mjsync.job import RunReport, run
from mjsync.paths import scenarios_dir
from mjsync.report import analysis as an
from mjsync.report import ch2
from mjsync.report.sweeps import describe, gains_match, read_sweep_status
from mjsync.scenario import load

SEED_NUMBERS = ("0.638", "0.569", "0.0863", "352", "500", "73.4")
# the swept gains of the RISE scenario Table 2-2 runs (the fake sweep's best equals them)
RISE_GAINS = {
    k: v
    for k, v in load(ch2.scenario_path(ch2.BY_KEY["rise"])).gains["f1"].model_dump().items()
    if k in ("k", "alpha1", "alpha2", "chi")
}


def _record(i: int, J: float, feasible: bool = True) -> dict:
    return {
        "id": i,
        "gains": {"alpha": 10.0 + i, "beta": 12.0, "K": 100.0, "beta_s": 40.0},
        "status": "ok" if feasible else "infeasible",
        "metrics": {"J": J},
        "feasible": feasible,
        "cost": J if feasible else None,
        "wall_s": 1.0,
    }


def make_sweeps(root: Path) -> Path:
    """Fake sweep folders: ch2_rise complete (best = the scenario's gains), ch2_smc partial
    (3 records and a line cut short), ch2_nn absent."""
    rise = root / "ch2_rise"
    rise.mkdir(parents=True)
    (rise / "summary.json").write_text(
        json.dumps(
            {
                "sweep": "ch2_rise",
                "budget": 10000,
                "samples": 10000,
                "complete": True,
                "counts": {"ok": 8000, "infeasible": 1900, "diverged": 100, "error": 0},
                "feasible_fraction": 0.8,
                "cost": "J",
                "best": {"id": 42, "gains": RISE_GAINS, "cost": 0.0581, "metrics": {}},
            }
        )
    )
    smc = root / "ch2_smc"
    smc.mkdir()
    lines = [json.dumps(_record(i, J, ok)) for i, (J, ok) in enumerate([(0.2, True), (9, False)])]
    lines.append(json.dumps(_record(2, 0.1)))
    (smc / "results.jsonl").write_text("\n".join(lines) + '\n{"id": 3, "gai')
    (smc / "sweep.yaml").write_text("spec:\n  name: ch2_smc\n  budget: 10000\n")
    probe = root / "ch2_probe"  # a sweep of no method's: listed under "Other"
    probe.mkdir()
    (probe / "results.jsonl").write_text(json.dumps(_record(0, 0.03)) + "\n")
    (probe / "sweep.yaml").write_text("spec:\n  name: ch2_probe\n  budget: 4\n")
    (root / "ch2_empty").mkdir()  # no results: not listed
    return root


def _snapshot(root: Path) -> dict[str, tuple[bytes, int]]:
    return {str(p): (p.read_bytes(), p.stat().st_mtime_ns) for p in root.rglob("*") if p.is_file()}


EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "consensus_pd" / "scenarios"


def user_scenario(root: Path, **changes: object) -> Path:
    """The example package's Ch. 2 scenario, its law named by module path (not installed)."""
    p = root / f"user{len(changes)}.yaml"
    text = {"extends": str(EXAMPLE / "ch2_sync_consensus_pd.yaml"),
            "controller": {"type": "consensus_pd.law:ConsensusPD",
                           "gains": {"kp": 200.0, "kd": 40.0}}} | changes  # fmt: skip
    p.write_text(json.dumps(text))
    return p


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict:
    root = tmp_path_factory.mktemp("report")
    sweeps = make_sweeps(root / "sweeps")
    before = _snapshot(sweeps)
    out = root / "out"
    buf = io.StringIO()
    user = user_scenario(root)
    with contextlib.redirect_stdout(buf):
        rc = cli.main(
            ["report", "ch2", "--out", str(out), "--sweeps", str(sweeps), "--with", str(user)]
        )
    return {
        "rc": rc,
        "user": user,
        "out": out,
        "stdout": buf.getvalue(),
        "md": (out / "ch2.md").read_text() if (out / "ch2.md").exists() else "",
        "sweeps_before": before,
        "sweeps_after": _snapshot(sweeps),
    }


@pytest.fixture(scope="module")
def independent() -> dict[str, RunReport]:
    return {m.key: run(load(ch2.scenario_path(m)), out=None, record=False) for m in ch2.METHODS}


@pytest.fixture(scope="module")
def numbers(independent: dict[str, RunReport]) -> dict[str, ch2.MethodNumbers]:
    return {k: ch2.method_numbers(r.result, r.loaded.windows) for k, r in independent.items()}


def _row(md: str, m: ch2.Method) -> list[str]:
    prefix = f"| {m.ref} {m.label} |"
    rows = [ln for ln in md.splitlines() if ln.startswith(prefix)]
    assert rows, f"no table row for {m.ref}"
    return [c.strip() for c in rows[0].strip("|").split("|")]  # the first: Table 2-2


# ----------------------------------------------------------------------- the command
def test_a_users_law_is_reported_beside_the_seeds(built: dict) -> None:
    assert built["rc"] == 0
    md = built["md"]
    assert "## Your laws beside the seed's" in md and "ch2/beside.png" in md
    assert (built["out"] / "ch2" / "beside.png").stat().st_size > 10_000
    own = run(load(built["user"]), out=None, record=False)
    n = ch2.method_numbers(own.result, load(ch2.scenario_path(ch2.BY_KEY["rise"])).windows)
    row = [ln for ln in md.splitlines() if ln.startswith("| ch2_sync_consensus_pd |")]
    assert len(row) == 1
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    assert cells[3] == f"{n.J:.4g}"  # its J, as its own run computes it
    rise_rows = [ln for ln in md.splitlines() if ln.startswith("| proposed RISE |")]
    assert len(rise_rows) >= 2  # in Table 2-2 and beside the user's law
    assert "beside: consensus_pd.law:ConsensusPD J = " in built["stdout"]


def test_a_users_scenario_of_another_experiment_is_refused(tmp_path: Path, capsys) -> None:
    other = user_scenario(tmp_path, network={"edges": [["f1", "f2"], ["f2", "f3"], ["f3", "f4"]],
                                             "pins": {"f1": {"L": 1.0}}})  # fmt: skip
    rc = cli.main(["report", "ch2", "--out", str(tmp_path / "o"), "--with", str(other)])
    err = capsys.readouterr().err
    assert rc == 2 and ": network: differs from the Chapter 2 experiment" in err, err
    assert not (tmp_path / "o").exists()  # refused before anything ran or was written
    rc = cli.main(["report", "ships", "--with", str(other)])
    assert rc == 2 and "--with: ships does not compare" in capsys.readouterr().err


def test_report_writes_markdown_and_four_figures(built: dict) -> None:
    import matplotlib.image as mpimg

    assert built["rc"] == 0
    out = built["out"]
    assert (out / "ch2.md").is_file()
    for stem in ("fig2-2", "fig2-3", "fig2-4", "fig2-5", "topology"):
        png = out / "ch2" / f"{stem}.png"
        img = mpimg.imread(png)
        wide = 500 if stem == "topology" else 600  # the topology is square
        assert img.ndim == 3 and img.shape[0] > 400 and img.shape[1] > wide, img.shape
        assert img[..., :3].var() > 0, f"{png} is blank"
        assert f"](ch2/{stem}.png)" in built["md"]  # embedded, relative to ch2.md
    assert "wrote" in built["stdout"] and "ch2.md" in built["stdout"]


def test_markdown_has_seed_numbers_and_ours(built: dict, independent: dict) -> None:
    md = built["md"]
    for s in SEED_NUMBERS:
        assert s in md, s
    for m in ch2.METHODS:
        rep = independent[m.key]
        cells = _row(md, m)
        assert cells[1] == m.seed_max_u and cells[3] == m.seed_J, cells
        assert cells[2] == f"{rep.values['max_u_norm']:.4g}", cells
        assert cells[4] == f"{rep.values['J']:.4g}", cells  # an independent run, same numbers
        assert cells[6] == f"{rep.values['final_tracking_error']:.4g}", cells


def test_markdown_header_names_what_ran(built: dict, independent: dict) -> None:
    md = built["md"]
    assert f"mjsync {__version__}" in md and "dt 1 ms" in md
    for m in ch2.METHODS:
        gains = ch2._gains_text(ch2.gains_of(independent[m.key].loaded))
        name = ch2.scenario_path(m).name
        assert f"{name}` | `{independent[m.key].loaded.spec.controller.type}`" in md
        assert gains in md, gains
    assert "reconstruction" in md and "hand-tuned" in md


def test_tuned_scenarios_are_run_where_they_exist() -> None:
    for m in ch2.METHODS:
        tuned = scenarios_dir() / f"{m.scenario}.yaml"
        want = tuned if tuned.is_file() else scenarios_dir() / f"{m.hand}.yaml"
        assert ch2.scenario_path(m) == want
        assert (
            load(scenarios_dir() / f"{m.hand}.yaml").spec.controller.type
            == load(want).spec.controller.type
        )
    assert (scenarios_dir() / "ch2_sync_rise_tuned.yaml").is_file()


def test_hand_tuned_table_and_acceptance_ratio(built: dict, numbers: dict) -> None:
    md = built["md"]
    ratio = ch2.rise_ratio(numbers)
    assert ratio == numbers["rise"].J / min(numbers["nn"].J, numbers["smc"].J)
    line = next(ln for ln in md.splitlines() if ln.startswith("- J(proposed) / min("))
    assert f"= {ratio:.3g} " in line and "the seed: 0.152" in line, line
    assert ("**met**" in line) == (ratio <= 0.5), line
    table = md.split("What the tuning bought")[1].split("## Gain sweeps")[0]
    for m in ch2.METHODS:
        hand = run(load(scenarios_dir() / f"{m.hand}.yaml"), out=None, record=False)
        cells = _row(table, m)
        assert cells[1] == f"`{m.hand}`" and cells[2] == f"{hand.values['J']:.4g}", cells
        assert cells[4].startswith(f"`{ch2.scenario_path(m).stem}`"), cells
        assert cells[5] == f"{numbers[m.key].J:.4g}", cells


def test_rankings_in_markdown_are_computed(built: dict, numbers: dict) -> None:
    for rk in ch2.rankings(numbers):
        line = next(ln for ln in built["md"].splitlines() if ln.startswith(f"- by {rk.metric}:"))
        assert ("**agrees**" in line) == rk.agrees, line
    by_j = next(r for r in ch2.rankings(numbers) if r.metric == "J")
    assert by_j.seed == ["rise", "smc", "nn"]  # 0.0863 < 0.569 < 0.638


def test_sweep_summary_states(built: dict) -> None:
    md = built["md"]
    assert "no sweep results yet" in md  # ch2_nn: no folder
    assert "partial: 3 of 10000" in md  # ch2_smc: 3 whole records, a cut line ignored
    assert "complete: 10000 of 10000" in md
    rise = _row(md.split("## Gain sweeps")[1], ch2.BY_KEY["rise"])
    assert rise[-1] == "yes" and "#42" in rise[-2], rise
    smc = _row(md.split("## Gain sweeps")[1], ch2.BY_KEY["smc"])
    assert smc[3].startswith("66.7 % (2 of 3)") and "#2" in smc[4], smc
    assert smc[-1].startswith("no ("), smc


def test_other_sweeps_are_listed(built: dict) -> None:
    md = built["md"]
    other = md.split("Other Chapter 2 sweeps")[1].split("## Figures")[0]
    assert "ch2_probe`" in other and "partial: 1 of 4 (budget below the seed's 10000)" in other
    assert "0.03 (#0: alpha = 10" in other
    assert "ch2_empty" not in md and "ch2_smc`" not in other


def test_report_leaves_the_sweep_folders_alone(built: dict) -> None:
    assert built["sweeps_after"] == built["sweeps_before"]


def test_unknown_chapter_exit_2_one_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["report", "ch9", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ch9" in err and "known: auvs, ch2" in err, err
    assert not (tmp_path / "o").exists()
    with pytest.raises(rp.UnknownChapter):
        rp.get_chapter("ch9")
    assert "ch2" in rp.CHAPTERS


# ----------------------------------------------------------------------- the findings
def test_sliding_mode_chatters_far_more_than_rise(numbers: dict) -> None:
    # Measured on the scenarios the report runs (ch2.scenario_path; 2026-12-14: all three
    # tuned): power above 25 Hz, mean over followers, joint 1 / joint 2: sliding_mode 92.3 % /
    # 99.8 %, rise 2.18 % / 6.72 %, i.e. 42x and 15x; nn_adaptive < 0.001 %. Asserted with
    # margin: >= 5x on each joint.
    smc, rise, nn = numbers["smc"], numbers["rise"], numbers["nn"]
    for j in range(2):
        assert smc.hf_fraction[j] >= 5 * rise.hf_fraction[j], (smc.hf_fraction, rise.hf_fraction)
        assert smc.hf_fraction[j] > 0.5
        assert nn.hf_fraction[j] < rise.hf_fraction[j]
    assert min(smc.hf_rms) > 10 * max(rise.hf_rms)  # measured [86.8, 90.5] vs [3.48, 0.80] N m


@pytest.fixture(scope="module")
def hand_numbers() -> dict[str, ch2.MethodNumbers]:
    """The numbers of the hand-tuned scenarios (the sweeps' bases)."""
    out = {}
    for m in ch2.METHODS:
        r = run(load(scenarios_dir() / f"{m.hand}.yaml"), out=None, record=False)
        out[m.key] = ch2.method_numbers(r.result, r.loaded.windows)
    return out


def test_hand_tuned_nn_keeps_a_larger_residual_than_rise(hand_numbers: dict) -> None:
    # Measured (hand-tuned gains): final_tracking_error nn 0.0671 vs rise 0.0359 rad; RMS over
    # [9, 10] s 0.022 vs 0.0085 rad (the seed's Fig. 2-2a: [1] converges to a bounded
    # residual). With the tuned gains this no longer holds (next test).
    nn, rise = hand_numbers["nn"], hand_numbers["rise"]
    assert nn.final_tracking_error > rise.final_tracking_error
    assert nn.residual_rms > rise.residual_rms


def test_residual_claim_is_the_numbers_verdict(built: dict, numbers: dict) -> None:
    """The report checks the seed's Fig. 2-2a claim against the scenarios it runs and says
    agrees or disagrees as the numbers do (tuned, 2026-12-14: RMS over [9, 10] s NN 0.0015,
    sliding mode 0.0008, RISE 0.0022 rad: it disagrees)."""
    claim = next(c for c in ch2.seed_claims(numbers) if c.figure == "2-2a")
    worst = max(numbers, key=lambda k: numbers[k].residual_rms)
    assert claim.agrees == (worst == "nn")
    line = next(ln for ln in built["md"].splitlines() if ln.startswith("- Fig. 2-2a, seed:"))
    assert ("**disagrees**" in line) == (worst != "nn"), line


def test_table_rows_match_metrics(numbers: dict, independent: dict) -> None:
    rows = ch2.table_rows(numbers)
    assert [r[0] for r in rows] == [f"{m.ref} {m.label}" for m in ch2.METHODS]
    for row, m in zip(rows, ch2.METHODS, strict=True):
        assert row[4] == f"{independent[m.key].values['J']:.4g}"


# ----------------------------------------------------------------------- the measures
DT = 1e-3
T = np.arange(0, 8, DT)


def test_square_wave_chatters_sine_does_not() -> None:
    switching = 40 * (-1.0) ** np.arange(len(T))  # sign flips every control step
    square50 = 40 * np.sign(np.sin(2 * np.pi * 50 * T + 0.1))
    sine = 40 * np.sin(2 * np.pi * 2 * T)
    x = np.stack([switching, square50, sine, np.full_like(T, 3.0)], axis=1)
    frac = an.hf_power_fraction(T, x, cutoff_hz=25)
    assert frac[0] > 0.99 and frac[1] > 0.9, frac
    assert frac[2] < 1e-6, frac  # the Hann taper keeps the window's ends from leaking
    assert frac[3] == 0.0
    rms = an.hf_rms(T, x, cutoff_hz=25)
    assert rms[0] == pytest.approx(40, rel=0.02) and rms[2] < 0.05
    sc = an.increment_sign_changes_per_s(T, x)
    assert sc[0] == pytest.approx(1 / DT, rel=0.01) and sc[2] == pytest.approx(4, abs=0.5)


def test_measures_take_a_window_and_per_channel_shape() -> None:
    u = np.zeros((len(T), 4, 2))
    u[:, 1, 0] = (-1.0) ** np.arange(len(T))
    late = T >= 4
    u[late, 2, 1] = (-1.0) ** np.arange(late.sum())
    assert an.hf_power_fraction(T, u).shape == (4, 2)
    early = an.hf_power_fraction(T, u, window=(0, 3.5))
    assert early[1, 0] > 0.99 and early[2, 1] == 0.0


def test_settling_time_residual_and_rankings() -> None:
    e = np.zeros((len(T), 2, 2))
    e[:, 0, 0] = np.exp(-T)  # below 0.1 from t = ln 10
    assert an.settling_time(T, e, 0.1) == pytest.approx(math.log(10), abs=2 * DT)
    e[-1, 1, 1] = 1.0
    assert math.isnan(an.settling_time(T, e, 0.1))
    flat = np.full((len(T), 3, 2), 0.3)  # ||e_i|| = 0.3 sqrt 2 everywhere
    assert an.rms_error_norm(T, flat, (5, 8)) == pytest.approx(0.3 * math.sqrt(2))
    assert an.ranking({"a": 3.0, "b": 1.0, "c": math.nan}) == ["b", "a", "c"]
    assert an.discordant_pairs(["a", "b", "c"], ["a", "b", "c"]) == []
    assert an.discordant_pairs(["a", "b", "c"], ["c", "a", "b"]) == [("a", "c"), ("b", "c")]


def test_sweep_status_reading(tmp_path: Path) -> None:
    sweeps = make_sweeps(tmp_path)
    assert describe(read_sweep_status(sweeps / "ch2_nn")) == "no sweep results yet"
    smc = read_sweep_status(sweeps / "ch2_smc")
    assert describe(smc) == "partial: 3 of 10000" and smc.best is not None
    assert smc.best["id"] == 2 and smc.feasible_fraction == pytest.approx(2 / 3)
    rise = read_sweep_status(sweeps / "ch2_rise")
    assert rise.state == "complete" and gains_match(RISE_GAINS, rise.best["gains"])[0]
    assert gains_match({"k": 50.0}, {"k": 50.1, "chi": 1.0}) == (False, ["k", "chi"])


def test_markdown_tables_are_well_formed(built: dict) -> None:
    import re

    blocks: list[list[str]] = [[]]
    for ln in built["md"].splitlines():
        if ln.startswith("|"):
            blocks[-1].append(ln)
        elif blocks[-1]:
            blocks.append([])
    tables = [b for b in blocks if b]
    assert len(tables) >= 4  # what ran, Table 2-2, sweeps, reading the figures
    for b in tables:
        widths = {len(re.split(r"(?<!\\)\|", ln)) for ln in b}  # "\|" is a | inside a cell
        assert len(widths) == 1, b


def test_figure_panels_share_a_scale_draw_bounds_and_a_log_view(tmp_path) -> None:
    """panel_figure: linear panels on one y range (sharey), bound lines, |y| on a log axis,
    the time axis to t_end, one line style per follower."""
    from matplotlib.figure import Figure

    from mjsync.report import plots

    t = np.linspace(0.0, 9.99, 1000)
    small, large = np.sin(t)[:, None] * [1.0, 0.5], 30 * np.sin(t)[:, None] * [1.0, 0.5]
    panels = [
        plots.Panel("a", t, small, ["f1", "f2"], hlines=(2.0, -2.0)),
        plots.Panel("b", t, large, ["f1", "f2"]),
        plots.Panel("c", t, 1e-3 * small, ["f1", "f2"], log=True),
    ]
    seen: list[Figure] = []
    orig = Figure.savefig

    def keep(self: Figure, *a: object, **k: object) -> None:
        seen.append(self)
        orig(self, *a, **k)

    Figure.savefig = keep  # type: ignore[method-assign]
    try:
        plots.panel_figure(tmp_path / "p.png", panels, suptitle="s", ylabel="y", sharey=True,
                           t_end=10.0)  # fmt: skip
    finally:
        Figure.savefig = orig  # type: ignore[method-assign]
    a, b, c = seen[0].axes
    assert a.get_ylim() == b.get_ylim() and a.get_ylim()[1] >= 30
    assert c.get_yscale() == "log" and a.get_yscale() == "linear"
    assert a.get_xlim()[1] == 10.0
    assert [ln.get_linestyle() for ln in a.lines[:2]] == ["-", "--"]
    assert sorted(ln.get_ydata()[0] for ln in a.lines[2:]) == [-2.0, 2.0]  # the bound lines
