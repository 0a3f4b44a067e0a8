"""`mjsync report auvs`: the seed's Sec. 3.4 containment study (Figs. 3-2, 3-3, 3-4) beside
this benchmark's run of it, with the run's containment metrics."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mjsync import __version__
from mjsync import metrics as met
from mjsync.job import RunReport
from mjsync.report import Built, bound_claim, run_packaged
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.text import embedded, fmt, md_table, revision, shown, this_commit, write_markdown

SCENARIO = "ch3_containment_auvs"
MARKS = (0.0, 25.0, 50.0, 75.0, 100.0)  # s, labelled instants of Figs. 3-2 and 3-3
ROWS = (
    ("hull_distance", "m", "<= 0.005", "converges to 0 (Figs. 3-2, 3-3)"),
    ("equilibrium_distance", "m", "<= 0.01", "converges to the equilibrium (circles)"),
    ("min_separation", "m", "", "not reported (the vehicles are points)"),
    ("contacts", "contact points, summed over steps", "", "not modelled"),
    ("max_force_norm", "N", "", "'reasonable' (Fig. 3-4)"),
    ("max_moment_norm", "N m", "", "'reasonable' (Fig. 3-4)"),
)
CLAIMED = {
    "hull_distance": "the followers enter the leaders' convex hull (their distance to it)",
    "equilibrium_distance": "the followers reach the containment equilibrium (their distance)",
}


def _view(rep: RunReport, path: Path, axes: tuple[int, int], title: str) -> Path:
    """Followers' paths in two position coordinates; at MARKS the leaders' outline (their
    hull's projection), the followers (squares) and their equilibria (circles)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from scipy.spatial import ConvexHull, QhullError

    r, g = rep.result, rep.loaded.graph
    a, b = axes
    qstar = met.equilibrium(g, r.q_leaders)
    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for k, name in enumerate(r.agents):
        ax.plot(r.q[:, k, a], r.q[:, k, b], color=f"C{k}", lw=0.8, label=name)
    for tm in MARKS:
        i = min(int(np.searchsorted(r.t, tm - 1e-9)), len(r.t) - 1)
        pts = r.q_leaders[i][:, [a, b]]
        try:
            hull = pts[ConvexHull(pts).vertices]
            ax.fill(hull[:, 0], hull[:, 1], fill=False, color="k", lw=1.0)
        except QhullError:  # collinear in this projection
            order = np.lexsort(pts.T[::-1])
            ax.plot(pts[order, 0], pts[order, 1], "k-", lw=1.0)
        ax.annotate(f"{r.t[i]:.0f} s", pts.max(axis=0), fontsize=8)
        for k in range(len(r.agents)):
            ax.plot(r.q[i, k, a], r.q[i, k, b], "s", color=f"C{k}", ms=6, mfc="none")
            ax.plot(qstar[i, k, a], qstar[i, k, b], "o", color=f"C{k}", ms=8, mfc="none", mew=0.7)
    names = rep.loaded.plant.coords
    ax.set_xlabel(f"{names[a]} (m)")
    ax.set_ylabel(f"{names[b]} (m)")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title, fontsize=10, loc="left")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def fig_3_4(rep: RunReport, path: Path) -> Path:
    r = rep.result
    force = np.linalg.norm(r.u[..., :3], axis=2)
    moment = np.linalg.norm(r.u[..., 3:], axis=2)
    panels = [Panel("force ||u_1:3|| (N)", r.t, force, r.agents, clip_before=2.0),
              Panel("moment ||u_4:6|| (N m)", r.t, moment, r.agents, clip_before=2.0)]  # fmt: skip
    return panel_figure(path, panels, suptitle="Fig. 3-4 (ours): actuation norms", ylabel="norm")


def build(out: Path, sweeps: Path) -> Built:
    """Run the scenario, write `out/auvs.md` and `out/auvs/fig3-{2,3,4}.png`."""
    rep = run_packaged(SCENARIO)
    folder = out / "auvs"
    figs = [
        _view(rep, folder / "fig3-2.png", (0, 1), "Fig. 3-2 (ours): top view, x and y"),
        _view(rep, folder / "fig3-3.png", (0, 2), "Fig. 3-3 (ours): front view, x and z"),
        fig_3_4(rep, folder / "fig3-4.png"),
    ]
    rows = []
    for name, unit, bound, seed in ROWS:
        w = rep.loaded.windows[name]
        rows.append([f"`{name}` ({unit})", f"[{w[0]:g}, {w[1]:g}] s",
                     fmt(rep.values[name], 3), bound, seed])  # fmt: skip
    rev = revision(this_commit())
    L, ts = rep.loaded, rep.loaded.spec.time
    lines = [
        "# Chapter 3, Sec. 3.4: five REMUS 100 contained by four leaders",
        "",
        "Written by `mjsync report auvs`: the seed's (Klotz 2015) Figs. 3-2 to 3-4 and the run's",
        "metrics beside what the seed states.",
        "",
        f"- mjsync {__version__}, commit {rev}",
        f"- {len(L.followers)} x {L.plant.kind}, {len(L.leaders)} leaders, {ts.duration:g} s, "
        f"dt {ts.dt * 1e3:g} ms, seed {L.spec.seed}; scenario `{shown(L.file)}`",
        "",
        *md_table(["metric", "window", "ours", "acceptance", "seed"], rows),
        "",
        "The vehicles are 1.33 m long and the leaders' square 1 m wide: at the containment "
        "equilibrium the hulls overlap (contacts), which the seed's point vehicles cannot show. "
        "The equilibrium q* = (L_F + B)^-1 W q_L is drawn as circles, the leaders' hull "
        "projected as the black outline (docs/auv.md).",
        "",
        *embedded(figs),
        "",
    ]
    md = write_markdown(out / "auvs.md", lines)
    printed = ["auvs: Sec. 3.4, ours"]
    printed += [f"  {row[0]:<48} {row[2]:>9}  {row[3]}" for row in rows]
    printed.append("  wrote " + ", ".join(str(f) for f in [md, *figs]))
    claims = [  # the two the seed claims, against our bounds
        bound_claim("Sec. 3.4, Figs. 3-2, 3-3", CLAIMED[name], seed, float(rep.values[name]),  # type: ignore[arg-type]
                    unit, rep.loaded.windows[name], float(bound.removeprefix("<= ")))
        for name, unit, bound, seed in ROWS[:2]
    ]  # fmt: skip
    return Built([md, *figs], printed, claims)
