"""Chapter 2, Sec. 2.4 of the seed: Table 2-2 and Figs. 2-2 to 2-5, ours beside the seed's.

The seed compares three decentralized laws on four two-link arms (Table 2-1): [1] the
NN-adaptive law (`nn_adaptive`, scenarios/ch2_sync_nn.yaml), [2, Sec. IV] sliding mode
(`sliding_mode`, ch2_sync_smc.yaml) and the proposed RISE law (`rise`, ch2_sync_rise.yaml).
`build` runs the three packaged scenarios, computes the numbers (`method_numbers`,
`table_rows`, `rankings`, `seed_claims`: plain functions of the runs) and writes `OUT/ch2.md`
and `OUT/ch2/fig2-{2,3,4,5}.png` with the assumed topology `OUT/ch2/topology.png`
(`render_markdown`, `write_figures`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mjsync import __version__
from mjsync import metrics as met
from mjsync.job import RunReport
from mjsync.paths import scenarios_dir
from mjsync.report import Built, Claim, beside, effort, run_scenario, value_claim
from mjsync.report import analysis as an
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.sweeps import SweepStatus, describe, gains_match, read_sweep_status
from mjsync.report.text import columns, fmt, md_table, pct, revision, shown, this_commit
from mjsync.runner import Result
from mjsync.scenario import Loaded, load

CUTOFF_HZ = 25.0  # chattering: power above this frequency
SETTLE_TOL = 0.1  # rad: settling time of max_i ||q_L - q_i||
EFFORT_BOUND = (500.0, 150.0)  # N m, the seed's |u| <= [500, 150] on [0.2, 10] s
NEAR_BOUND = 0.9  # an effort "near the bound" uses at least this share of it
EFFORT_ZOOM = (6.0, 6.05)  # s: the effort figures' inset (50 control steps)


@dataclass(frozen=True)
class Method:
    key: str
    ref: str  # how the seed cites it
    label: str
    panel: str  # its panel in Figs. 2-2 .. 2-5
    scenario: str  # packaged scenario with the gains of the method's sweep (Table 2-2)
    hand: str  # packaged scenario with hand-tuned gains (the sweep's base)
    sweep: str  # gain sweep name (its folder under the sweeps directory)
    seed_max_u: str  # Table 2-2, as printed (N m)
    seed_J: str


METHODS: tuple[Method, ...] = (
    Method("nn", "[1]", "NN-adaptive", "(a)", scenario="ch2_sync_nn_tuned",
           hand="ch2_sync_nn", sweep="ch2_nn", seed_max_u="352", seed_J="0.638"),
    Method("smc", "[2, Sec. IV]", "sliding mode", "(b)", scenario="ch2_sync_smc_tuned",
           hand="ch2_sync_smc", sweep="ch2_smc", seed_max_u="500", seed_J="0.569"),
    Method("rise", "proposed", "RISE", "(c)", scenario="ch2_sync_rise_tuned",
           hand="ch2_sync_rise", sweep="ch2_rise", seed_max_u="73.4", seed_J="0.0863"),
)  # fmt: skip
BY_KEY = {m.key: m for m in METHODS}


# ------------------------------------------------------------------------- the runs
@dataclass
class MethodRun:
    method: Method
    loaded: Loaded
    report: RunReport

    @property
    def result(self) -> Result:
        return self.report.result


def scenario_path(method: Method, scenarios: Path | None = None) -> Path:
    """The scenario Table 2-2 runs for `method`: its tuned scenario (the gains of its sweep),
    or, while there is none yet, its hand-tuned one."""
    folder = scenarios or scenarios_dir()
    tuned = folder / f"{method.scenario}.yaml"
    return tuned if tuned.is_file() else folder / f"{method.hand}.yaml"


def run_method(method: Method, path: Path | None = None) -> MethodRun:
    """Load the method's scenario (`scenario_path` unless given) and run it (no files, no
    recording)."""
    loaded = load(path or scenario_path(method))
    return MethodRun(method, loaded, run_scenario(loaded))


def is_tuned(r: MethodRun) -> bool:
    return r.loaded.file.stem == r.method.scenario


# ------------------------------------------------------------------------- the numbers
@dataclass(frozen=True)
class MethodNumbers:
    """Everything the report says about one method's run. Per-joint lists are over the joints;
    chattering measures are means over the followers (with their range)."""

    J: float
    max_u_norm: float
    max_abs_u: list[float]
    final_tracking_error: float
    residual_rms: float  # RMS of ||q_L - q_i|| over the residual window and the followers
    residual_window: tuple[float, float]
    settling_time: float  # s: max_i ||q_L - q_i|| <= SETTLE_TOL from then on
    initial_error: float  # rad: max_i ||q_L - q_i|| at the first sample
    hf_fraction: list[float]  # per joint, mean over followers
    hf_fraction_range: list[tuple[float, float]]  # per joint, (min, max) over followers
    hf_rms: list[float]  # N m, per joint, mean over followers
    sign_changes_per_s: list[float]  # per joint, mean over followers
    chatter_window: tuple[float, float]
    peak_u_before: list[float]  # N m, per joint: max |u| before the effort window
    bound_use: list[float]  # max_abs_u / EFFORT_BOUND per joint
    diverged: str | None


def method_numbers(result: Result, windows: Mapping[str, tuple[float, float]]) -> MethodNumbers:
    """The numbers of one run. Chattering is measured on the control-step samples of u over
    the J window (the steady state, [2, T]); the residual error over the final-error window."""
    values = met.compute(result, windows)
    m = result.u.shape[2]
    cw = windows["J"]
    rw = windows["final_tracking_error"]
    mask = met.window_mask(result.t, cw)
    if mask.sum() >= 16:
        frac = an.hf_power_fraction(result.t, result.u, CUTOFF_HZ, cw)  # (n_agents, m)
        rms = an.hf_rms(result.t, result.u, CUTOFF_HZ, cw)
        sc = an.increment_sign_changes_per_s(result.t, result.u, cw)
    else:  # diverged before the window
        frac = rms = sc = np.full((result.u.shape[1], m), math.nan)
    before = result.t < windows["max_abs_u"][0] - 1e-9
    peak = np.abs(result.u[before]).max(axis=(0, 1)) if before.any() else np.zeros(m)
    max_abs_u = [float(x) for x in values["max_abs_u"]]  # type: ignore[union-attr]
    return MethodNumbers(
        J=float(values["J"]),  # type: ignore[arg-type]
        max_u_norm=float(values["max_u_norm"]),  # type: ignore[arg-type]
        max_abs_u=max_abs_u,
        final_tracking_error=float(values["final_tracking_error"]),  # type: ignore[arg-type]
        residual_rms=an.rms_error_norm(result.t, result.error, rw),
        residual_window=rw,
        settling_time=an.settling_time(result.t, result.error, SETTLE_TOL),
        initial_error=float(an.error_norm(result.error[:1]).max()) if len(result.t) else math.nan,
        hf_fraction=[float(x) for x in frac.mean(axis=0)],
        hf_fraction_range=[(float(frac[:, j].min()), float(frac[:, j].max())) for j in range(m)],
        hf_rms=[float(x) for x in rms.mean(axis=0)],
        sign_changes_per_s=[float(x) for x in sc.mean(axis=0)],
        chatter_window=cw,
        peak_u_before=[float(x) for x in peak],
        bound_use=[u / b for u, b in zip(max_abs_u, EFFORT_BOUND, strict=False)],
        diverged=None if result.divergence is None else str(result.divergence),
    )


def table_rows(numbers: Mapping[str, MethodNumbers]) -> list[list[str]]:
    """Table 2-2 with ours beside the seed's, one row of cells per method (METHODS order):
    method, seed max||u||, ours max||u||, seed J, ours J, ours max|u| per joint, ours final
    ||q_L - q_i||."""
    rows = []
    for m in METHODS:
        n = numbers[m.key]
        rows.append(
            [
                f"{m.ref} {m.label}",
                m.seed_max_u,
                fmt(n.max_u_norm),
                m.seed_J,
                fmt(n.J),
                fmt(n.max_abs_u),
                fmt(n.final_tracking_error),
            ]
        )
    return rows


TABLE_HEADER = [
    "method",
    "seed max‖u‖ (N m)",
    "ours max‖u‖ (N m)",
    "seed J",
    "ours J",
    "ours max\\|u\\| per joint (N m)",  # "\\|": a | inside a markdown table cell
    "ours final ‖q_L − q_i‖ (rad)",
]


@dataclass(frozen=True)
class Ranking:
    metric: str
    seed: list[str]  # method keys, best (least) first
    ours: list[str]
    discordant: list[tuple[str, str]]  # pairs (x, y): the seed has x < y, ours y < x

    @property
    def agrees(self) -> bool:
        return not self.discordant


def rankings(numbers: Mapping[str, MethodNumbers]) -> list[Ranking]:
    """The methods ranked by J and by max||u|| (least first), the seed's and ours, and the
    pairs on which they disagree."""
    out = []
    for metric, seed_val, ours_val in (
        ("J", lambda m: float(m.seed_J), lambda n: n.J),
        ("max_u_norm", lambda m: float(m.seed_max_u), lambda n: n.max_u_norm),
    ):
        seed = an.ranking({m.key: seed_val(m) for m in METHODS})
        ours = an.ranking({m.key: ours_val(numbers[m.key]) for m in METHODS})
        out.append(Ranking(metric, seed, ours, an.discordant_pairs(seed, ours)))
    return out


@dataclass(frozen=True)
class Reading:
    figure: str
    seed: str  # what the seed's text says
    ours: str  # what our numbers say
    agrees: bool  # every claim gets a verdict


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 else math.inf


def seed_claims(numbers: Mapping[str, MethodNumbers]) -> list[Reading]:
    """The seed's qualitative statements on Figs. 2-2 .. 2-5 (Sec. 2.4 text), each checked
    against our numbers."""
    nn, smc, rise = numbers["nn"], numbers["smc"], numbers["rise"]
    out = []
    ratios = [_ratio(a, b) for a, b in zip(smc.hf_fraction, rise.hf_fraction, strict=True)]
    out.append(
        Reading(
            "2-4, 2-5",
            "[2, Sec. IV] switches at high frequency; the proposed effort is continuous with "
            "lower frequency content",
            "effort power above {:g} Hz per joint: [2, Sec. IV] {} vs proposed {}, {} times "
            "as much".format(
                CUTOFF_HZ,
                pct(smc.hf_fraction),
                pct(rise.hf_fraction),
                " and ".join(f"{r:.3g}" for r in ratios),
            ),
            all(r > 1 for r in ratios),
        )
    )
    out.append(
        Reading(
            "2-2, 2-3",
            "[2, Sec. IV] synchronizes more slowly than the proposed controller",
            f"max_i ‖q_L − q_i‖ ≤ {SETTLE_TOL:g} rad from t = {fmt(smc.settling_time, 3)} s "
            f"([2, Sec. IV]) vs {fmt(rise.settling_time, 3)} s (proposed)",
            smc.settling_time > rise.settling_time,
        )
    )
    residuals = {k: n.residual_rms for k, n in numbers.items()}
    worst = an.ranking(residuals)[-1]
    w0, w1 = nn.residual_window
    out.append(
        Reading(
            "2-2a",
            "[1] keeps a residual error (bounded, not asymptotic, convergence)",
            f"RMS ‖q_L − q_i‖ over [{w0:g}, {w1:g}] s: "
            + ", ".join(f"{BY_KEY[k].ref} {fmt(residuals[k], 3)}" for k in residuals)
            + f" rad; largest: {BY_KEY[worst].ref}",
            worst == "nn",
        )
    )
    use = max(smc.bound_use)
    out.append(
        Reading(
            "2-4",
            "[2, Sec. IV]'s effort is near the bound |u| ≤ [500, 150] N m",
            f"[2, Sec. IV] max|u| = {fmt(smc.max_abs_u)} N m, {100 * use:.0f} % of the bound "
            f"at most (the seed's 500 N m is at the bound; near: >= {100 * NEAR_BOUND:.0f} %)",
            use >= NEAR_BOUND,
        )
    )
    return out


def index_claims(numbers: Mapping[str, MethodNumbers]) -> list[Claim]:
    """Table 2-2's numbers, its rankings and ratio, and the seed's readings of Figs. 2-2 to
    2-5, each beside ours (reports/index.md)."""
    why = "gains: each method's best of its 10,000-sample sweep (the seed's protocol)"
    out = []
    for m in METHODS:
        n = numbers[m.key]
        out.append(value_claim("Table 2-2", f"{m.ref} {m.label}: J (2-37)", float(m.seed_J),
                               n.J, note=why))  # fmt: skip
        out.append(value_claim("Table 2-2", f"{m.ref} {m.label}: max‖u‖", float(m.seed_max_u),
                               n.max_u_norm, "N m"))  # fmt: skip
    for rk in rankings(numbers):
        name = "J" if rk.metric == "J" else "max‖u‖"
        out.append(Claim("Table 2-2", f"the methods ranked by {name} (least first)",
                         " < ".join(BY_KEY[k].ref for k in rk.seed),
                         " < ".join(BY_KEY[k].ref for k in rk.ours), rk.agrees))  # fmt: skip
    seed_ratio = float(BY_KEY["rise"].seed_J) / min(float(BY_KEY[k].seed_J) for k in ("nn", "smc"))
    out.append(value_claim("Table 2-2", "J(proposed) / min(J([1]), J([2, Sec. IV]))",
                           seed_ratio, rise_ratio(numbers), digits=3))  # fmt: skip
    out += [Claim(f"Fig. {c.figure}", c.seed, "stated (Sec. 2.4)", c.ours, c.agrees)
            for c in seed_claims(numbers)]  # fmt: skip
    return out


# ------------------------------------------------------------------------- provenance
def gains_of(loaded: Loaded) -> dict[str, Any] | dict[str, dict[str, Any]]:
    """The effective gains (defaults included): one mapping when every follower has the same,
    else one per follower."""
    per = {i: g.model_dump() for i, g in loaded.gains.items()}
    first = next(iter(per.values()))
    return first if all(v == first for v in per.values()) else per


def _gains_text(g: Mapping[str, Any]) -> str:
    if g and all(isinstance(v, Mapping) for v in g.values()):
        return "; ".join(f"{i}: {_gains_text(v)}" for i, v in g.items())
    return ", ".join(f"{k} = {fmt(v, 6)}" for k, v in g.items())


# ------------------------------------------------------------------------- figures
FIGURES = (  # (file stem, caption of the seed, signal, joint)
    ("fig2-2", "Joint 1 leader-tracking error", "error", 0),
    ("fig2-3", "Joint 2 leader-tracking error", "error", 1),
    ("fig2-4", "Joint 1 control effort", "effort", 0),
    ("fig2-5", "Joint 2 control effort", "effort", 1),
)


def write_figures(runs: Sequence[MethodRun], folder: Path) -> list[Path]:
    """Figs. 2-2 .. 2-5 as PNGs in `folder`: panels (a) [1], (b) [2, Sec. IV], (c) proposed
    on one y scale, one line (colour and style) per follower, the time axis to the run's end.
    Effort panels take their y-limits from t >= 0.2 s (the seed's effort window; the start-up
    peak is clipped and its value noted in the title) and draw the effort bound; the error
    figures add |e| of every method on a log scale (the residuals)."""
    files = []
    for stem, caption, signal, j in FIGURES:
        panels = []
        bounds = runs[0].loaded.effort_bound() if signal == "effort" else None
        bound = None if bounds is None else float(bounds[j])
        for r in runs:
            res, m = r.result, r.method
            y = res.error[:, :, j] if signal == "error" else res.u[:, :, j]
            panels.append(
                Panel(
                    title=f"{m.panel} {m.ref}: {m.label} ({r.loaded.spec.controller.type})",
                    t=res.t,
                    y=y,
                    labels=res.agents,
                    clip_before=r.loaded.windows["max_abs_u"][0] if signal == "effort" else None,
                    zoom=EFFORT_ZOOM if signal == "effort" else None,
                    hlines=() if bound is None else (bound, -bound),
                )
            )
        n = j + 1
        sym = f"$q_{{L,{n}}} - q_{{i,{n}}}$" if signal == "error" else f"$u_{{i,{n}}}$"
        unit = "rad" if signal == "error" else "N m"
        if signal == "error":
            worst = np.stack([np.abs(r.result.error[:, :, j]).max(axis=1) for r in runs], axis=1)
            panels.append(Panel(
                title="(d) every method: the largest |error| over the followers, log scale",
                t=runs[0].result.t, y=worst, labels=[r.method.ref for r in runs], log=True,
                ylabel=f"max_i |{sym}| ({unit})",
            ))  # fmt: skip
        title = (
            f"Figure {stem[3:]}. {caption} using (a) [1], (b) [2, Section IV], and (c) the "
            f"proposed controller\n(mjsync reproduction: {sym} of followers "
            f"{', '.join(runs[0].result.agents)}"
            + ("; dashed grey: the effort bound" if bound is not None else "")
            + ")"
        )
        effort_start = runs[0].loaded.windows["max_abs_u"][0] if signal == "effort" else None
        files.append(
            panel_figure(
                folder / f"{stem}.png",
                panels,
                suptitle=title,
                ylabel=f"{sym} ({unit})",
                unit=unit,
                mark_t=effort_start,
                sharey=True,
                t_end=runs[0].loaded.spec.time.duration,
            )
        )
    files.append(topology_figure(runs[0].loaded, folder / "topology.png"))
    return files


def topology_figure(loaded: Loaded, path: Path) -> Path:
    """The assumed Fig. 2-1, drawn from the scenario's graph: followers on a circle, each
    leader outside it beside the first follower it pins, follower edges (arrows where one-way)
    with their weights, pins dashed."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    g = loaded.graph
    n = g.n
    ang = np.pi / 2 - 2 * np.pi * np.arange(n) / max(n, 1)
    pos = {name: np.array([np.cos(a), np.sin(a)]) for name, a in zip(g.followers, ang, strict=True)}
    for k, leader in enumerate(g.leaders):
        pinned = [int(i) for lk, i in zip(g.pin_leaders, g.pin_receivers, strict=True) if lk == k]
        pos[leader] = 1.6 * pos[g.followers[pinned[0]]] if pinned else np.array([1.6, 1.6 - k])
    fig = Figure(figsize=(5.2, 5.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    pairs = {
        (int(j), int(i)): float(a) for j, i, a in zip(g.senders, g.receivers, g.a, strict=True)
    }
    for (j, i), a in pairs.items():
        if (i, j) in pairs and i < j:
            continue  # undirected: one line for both directions
        p, q = pos[g.followers[j]], pos[g.followers[i]]
        both = (i, j) in pairs
        ax.annotate("", q, p, arrowprops={"arrowstyle": "-" if both else "-|>", "color": "0.3",
                                            "lw": 1.2, "shrinkA": 14, "shrinkB": 14})  # fmt: skip
        ax.text(*(0.5 * (p + q)), f"{a:g}", fontsize=8, color="0.25", ha="center",
                va="center", bbox={"fc": "white", "ec": "none", "pad": 0.5})  # fmt: skip
    for lk, i, b in zip(g.pin_leaders, g.pin_receivers, g.b, strict=True):
        p, q = pos[g.leaders[int(lk)]], pos[g.followers[int(i)]]
        ax.annotate("", q, p, arrowprops={"arrowstyle": "-|>", "color": "#c89600", "lw": 1.4,
                                            "shrinkA": 14, "shrinkB": 14, "ls": "--"})  # fmt: skip
        ax.text(*(0.5 * (p + q) + [0.06, 0.0]), f"b = {b:g}", fontsize=8, color="#a07800")
    for name, xy in pos.items():
        leader = name in g.leaders
        ax.scatter(*xy, s=700, color="#ffd24d" if leader else "white", edgecolors="0.2", zorder=3)
        ax.text(*xy, name, ha="center", va="center", fontsize=10, zorder=4)
    ax.set_xlim(-1.9, 1.9)
    ax.set_ylim(-1.9, 1.9)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title("Assumed Fig. 2-1: the Chapter 2 graph (weights a_ij, pin b_i)", fontsize=9,
                 loc="left")  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


# ------------------------------------------------------------------------- markdown
def _order(keys: Sequence[str], values: Mapping[str, str]) -> str:
    return " < ".join(f"{BY_KEY[k].ref} ({values[k]})" for k in keys)


def _feasible_text(s: SweepStatus) -> str:
    """ "71.0 % (7100 of 10000)", or n/a for a sweep with no results."""
    if s.state == "none" or s.feasible_fraction is None:
        return "n/a"
    return f"{100 * s.feasible_fraction:.1f} % ({s.counts.get('ok', 0)} of {s.samples})"


def _best_text(s: SweepStatus) -> str:
    """The best feasible sample as "J (#id: gains)", or n/a."""
    if s.best is None:
        return "n/a"
    return f"{fmt(s.best['cost'])} (#{s.best['id']}: {_gains_text(s.best['gains'])})"


def sweep_rows(runs: Sequence[MethodRun], statuses: Mapping[str, SweepStatus]) -> list[list[str]]:
    """The sweep summary, one row per method: sweep folder, state, feasible fraction, best J
    and its gains, whether the scenario's gains are the best's."""
    rows = []
    for r in runs:
        m, s = r.method, statuses[r.method.key]
        same = "n/a (no sweep results yet)" if s.state == "none" else "n/a (no feasible sample)"
        if s.best is not None:
            g = s.best["gains"]
            tuned = gains_of(r.loaded)
            flat = tuned if not any(isinstance(v, Mapping) for v in tuned.values()) else {}
            ok, differ = gains_match(flat, g)
            same = "yes" if ok else "no (" + ", ".join(differ) + " differ)"
            if s.state == "partial":
                same += ", best so far"
        state = describe(s) + (f"; {s.note}" if s.note else "")
        rows.append(
            [
                f"{m.ref} {m.label}",
                f"`{shown(s.folder)}`",
                state,
                _feasible_text(s),
                _best_text(s),
                same,
            ]
        )
    return rows


OTHER_HEADER = ["sweep folder", "samples run / budget", "feasible", "best J (sample: gains)"]


def other_rows(others: Sequence[SweepStatus]) -> list[list[str]]:
    return [[f"`{shown(s.folder)}`", describe(s), _feasible_text(s), _best_text(s)] for s in others]


def other_sweeps(sweeps: Path) -> list[SweepStatus]:
    """The ch2_* sweep folders under `sweeps` that belong to no method (read only)."""
    mine = {m.sweep for m in METHODS}
    if not sweeps.is_dir():
        return []
    found = [read_sweep_status(f) for f in sorted(sweeps.glob("ch2_*")) if f.is_dir()]
    return [s for s in found if s.folder.name not in mine and s.state != "none"]


SWEEP_HEADER = [
    "method",
    "sweep folder",
    "samples run / budget",
    "feasible",
    "best J (sample: gains)",
    "scenario gains = best?",
]


RISE_RATIO_TARGET = 0.5  # J(RISE) <= 0.5 min(J(NN), J(SMC)): the seed's margin, loosely


def rise_ratio(numbers: Mapping[str, MethodNumbers]) -> float:
    """J(proposed) / min(J([1]), J([2, Sec. IV]))."""
    return _ratio(numbers["rise"].J, min(numbers["nn"].J, numbers["smc"].J))


HAND_HEADER = [
    "method",
    "hand-tuned scenario",
    "J",
    "max‖u‖ (N m)",
    "Table 2-2 scenario",
    "J",
    "max‖u‖ (N m)",
]


def hand_rows(
    runs: Sequence[MethodRun],
    numbers: Mapping[str, MethodNumbers],
    hand: Mapping[str, MethodNumbers],
) -> list[list[str]]:
    rows = []
    for r in runs:
        m, n, h = r.method, numbers[r.method.key], hand[r.method.key]
        rows.append(
            [
                f"{m.ref} {m.label}",
                f"`{m.hand}`",
                fmt(h.J),
                fmt(h.max_u_norm),
                f"`{r.loaded.file.stem}`" + ("" if is_tuned(r) else " (the same: no tuned one)"),
                fmt(n.J),
                fmt(n.max_u_norm),
            ]
        )
    return rows


def render_markdown(
    runs: Sequence[MethodRun],
    numbers: Mapping[str, MethodNumbers],
    hand: Mapping[str, MethodNumbers],
    statuses: Mapping[str, SweepStatus],
    figures: Sequence[str],
    commit: tuple[str | None, bool],
    others: Sequence[SweepStatus] = (),
) -> str:
    """The text of ch2.md (figures given as paths relative to it)."""
    L = runs[0].loaded
    ts = L.spec.time
    rev = revision(commit)
    lines = [
        "# Chapter 2, Sec. 2.4: decentralized RISE vs. [1] and [2, Sec. IV]",
        "",
        "Written by `mjsync report ch2`: the seed's (Klotz 2015) Table 2-2 and Figs. 2-2 to 2-5 "
        "beside this benchmark's runs of the same experiment.",
        "",
        f"- mjsync {__version__}, commit {rev}",
        f"- {len(L.followers)} x {L.plant.kind} ({', '.join(L.followers)}), "
        f"{ts.duration:g} s, dt {ts.dt * 1e3:g} ms, control every {ts.control_every} "
        f"step(s), integrator {ts.integrator}, seed {L.spec.seed}",
        "- windows: " + ", ".join(f"{k} [{w[0]:g}, {w[1]:g}] s" for k, w in L.windows.items()),
        "",
        "| panel | method | scenario | controller | gains |",
        "|---|---|---|---|---|",
    ]
    for r in runs:
        m = r.method
        lines.append(
            f"| {m.panel} | {m.ref} {m.label} | `{shown(r.loaded.file)}` | "
            f"`{r.loaded.spec.controller.type}` | {_gains_text(gains_of(r.loaded))} |"
        )
    diverged = [(r.method, numbers[r.method.key].diverged) for r in runs]
    lines += [""] + [f"**{m.ref} {m.label} diverged:** {d}" for m, d in diverged if d is not None]
    lines += [
        "",
        "## Table 2-2: controller performance comparison",
        "",
        "max‖u‖ is max over t in the effort window of max_i ‖u_i‖ (Table 2-2); J is (2-37); "
        "max|u| is entry-wise over t and followers (the bound |u| ≤ [500, 150] N m); the "
        "final error is max_i ‖q_L − q_i‖ over the last second.",
        "",
    ]
    lines += md_table(TABLE_HEADER, table_rows(numbers))
    lines += ["", "Rankings (least first):", ""]
    for rk in rankings(numbers):
        if rk.metric == "J":
            seed_v = {m.key: m.seed_J for m in METHODS}
            ours_v = {k: fmt(numbers[k].J) for k in BY_KEY}
        else:
            seed_v = {m.key: m.seed_max_u for m in METHODS}
            ours_v = {k: fmt(numbers[k].max_u_norm) for k in BY_KEY}
        verdict = (
            "**agrees**"
            if rk.agrees
            else "**disagrees** (ordered the other way: "
            + "; ".join(f"{BY_KEY[x].ref} vs {BY_KEY[y].ref}" for x, y in rk.discordant)
            + ")"
        )
        lines.append(
            f"- by {rk.metric}: seed {_order(rk.seed, seed_v)}; ours {_order(rk.ours, ours_v)}"
            f": {verdict}"
        )
    ratio = rise_ratio(numbers)
    seed_ratio = float(BY_KEY["rise"].seed_J) / min(float(BY_KEY[k].seed_J) for k in ("nn", "smc"))
    lines += [
        f"- J(proposed) / min(J([1]), J([2, Sec. IV])) = {fmt(ratio, 3)} (the seed: "
        f"{fmt(seed_ratio, 3)}; mjsync's acceptance asks ≤ {RISE_RATIO_TARGET:g}): "
        + ("**met**" if ratio <= RISE_RATIO_TARGET else "**not met**"),
    ]
    hand_tuned = [r.method for r in runs if not is_tuned(r)]
    provenance = (
        "every method runs with the gains of its sweep's best feasible sample"
        if not hand_tuned
        else "the gains of "
        + ", ".join(f"{m.ref}" for m in hand_tuned)
        + " are still hand-tuned (no tuned scenario yet), the others' are their sweep's best"
    )
    lines += [
        "",
        "The comparison laws are reconstructions of [1] and [2, Sec. IV] (see the docstrings "
        "of `mjsync/controllers/nn_adaptive.py` and `sliding_mode.py`), the network topology "
        f"of Fig. 2-1 is assumed, and {provenance} (README, reproduction notes): a "
        "disagreement is a finding to explain, not forced away.",
        "",
        "What the tuning bought: the hand-tuned scenarios (the sweeps' bases) beside the "
        "scenarios Table 2-2 runs.",
        "",
    ]
    lines += md_table(HAND_HEADER, hand_rows(runs, numbers, hand))
    lines += [
        "",
        "## Gain sweeps (the seed's 10,000-sample protocol)",
        "",
    ]
    lines += md_table(SWEEP_HEADER, sweep_rows(runs, statuses))
    if others:
        lines += [
            "",
            "Other Chapter 2 sweeps in the same folder (probes, superseded runs; their sweep "
            "files and folders say what they are):",
            "",
        ]
        lines += md_table(OTHER_HEADER, other_rows(others))
    lines += ["", "## Figures", ""]
    for (stem, caption, _, _), rel in zip(FIGURES, figures[: len(FIGURES)], strict=True):
        lines += [
            f"**Figure {stem[3:]}.** {caption} using (a) [1], (b) [2, Section IV], and (c) the "
            "proposed controller.",
            "",
            f"![Figure {stem[3:]}: {caption}]({rel})",
            "",
        ]
    for rel in figures[len(FIGURES) :]:  # the assumed topology
        lines += [
            "**The network (Fig. 2-1 is not in the text; assumed, README).** Drawn from the "
            "scenario's graph: follower edges with their weights a_ij, the pin with b_i.",
            "",
            f"![The assumed Fig. 2-1]({rel})",
            "",
        ]
    lines += ["## Reading the figures", "", *reading_paragraphs(numbers)]
    return "\n".join(lines).rstrip() + "\n"


READING_HEADER = [
    "method",
    "power > {cut} Hz, joint 1 (followers' range)",
    "joint 2",
    "its RMS per joint (N m)",
    "Δu sign changes per joint (1/s)",
    "settles ≤ {tol} rad at (s)",
    "residual RMS ‖q_L − q_i‖ (rad)",
    "final ‖q_L − q_i‖ (rad)",
]


def reading_rows(numbers: Mapping[str, MethodNumbers]) -> list[list[str]]:
    """The figures' numbers, one row per method: chattering (power fraction above CUTOFF_HZ
    per joint with its range over the followers, its RMS size, the increment's sign changes
    per second), settling time, residual RMS and final error."""
    rows = []
    for m in METHODS:
        n = numbers[m.key]
        frac = [
            f"{pct(f)} ({pct(lo)} to {pct(hi)})"
            for f, (lo, hi) in zip(n.hf_fraction, n.hf_fraction_range, strict=True)
        ]
        rows.append(
            [
                f"{m.ref} {m.label}",
                *frac,
                fmt(n.hf_rms, 3),
                fmt(n.sign_changes_per_s, 4),
                fmt(n.settling_time, 3),
                fmt(n.residual_rms, 3),
                fmt(n.final_tracking_error, 3),
            ]
        )
    return rows


def reading_paragraphs(numbers: Mapping[str, MethodNumbers]) -> list[str]:
    """The "Reading the figures" section: a table of the figures' numbers and a few sentences,
    every number and verdict computed from `numbers`."""
    n0 = numbers["rise"]
    w0, w1 = n0.chatter_window
    r0, r1 = n0.residual_window
    refs = [m.ref for m in METHODS]
    settled = [m.ref for m in METHODS if not math.isnan(numbers[m.key].settling_time)]
    conv = (
        "every method's errors settle within the run"
        if len(settled) == len(METHODS)
        else "not every method's errors settle within the run ("
        + ", ".join(r for r in refs if r not in settled)
        + " do not)"
    )
    by_settle = an.ranking({k: n.settling_time for k, n in numbers.items()})
    by_res = an.ranking({k: n.residual_rms for k, n in numbers.items()})
    by_chatter = an.ranking({k: float(np.mean(n.hf_fraction)) for k, n in numbers.items()})
    most, least = by_chatter[-1], by_chatter[0]
    head = [h.format(cut=f"{CUTOFF_HZ:g}", tol=f"{SETTLE_TOL:g}") for h in READING_HEADER]
    lines = [
        f"Chattering is measured on each follower's effort u_i,j over [{w0:g}, {w1:g}] s (the "
        f"steady state, J's window) as the fraction of its power above {CUTOFF_HZ:g} Hz: the "
        "control-step samples with their mean removed, a Hann taper, the periodogram split at "
        f"{CUTOFF_HZ:g} Hz (0 for a smooth signal, near 100 % for switching from one control "
        "step to the next); the table gives the mean over the followers and their range. "
        '"its RMS" is the size of that part in N m (per joint, mean over followers); the '
        "sign changes of the increment u[k+1] − u[k] per second are amplitude-blind (a ripple "
        f"of 1 N m counts as much as a switching of 100 N m; at most 1/dt). Residual: over "
        f"[{r0:g}, {r1:g}] s.",
        "",
    ]
    lines += md_table(head, reading_rows(numbers))
    lines += [
        "",
        f"*Errors (Figs. 2-2, 2-3).* From an initial error of "
        f"{fmt(max(n.initial_error for n in numbers.values()), 3)} rad, {conv}; fastest below "
        f"{SETTLE_TOL:g} rad: {BY_KEY[by_settle[0]].ref} "
        f"({fmt(numbers[by_settle[0]].settling_time, 3)} s), slowest "
        f"{BY_KEY[by_settle[-1]].ref} ({fmt(numbers[by_settle[-1]].settling_time, 3)} s). The "
        f"largest residual is {BY_KEY[by_res[-1]].ref}'s "
        f"({fmt(numbers[by_res[-1]].residual_rms, 3)} rad RMS), the least "
        f"{BY_KEY[by_res[0]].ref}'s ({fmt(numbers[by_res[0]].residual_rms, 3)} rad).",
        "",
        f"*Effort (Figs. 2-4, 2-5).* Most chattering: {BY_KEY[most].ref} "
        f"({pct(numbers[most].hf_fraction)} of its power above {CUTOFF_HZ:g} Hz, "
        f"{fmt(numbers[most].hf_rms, 3)} N m RMS: the band in its panels, switching from step "
        f"to step in the inset); least: {BY_KEY[least].ref} ({pct(numbers[least].hf_fraction)})."
        " Before t = 0.2 s (outside the effort window, clipped in the plots) the peak |u| per "
        "joint is "
        + "; ".join(f"{m.ref} {fmt(numbers[m.key].peak_u_before)}" for m in METHODS)
        + " N m.",
        "",
        "*Against the seed's reading of its figures (Sec. 2.4):*",
        "",
    ]
    for c in seed_claims(numbers):
        verdict = "agrees" if c.agrees else "**disagrees**"
        lines.append(f"- Fig. {c.figure}, seed: {c.seed}. Ours: {c.ours}. {verdict}.")
    return lines


# ------------------------------------------------------------------------- build
def build(out: Path, sweeps: Path, extra: Sequence[Path] = ()) -> Built:
    """Run the three scenarios, write `out/ch2.md`, `out/ch2/fig2-{2..5}.png` and the effort
    section's `out/ch2/pareto.png` (from the ideal and motor sweeps' records); with `extra`
    (a user's scenarios of the same experiment), their section and `out/ch2/beside.png`."""
    theirs = beside.load_users(extra, load(scenario_path(BY_KEY["rise"])))
    runs = [run_method(m) for m in METHODS]
    windows = next(r for r in runs if r.method.key == "rise").loaded.windows
    users = beside.run_users(theirs, windows, method_numbers)
    numbers = {r.method.key: method_numbers(r.result, r.loaded.windows) for r in runs}
    hand = {}
    for r in runs:
        key = r.method.key
        if is_tuned(r):
            h = run_method(r.method, scenarios_dir() / f"{r.method.hand}.yaml")
            hand[key] = method_numbers(h.result, h.loaded.windows)
        else:
            hand[key] = numbers[key]
    statuses = {m.key: read_sweep_status(sweeps / m.sweep) for m in METHODS}
    out.mkdir(parents=True, exist_ok=True)
    figs = write_figures(runs, out / "ch2")
    rel = [f"ch2/{p.name}" for p in figs]
    charged = effort.section(sweeps, out / "ch2", METHODS, "ch2/pareto.png")
    figs += charged.figures
    commit = this_commit()
    md = out / "ch2.md"
    text = render_markdown(runs, numbers, hand, statuses, rel, commit, other_sweeps(sweeps))
    parts = [text.rstrip("\n"), "\n".join(charged.markdown)]
    if users:
        side = beside.section(runs, numbers, users, out / "ch2", "ch2/beside.png")
        parts.append("\n".join(side.markdown).rstrip("\n"))
        figs += side.figures
    md.write_text("\n\n".join(parts) + "\n")
    lines = ["ch2: Table 2-2, seed vs ours"]
    head = [h.replace("\\|", "|") for h in TABLE_HEADER]
    lines += columns(head, table_rows(numbers))
    for m in METHODS:
        n = numbers[m.key]
        lines.append(
            f"  {m.ref:<13} chatter (power > {CUTOFF_HZ:g} Hz) {pct(n.hf_fraction)}, "
            f"residual RMS {fmt(n.residual_rms, 3)} rad; sweep: {describe(statuses[m.key])}"
        )
    for rk in rankings(numbers):
        lines.append(
            f"  ranking by {rk.metric}: {'agrees' if rk.agrees else 'DISAGREES'} with the seed"
        )
    ratio = rise_ratio(numbers)
    lines.append(
        f"  J(RISE) / min(J(NN), J(SMC)) = {fmt(ratio, 3)}: "
        + ("met" if ratio <= RISE_RATIO_TARGET else "NOT MET")
        + f" (<= {RISE_RATIO_TARGET:g})"
    )
    for r in runs:
        if not is_tuned(r):
            lines.append(f"  {r.method.ref}: no {r.method.scenario}.yaml yet, ran {r.method.hand}")
    lines += charged.printed
    if users:
        lines += side.printed
    files = [md, *figs]
    lines.append("  wrote " + ", ".join(str(f) for f in files))
    return Built(files, lines, index_claims(numbers))
