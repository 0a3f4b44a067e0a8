"""`mjsync report ships`: the seed's Sec. 2.5.2 formation study (Figs. 2-7 and 2-8) beside
this benchmark's run of it, with the run's vehicle metrics against what the seed states.

Runs scenarios/ch2_formation_ships.yaml (hulls passing through each other, as the seed's
point-like ships) and its variant with colliding hulls, ch2_formation_ships_contacts.yaml.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mjsync import __version__
from mjsync import metrics as met
from mjsync.job import RunReport
from mjsync.report import Built, Claim, bound_claim, run_packaged
from mjsync.report import analysis as an
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.text import fmt, md_table, revision, shown, this_commit
from mjsync.world import World

SCENARIO = "ch2_formation_ships"
CONTACTS = "ch2_formation_ships_contacts"
MARKS = (0.0, 15.0, 30.0)  # s, the seed's markers in Fig. 2-7
SETTLE_POS = 0.1  # m, the settling measure's tolerance on ||e_xy||
BOUNDS = {"formation_error_pos": 0.05, "formation_error_yaw": 0.05}  # the acceptance


@dataclass(frozen=True)
class Row:
    metric: str
    unit: str
    seed: str


ROWS = (
    Row("formation_error_pos", "m", "converges (Fig. 2-8; no number given)"),
    Row("formation_error_yaw", "rad", "converges (Fig. 2-8; no number given)"),
    Row("min_separation", "m", "not reported (the ships are points)"),
    Row("contacts", "contact points, summed over steps", "not modelled"),
    Row("max_force_norm", "N", "not reported"),
    Row("max_moment", "N m", "not reported"),
)


def _run(name: str) -> RunReport:
    return run_packaged(name)


def settling(rep: RunReport) -> float:
    """First time after which every ship stays within SETTLE_POS m of its slot."""
    r = rep.result
    pos = list(rep.loaded.plant.position_coords)
    return an.settling_time(r.t, r.error[..., pos], SETTLE_POS)


def fig_2_7(rep: RunReport, path: Path) -> Path:
    """Top view: the leader's path, each ship's path, and at MARKS the leader (asterisk), the
    ships (squares) and their slots (circles)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    r = rep.result
    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.plot(r.q_leaders[:, 0, 0], r.q_leaders[:, 0, 1], "k--", lw=0.8, label="leader")
    colors = [f"C{k}" for k in range(len(r.agents))]
    for k, name in enumerate(r.agents):
        ax.plot(r.q[:, k, 0], r.q[:, k, 1], color=colors[k], lw=0.9, label=name)
    for tm in MARKS:
        i = min(int(np.searchsorted(r.t, tm - 1e-9)), len(r.t) - 1)
        ax.plot(*r.q_leaders[i, 0, :2], "k*", ms=11)
        ax.annotate(f"{r.t[i]:.0f} s", r.q_leaders[i, 0, :2], xytext=(6, 6),
                    textcoords="offset points", fontsize=8)  # fmt: skip
        slots = r.q_leaders[i, 0, :2] + r.offsets[:, :2]
        for k in range(len(r.agents)):
            ax.plot(*r.q[i, k, :2], "s", color=colors[k], ms=7, mfc="none", mew=1.4)
            ax.plot(*slots[k], "o", color=colors[k], ms=9, mfc="none", mew=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x, surge position (m)")
    ax.set_ylabel("y, sway position (m)")
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title(
        "Fig. 2-7 (ours): paths; at 0, 15, 30 s leader *, ships squares, slots circles",
        fontsize=10, loc="left",
    )  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def fig_2_8(rep: RunReport, path: Path) -> Path:
    """q_L - q_i + q_diL in surge, sway and yaw, one line per ship."""
    r = rep.result
    units = ("m", "m", "rad")
    panels = [
        Panel(f"{name} ({unit})", r.t, r.error[:, :, c], r.agents, clip_before=2.0)
        for c, (name, unit) in enumerate(zip(("surge x", "sway y", "yaw psi"), units, strict=True))
    ]
    return panel_figure(
        path,
        panels,
        suptitle="Fig. 2-8 (ours): formation error q_L - q_i + q_diL",
        ylabel="error",
    )


def metric_rows(reps: Sequence[RunReport]) -> list[list[str]]:
    rows = []
    for row in ROWS:
        ours = [fmt(rep.values[row.metric], 3) for rep in reps]
        w = reps[0].loaded.windows[row.metric]
        bound = f"<= {BOUNDS[row.metric]:g}" if row.metric in BOUNDS else ""
        rows.append([f"`{row.metric}` ({row.unit})", f"[{w[0]:g}, {w[1]:g}] s", *ours,
                     bound, row.seed])  # fmt: skip
    rows.append(["settling: all ships within 0.1 m of their slot (s)", "from t = 0",
                 *[fmt(settling(rep), 3) for rep in reps], "", "quickly (Fig. 2-8)"])  # fmt: skip
    return rows


def closest_pass(rep: RunReport) -> tuple[str, str, float, float]:
    """(ship, ship, distance m, time s) of the closest pass of two ships' origins."""
    r = rep.result
    best = (r.agents[0], r.agents[0], math.inf, math.nan)
    for i in range(len(r.agents)):
        for j in range(i + 1, len(r.agents)):
            d = np.linalg.norm(r.q[:, i, :2] - r.q[:, j, :2], axis=1)
            k = int(np.argmin(d))
            if d[k] < best[2]:
                best = (r.agents[i], r.agents[j], float(d[k]), float(r.t[k]))
    return best


def efforts(rep: RunReport) -> tuple[float, float, float, float]:
    """(times of the peak ||u_xy|| and of the peak |u_psi| in the effort window, max ||u_xy||
    and max |u_psi| after 2 s)."""
    r = rep.result
    w = rep.loaded.windows["max_force_norm"]
    f = np.linalg.norm(r.u[..., :2], axis=2).max(axis=1)
    mz = np.abs(r.u[..., 2]).max(axis=1)
    inside = (r.t >= w[0] - 1e-9) & (r.t <= w[1] + 1e-9)
    late = r.t >= 2.0
    t_in = r.t[inside]
    return (float(t_in[np.argmax(f[inside])]), float(t_in[np.argmax(mz[inside])]),
            float(f[late].max()), float(mz[late].max()))  # fmt: skip


def touching(rep: RunReport) -> tuple[int, tuple[float, float]]:
    """(control steps at which two hulls touch, (first, last) such time)."""
    r = rep.result
    world = World(rep.loaded)
    counts = met.contact_counts(r, (0.0, rep.loaded.spec.time.duration), world)
    k = np.flatnonzero(counts)
    if len(k) == 0:
        return 0, (math.nan, math.nan)
    return len(k), (float(r.t[k[0]]), float(r.t[k[-1]]))


def render(reps: Sequence[RunReport], figures: Sequence[str], commit: tuple[str | None, bool]
           ) -> str:  # fmt: skip
    rep = reps[0]
    L, ts = rep.loaded, rep.loaded.spec.time
    rev = revision(commit)
    a, b, dist, when = closest_pass(rep)
    peak_t, peak_m_t, late_f, late_m = efforts(rep)
    n_touch, t_touch = touching(rep)
    passed = all(rep.values[k] <= v for k, v in BOUNDS.items())
    lines = [
        "# Chapter 2, Sec. 2.5.2: formation control of four CyberShip II",
        "",
        "Written by `mjsync report ships`: the seed's (Klotz 2015) Figs. 2-7 and 2-8 and the",
        "run's vehicle metrics beside what the seed states.",
        "",
        f"- mjsync {__version__}, commit {rev}",
        f"- {len(L.followers)} x {L.plant.kind}, {ts.duration:g} s, dt {ts.dt * 1e3:g} ms, "
        f"control every {ts.control_every} step(s), integrator {ts.integrator}, seed "
        f"{L.spec.seed}; scenarios `{shown(rep.loaded.file)}` and "
        f"`{shown(reps[1].loaded.file)}` (hulls collide)",
        "- the seed's M, C(nu), D(nu) imposed on MuJoCo's rigid bodies (MuJoCo's acceleration "
        "equals (2-40): `mjsync/plants/cybership2.py`); decentralized RISE (2-13), (2-14) with "
        "the formation error (2-38); the seed's gains k = diag(400, 300, 150), chi = 100, "
        "alpha1 = alpha2 = 3",
        "",
        "## Metrics",
        "",
        *md_table(
            ["metric", "window", "ours", "ours, hulls collide", "acceptance", "seed"],
            metric_rows(reps),
        ),
        "",
        f"The formation forms: both errors over [25, 30] s are within the acceptance bounds "
        f"({'met' if passed else 'NOT met'}).",
        "",
        "## What differs from the seed",
        "",
        f"- **The ships' paths cross.** From Table 2-3's starts the paths of {a} and {b} to "
        f"their slots cross, and both reach the crossing together: their origins pass "
        f"{dist:.2f} m apart at t = {when:.2f} s, and their 1.255 m hulls touch at "
        f"{n_touch} control steps between t = {t_touch[0]:.3f} and {t_touch[1]:.3f} s "
        f"({fmt(rep.values['contacts'], 3)} contact points in all; `contacts` replays the run "
        "through MuJoCo's collision detection). The seed's ships are points, so it could not see "
        "this; its claim that the ships converge holds either way. With colliding hulls the "
        "ships push each other apart and still converge (second column).",
        f"- **Efforts.** The seed's gains ask for up to {fmt(rep.values['max_force_norm'], 3)} N "
        f"(at t = {peak_t:.2f} s) and {fmt(rep.values['max_moment'], 3)} N m (at "
        f"t = {peak_m_t:.2f} s) while the errors "
        "are metres and radians (the ships start up to 11 rad from the leader's heading); "
        f"after 2 s at most {fmt(late_f, 3)} N and {fmt(late_m, 3)} N m. The seed reports no "
        "efforts, and the model has no actuator limit. With colliding hulls the peaks double "
        "(the collisions are forces the law answers).",
        "- The leader's heading is the continuous branch of atan(v_L / u_L) (the seed's "
        "arctan jumps by pi at t = 10 s); Fig. 2-6's graph is assumed (the Sec. 2.4 graph, "
        "a_ij = 1, b_1 = 1).",
        "",
        "## Figures",
        "",
        *[f"![{Path(f).stem}]({f})" for f in figures],
        "",
    ]
    return "\n".join(lines)


def build(out: Path, sweeps: Path) -> Built:
    """Run both scenarios, write `out/ships.md` and `out/ships/fig2-{7,8}.png`."""
    reps = [_run(SCENARIO), _run(CONTACTS)]
    out.mkdir(parents=True, exist_ok=True)
    figs = [fig_2_7(reps[0], out / "ships" / "fig2-7.png"),
            fig_2_8(reps[0], out / "ships" / "fig2-8.png")]  # fmt: skip
    md = out / "ships.md"
    commit = this_commit()
    md.write_text(render(reps, [f"ships/{p.name}" for p in figs], commit))
    lines = ["ships: Sec. 2.5.2, ours (hulls pass | hulls collide)"]
    for row in metric_rows(reps):
        lines.append(f"  {row[0]:<52} {row[2]:>9} | {row[3]:>9}  {row[4]}")
    files = [md, *figs]
    lines.append("  wrote " + ", ".join(str(f) for f in files))
    return Built(files, lines, index_claims(reps[0]))


def index_claims(rep: RunReport) -> list[Claim]:
    """The seed's formation result (it gives no number): ours against the acceptance bounds."""
    return [
        bound_claim("Sec. 2.5.2, Fig. 2-8", f"the four ships form the formation ({what})",
                    "converges (no number)", float(rep.values[key]), unit,  # type: ignore[arg-type]
                    rep.loaded.windows[key], BOUNDS[key])
        for key, what, unit in (("formation_error_pos", "position", "m"),
                                ("formation_error_yaw", "heading", "rad"))
    ]  # fmt: skip
