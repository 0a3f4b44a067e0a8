"""`mjsync report ch4`: the seed's Chapter 4 (Sec. 4.2.2 and 4.5) beside this benchmark's runs:
the motivating example's claims, Table 4-3 (ours beside the seed's, from the grid sweeps and
the refinement), the stability boundary of (b) in k at lambda = 15, the per-channel kappa
rule (Sec. 4.6), and Figs. 4-2, 4-4, 4-5, 4-6.

The grids are read from `<sweeps>/ch4_grid_{a,b}/results.jsonl` (`mjsync sweep`) and kept as
`<out>/ch4/grid_{a,b}.npz` (J and status per grid point), from which a later report reads them
when the sweep folders are gone; the refinements from `<sweeps>/ch4_refine_c*/refine.json`
(kept as `<out>/ch4/refine_c*.json`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mjsync import __version__
from mjsync import metrics as met
from mjsync.job import RunReport
from mjsync.paths import scenarios_dir
from mjsync.report import Built, Claim, run_packaged, say, value_claim
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.text import embedded, fmt, md_table, revision, this_commit
from mjsync.runner import Runner
from mjsync.scenario import load
from mjsync.sweep import results as res
from mjsync.sweep.spec import grid_axis, load_sweep

EXAMPLES = ("a", "b", "c")
# Table 4-3 of the seed: k, lambda, kappa1, kappa2, J
SEED_TABLE = {
    "a": (30, 15, 1, 0, 52.2),
    "b": (3.5, 15, 0, 1, 111.0),
    "c": (30, 15, 0.71, 0.29, 45.7),
}
SEED_UNSTABLE_K = 3.6  # (b) unstable for k >= 3.6 at lambda = 15
STATUS = {"ok": 0, "infeasible": 1, "diverged": 2, "error": 3}
PERTURB = 0.01  # rad, the small-signal test's initial offsets
BOUNDARY_KS = np.round(np.arange(3.0, 5.0 + 1e-9, 0.01), 2)


def _run(name: str) -> RunReport:
    return run_packaged(name)


# ------------------------------------------------------------------ grids and refinements
@dataclass(frozen=True)
class Grid:
    k: np.ndarray  # (nk,)
    lam: np.ndarray  # (nl,)
    J: np.ndarray  # (nk, nl), NaN where no cost
    status: np.ndarray  # (nk, nl) int: STATUS codes, -1 where no record
    source: str

    @property
    def complete(self) -> bool:
        return bool((self.status >= 0).all())

    def best(self) -> tuple[float, float, float] | None:
        """(k, lambda, J) of the ok point of least J."""
        J = np.where(self.status == 0, self.J, np.inf)
        if not np.isfinite(J).any():
            return None
        i, j = np.unravel_index(int(np.argmin(J)), J.shape)
        return float(self.k[i]), float(self.lam[j]), float(J[i, j])


def read_grid(sweeps: Path, keep: Path, name: str) -> Grid | None:
    """The k x lambda grid of sweep `name`: from its results.jsonl (then written to `keep`,
    an .npz), else from `keep`, else None."""
    folder = sweeps / name
    if (folder / res.RESULTS).exists():
        sweep = load_sweep(scenarios_dir() / "sweeps" / f"{name}.yaml")
        k, lam = (np.array(grid_axis(g)) for g in sweep.spec.gains.values())
        J = np.full((len(k), len(lam)), np.nan)
        status = np.full(J.shape, -1, dtype=np.int8)
        records, _ = res.read_results(folder / res.RESULTS)
        for sid, rec in records.items():
            i, j = divmod(sid, len(lam))
            if i < len(k):
                status[i, j] = STATUS[rec["status"]]
                J[i, j] = np.nan if rec["cost"] is None else rec["cost"]
        keep.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(keep, k=k, lam=lam, J=J, status=status)
        return Grid(k, lam, J, status, f"{folder}/results.jsonl ({len(records)} records)")
    if keep.exists():
        z = np.load(keep)
        return Grid(z["k"], z["lam"], z["J"], z["status"], f"{keep.name} (kept by a report)")
    return None


def read_refine(sweeps: Path, keep: Path, name: str) -> dict[str, Any] | None:
    src = sweeps / name / "refine.json"
    if src.exists():
        data = json.loads(src.read_text())
        keep.parent.mkdir(parents=True, exist_ok=True)
        keep.write_text(json.dumps(data, indent=2) + "\n")
        return data
    return json.loads(keep.read_text()) if keep.exists() else None


# ------------------------------------------------------------------ (b)'s stability boundary
def small_signal_growth(ks: np.ndarray, lam: float = 15.0) -> np.ndarray:
    """(len(ks),) growth of (b) on the Sec. 4.5 arms (jittered channels as the scenario) with
    the leader at rest, no disturbance and the followers PERTURB rad off: max ||e|| over the
    last second / over [1, 2] s (> 1: the error grows, the loop is unstable; a diverged run
    counts as inf)."""
    raw = yaml.safe_load((scenarios_dir() / "ch4_delay_arms_a.yaml").read_text())
    raw["leaders"] = [{"name": "L", "trajectory": {"expr": ["0", "0"]}}]
    raw["disturbance"] = {}
    signs = [[1, -1], [0, 1], [-1, 0], [1, 1]]
    for a, s in zip(raw["agents"], signs, strict=True):
        a["q0"] = [PERTURB * v for v in s]
    raw["controller"] = {"type": "delayed_pd", "gains": {"k": 1.0, "lam": lam, "kappa1": 0.0}}
    raw["name"] = "ch4_small_signal_b"
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "small_signal.yaml"
        p.write_text(yaml.safe_dump(raw))
        loaded = load(p)
    model = type(next(iter(loaded.gains.values())))
    out = np.zeros(len(ks))
    say(f"small-signal test of (b) at {len(ks)} gains k, 32 lanes at a time")
    for lo in range(0, len(ks), 32):
        part = ks[lo : lo + 32]
        lanes = [
            {i: model(k=float(k), lam=lam, kappa1=0.0) for i in loaded.followers} for k in part
        ]
        for n, r in enumerate(Runner(loaded, lanes=lanes).run()):
            if r.divergence is not None:
                out[lo + n] = math.inf
                continue
            e = np.linalg.norm(r.error, axis=2).max(axis=1)
            early = e[(r.t >= 1.0) & (r.t < 2.0)].max()
            out[lo + n] = e[r.t >= r.t[-1] - 1.0].max() / early
    return out


KAPPA_SCAN = np.round(np.arange(0.5, 1.0 + 1e-9, 0.01), 2)


def kappa_scan(kappas: np.ndarray = KAPPA_SCAN) -> dict[str, np.ndarray]:
    """J of (c) at k = 30, lambda = 15 for each kappa1 (NaN: diverged), per kappa rule."""
    loaded = load(scenarios_dir() / "ch4_delay_arms_c.yaml")
    model = type(next(iter(loaded.gains.values())))
    out = {}
    for rule in ("uniform", "per_channel"):
        say(f"scan of kappa1 for (c), {rule} rule: {len(kappas)} runs, 32 lanes at a time")
        J = np.full(len(kappas), np.nan)
        for lo in range(0, len(kappas), 32):
            part = kappas[lo : lo + 32]
            lanes = [
                {i: model(k=30, lam=15, kappa1=float(x), kappa_rule=rule) for i in loaded.followers}
                for x in part
            ]
            for n, r in enumerate(Runner(loaded, lanes=lanes).run()):
                if r.divergence is None:
                    J[lo + n] = met.J(r, loaded.windows["J"])
        out[rule] = J
    return out


def _kappa_figure(kappas: np.ndarray, scan: dict[str, np.ndarray], path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for rule, J in scan.items():
        ax.plot(kappas, J, ".-", lw=0.8, ms=3, label=f"kappa_rule {rule}")
        div = np.isnan(J)
        if div.any():
            ax.plot(kappas[div], np.full(div.sum(), np.nanmax(J)), "x", ms=4, color="C3")
    ax.axvline(0.71, color="0.4", lw=0.6, ls=":", label="the seed's kappa1 = 0.71")
    ax.set_xlabel("kappa1 (kappa2 = 1 - kappa1)")
    ax.set_ylabel("J (rad)")
    ax.set_yscale("log")
    ax.set_title("(c) at k = 30, lambda = 15: J over kappa1 (x: diverged)", fontsize=10, loc="left")
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    return path


# ------------------------------------------------------------------ figures
def _errors(rep: RunReport, path: Path, title: str) -> Path:
    r = rep.result
    m = len(r.coords)
    panels = [
        Panel(
            f"q_L,{c + 1} - q_i,{c + 1}" + (f" ({r.coords[c]})" if m > 1 else ""),
            r.t,
            r.error[:, :, c],
            r.agents,
        )
        for c in range(m)
    ]
    if r.divergence is not None:
        title += f" (diverged at t = {r.divergence.t:.2f} s)"
    unit = "rad" if rep.loaded.plant.kind == "two_link_arm" else "m"
    return panel_figure(path, panels, suptitle=title, ylabel=f"error ({unit})")


def _examples_figure(reps: dict[str, RunReport], path: Path, tau: str) -> Path:
    panels = []
    for v, what in zip(
        EXAMPLES,
        ("without self-delay", "exact self-delay", "inexact self-delay (tau_hat = 0.25)"),
        strict=True,
    ):
        r = reps[v].result
        note = "" if r.divergence is None else f", diverged at t = {r.divergence.t:.2f} s"
        if tau == "0.5" and v == "c":
            what = "inexact self-delay: here tau_hat = tau = 0.5"
        panels.append(
            Panel(
                f"({v}) only feedback {what}{note}",
                r.t,
                r.error[:, :, 0],
                r.agents,
                clip_before=0.0 if r.divergence is None else None,
            )
        )
    return panel_figure(
        path,
        panels,
        suptitle=f"Fig. 4-2 (ours): leader-tracking error, tau_12 = tau_21 = {tau} s",
        ylabel="q_L - q_i (m)",
    )


def _grid_figure(g: Grid, path: Path, title: str) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import ListedColormap, LogNorm
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    fig = Figure(figsize=(8.0, 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    J = np.where(g.status == 0, g.J, np.nan)
    im = ax.pcolormesh(
        g.lam,
        g.k,
        J,
        norm=LogNorm(vmin=np.nanmin(J), vmax=np.nanmax(J)),
        cmap="viridis",
        shading="nearest",
    )
    bad = g.status == 2
    handles = []
    if bad.any():
        ax.pcolormesh(g.lam, g.k, np.where(bad, 1.0, np.nan), cmap=ListedColormap(["#f2b8b8"]),
                      shading="nearest")  # fmt: skip
        handles.append(Patch(color="#f2b8b8", label="diverged"))
    best = g.best()
    if best is not None:
        label = f"least J: k = {best[0]:g}, lambda = {best[1]:g}"
        (star,) = ax.plot(best[1], best[0], "w*", ms=14, mec="k", clip_on=False, zorder=5,
                          ls="none", label=label)  # fmt: skip
        handles.append(star)
    if handles:
        ax.legend(handles=handles, loc="lower left", fontsize=8)
    fig.colorbar(im, ax=ax, label="J (rad)")
    ax.set_xlabel("lambda")
    ax.set_ylabel("k")
    ax.set_title(title, fontsize=10, loc="left")
    fig.savefig(path, dpi=110)
    return path


def _boundary_figure(ks: np.ndarray, growth: np.ndarray, grid: Grid | None, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 5.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    finite = np.isfinite(growth)
    ax1.semilogy(ks[finite], growth[finite], ".-", lw=0.7, ms=3)
    ax1.axhline(1.0, color="0.4", lw=0.6, ls=":")
    ax1.axvline(SEED_UNSTABLE_K, color="C3", lw=0.7, ls="--", label="the seed: unstable from 3.6")
    ax1.set_ylabel("error growth (last 1 s / [1, 2] s)")
    ax1.set_title(
        "(b) at lambda = 15: the small-signal test (leader at rest, no disturbance)",
        fontsize=9,
        loc="left",
    )
    ax1.legend(fontsize=8)
    ax1.grid(True, lw=0.3, alpha=0.6)
    if grid is not None:
        j = int(np.argmin(np.abs(grid.lam - 15.0)))
        sel = (grid.k >= ks[0] - 1e-9) & (grid.k <= ks[-1] + 1e-9)
        ok = sel & (grid.status[:, j] == 0)
        ax2.semilogy(grid.k[ok], grid.J[ok, j], ".-", lw=0.7, ms=3, label="J of the grid")
        div = sel & (grid.status[:, j] == 2)
        if div.any() and ok.any():
            ax2.plot(
                grid.k[div],
                np.full(div.sum(), np.nanmax(grid.J[ok, j])),
                "rx",
                ms=4,
                label="diverged",
            )
        ax2.legend(fontsize=8)
    ax2.set_ylabel("J (rad)")
    ax2.set_xlabel("k")
    ax2.set_title("(b) at lambda = 15: J of the Table 4-3 grid", fontsize=9, loc="left")
    ax2.grid(True, lw=0.3, alpha=0.6)
    fig.savefig(path, dpi=110)
    return path


# ------------------------------------------------------------------ the report
def _pct(better: float) -> str:
    return f"{100 * better:.1f} %"


def build(out: Path, sweeps: Path) -> Built:
    """Run the Chapter 4 scenarios, read the sweeps, write `out/ch4.md` and `out/ch4/*`."""
    folder = out / "ch4"
    folder.mkdir(parents=True, exist_ok=True)
    ex = {
        tau: {v: _run(f"ch4_example_{v}{suffix}") for v in EXAMPLES}
        for tau, suffix in (("0.2", ""), ("0.5", "_tau05"))
    }
    arms = {v: _run(f"ch4_delay_arms_{v}") for v in EXAMPLES}
    per_channel = _run("ch4_delay_arms_c_per_channel")
    grids = {v: read_grid(sweeps, folder / f"grid_{v}.npz", f"ch4_grid_{v}") for v in "ab"}
    refine = read_refine(sweeps, folder / "refine_c.json", "ch4_refine_c")
    refine_pc = read_refine(
        sweeps, folder / "refine_c_per_channel.json", "ch4_refine_c_per_channel"
    )
    growth = small_signal_growth(BOUNDARY_KS)
    scan = kappa_scan()
    unstable = BOUNDARY_KS[growth > 1.0]
    k_unstable = float(unstable.min()) if len(unstable) else None

    figs = [
        _examples_figure(ex["0.2"], folder / "fig4-2.png", "0.2"),
        _examples_figure(ex["0.5"], folder / "fig4-2_tau05.png", "0.5"),
        _errors(
            arms["a"],
            folder / "fig4-4.png",
            "Fig. 4-4 (ours): (a) feedback without self-delay, k = 30, lambda = 15",
        ),
        _errors(
            arms["b"],
            folder / "fig4-5.png",
            "Fig. 4-5 (ours): (b) only feedback with self-delay, k = 3.5, lambda = 15",
        ),
        _errors(
            arms["c"],
            folder / "fig4-6.png",
            "Fig. 4-6 (ours): (c) kappa1 = 0.71, kappa2 = 0.29, k = 30, lambda = 15",
        ),
        _boundary_figure(BOUNDARY_KS, growth, grids["b"], folder / "stability_b.png"),
        _kappa_figure(KAPPA_SCAN, scan, folder / "kappa_c.png"),
    ]
    for v, g in grids.items():
        if g is not None:
            figs.append(
                _grid_figure(
                    g,
                    folder / f"grid_{v}.png",
                    f"Table 4-3 ({v}): J over the k x lambda grid (ours)",
                )
            )

    J = {v: float(arms[v].values["J"]) for v in EXAMPLES}  # type: ignore[arg-type]
    lines = _text(ex, arms, J, per_channel, grids, refine, refine_pc, scan, k_unstable, figs)
    md = out / "ch4.md"
    md.write_text("\n".join(lines))
    printed = [
        "ch4: Sec. 4.2.2 and 4.5, ours",
        *(
            f"  ({v}) J = {fmt(J[v])} with the Table 4-3 gains (seed {SEED_TABLE[v][4]:g})"
            for v in EXAMPLES
        ),
        f"  (c) better than (a) by {_pct(1 - J['c'] / J['a'])} (seed 12.5 %), than (b) by "
        f"{_pct(1 - J['c'] / J['b'])} (seed 58.8 %)",
        f"  (b) at lambda = 15: smallest unstable k {fmt(k_unstable)} (seed 3.6)",
        "  wrote " + ", ".join(str(f) for f in [md, *figs]),
    ]
    return Built([md, *figs], printed, index_claims(ex, J, k_unstable))


CLAIMS_422 = {  # Sec. 4.2.2, Fig. 4-2: what the seed says of each policy at each delay
    ("0.2", "a"): "bounded convergence",
    ("0.2", "b"): "asymptotic convergence",
    ("0.2", "c"): "considerably better than (a)",
    ("0.5", "a"): "still stable",
    ("0.5", "b"): "unstable",
    ("0.5", "c"): "unstable",
}


def _outcome(rep: RunReport) -> str:
    r = rep.result
    if r.divergence is not None:
        return f"diverges at t = {r.divergence.t:.2f} s"
    return f"final error {fmt(rep.values['final_tracking_error'], 3)}"


def index_claims(ex: dict[str, dict[str, RunReport]], J: dict[str, float],
                 k_unstable: float | None) -> list[Claim]:  # fmt: skip
    """Sec. 4.2.2's stability claims (each scenario's checks state the claim), Table 4-3's J
    and its relative claims, and (b)'s stability boundary (reports/index.md)."""
    out = []
    for tau, reps in ex.items():
        for v, rep in reps.items():
            checked = "; ".join(f"{c.name} {c.bound}" for c in rep.checks)
            holds, ours = rep.passed and bool(rep.checks), _outcome(rep)
            if CLAIMS_422[tau, v].endswith("than (a)"):  # the comparison itself, too
                err = {x: float(reps[x].values["final_tracking_error"]) for x in ("a", v)}  # type: ignore[arg-type]
                holds = holds and err[v] < err["a"]
                ours += f" against (a)'s {fmt(err['a'], 3)}"
            out.append(Claim("Sec. 4.2.2, Fig. 4-2", f"({v}) at tau = {tau} s",
                             CLAIMS_422[tau, v], ours, holds, f"checked: {checked}"))  # fmt: skip
    scale = "the seed's J are about 35 x ours throughout (ch4.md): its relative claims count"
    for v in EXAMPLES:
        out.append(value_claim("Table 4-3", f"({v}): J", SEED_TABLE[v][4], J[v], note=scale))
    for other, seed_pct in (("a", 12.5), ("b", 58.8)):
        better = 100 * (1 - J["c"] / J[other])
        out.append(Claim("Sec. 4.5, Table 4-3", f"(c), both feedbacks, a lower J than ({other})",
                         f"J {SEED_TABLE['c'][4]:g} < {SEED_TABLE[other][4]:g}",
                         f"J {fmt(J['c'])} < {fmt(J[other])}", J["c"] < J[other]))  # fmt: skip
        out.append(value_claim("Sec. 4.5, Table 4-3", f"(c) better than ({other}) by", seed_pct,
                               better, "%", digits=3))  # fmt: skip
    out.append(value_claim(
        "Sec. 4.5", "(b) at lambda = 15: unstable from k =", SEED_UNSTABLE_K,
        math.nan if k_unstable is None else k_unstable, digits=3,
        note="the small-signal test, k in steps of 0.01 over [3, 5]",
    ))  # fmt: skip
    return out


def _text(ex, arms, J, per_channel, grids, refine, refine_pc, scan, k_unstable, figs) -> list[str]:
    rev = revision(this_commit())
    ex_rows = []
    for tau, reps in ex.items():
        for v, rep in reps.items():
            r = rep.result
            ex_rows.append(
                [
                    f"({v})",
                    tau,
                    fmt(rep.values["final_tracking_error"], 3),
                    "no" if r.divergence is None else f"at t = {r.divergence.t:.2f} s",
                    CLAIMS_422[tau, v],
                ]
            )
    table = []
    for v in EXAMPLES:
        k, lam, k1, k2, Js = SEED_TABLE[v]
        g = arms[v].loaded.gains["f1"]
        table.append(
            [
                f"({v})",
                f"{k:g}",
                f"{lam:g}",
                f"{k1:g}",
                f"{k2:g}",
                f"{Js:g}",
                fmt(J[v]),
                fmt(Js / J[v], 3),
                f"{g.k:g}, {g.lam:g}",
            ]
        )
    opt_rows = []
    for v in "ab":
        g = grids[v]
        if g is None:
            opt_rows.append(
                [
                    f"({v})",
                    f"grid not run (`mjsync sweep scenarios/sweeps/ch4_grid_{v}.yaml`)",
                    "",
                    "",
                    "",
                ]
            )
            continue
        b = g.best()
        n_div = int((g.status == 2).sum())
        state = "complete" if g.complete else f"partial, {int((g.status >= 0).sum())} points"
        opt_rows.append(
            [
                f"({v})",
                f"grid of {g.J.size} ({state}; {n_div} diverged)",
                "n/a" if b is None else f"k = {b[0]:g}, lambda = {b[1]:g}",
                "1" if v == "a" else "0",
                "n/a" if b is None else fmt(b[2]),
            ]
        )
    for label, rf in (("(c)", refine), ("(c) per-channel kappa", refine_pc)):
        if rf is None or rf["best"] is None:
            opt_rows.append([label, "refinement not run", "", "", ""])
            continue
        bg = rf["best"]["gains"]
        opt_rows.append(
            [
                label,
                f"refinement: {rf['samples']} of {rf['full_grid']} points, "
                f"{len(rf['levels'])} levels",
                f"k = {bg['k']:g}, lambda = {bg['lam']:g}",
                f"{bg['kappa1']:g}",
                fmt(rf["best"]["cost"]),
            ]
        )
    unstable = "none found in [3, 5]" if k_unstable is None else f"{k_unstable:g}"
    grid_b = grids["b"]
    first_div = None
    if grid_b is not None:
        j = int(np.argmin(np.abs(grid_b.lam - 15.0)))
        div = np.flatnonzero(grid_b.status[:, j] == 2)
        first_div = float(grid_b.k[div[0]]) if len(div) else None
    pc = float(per_channel.values["J"])  # type: ignore[arg-type]
    pcg = per_channel.loaded.gains["f1"]
    return [
        "# Chapter 4: communication-delayed PD with self-delayed feedback",
        "",
        "Written by `mjsync report ch4`: the seed's (Klotz 2015) Sec. 4.2.2 example, Table 4-3",
        "and Figs. 4-2, 4-4 to 4-6 beside this benchmark's runs (docs/delays.md says how the",
        "channels and the law are built and what is assumed).",
        "",
        f"- mjsync {__version__}, commit {rev}",
        "- point masses m = 3 kg (assumed: the seed gives none) and the Table 2-1 arms; 1 ms "
        "steps; the arms' delays jitter per control step from each link's seeded stream "
        "(Table 4-2)",
        "",
        "## The motivating example (Sec. 4.2.2, Fig. 4-2)",
        "",
        *md_table(
            ["policy", "tau (s)", "final tracking error (19-20 s)", "diverged", "seed"], ex_rows
        ),
        "",
        "## Table 4-3: the arms (Sec. 4.5)",
        "",
        "The seed's gains, run here. J = sum_i sum_j rms(q_L,j - q_i,j) over [0, 20] s. The "
        "seed's J are some 35 times ours, close to sqrt(1242): they behave like root-sums of "
        "squares over about 1,240 samples rather than RMS values, so the comparison is of the "
        "relative claims.",
        "",
        *md_table(
            ["", "k", "lambda", "kappa1", "kappa2", "J seed", "J ours", "seed / ours", "our gains"],
            table,
        ),
        "",
        f"- (c) better than (a): ours {_pct(1 - J['c'] / J['a'])}, the seed 12.5 %",
        f"- (c) better than (b): ours {_pct(1 - J['c'] / J['b'])}, the seed 58.8 %",
        "",
        "Our optima (the grids of Table 4-3 for (a) and (b), the successive refinement of the "
        "4.45-million grid for (c); docs/delays.md):",
        "",
        *md_table(["", "search", "k, lambda", "kappa1", "J"], opt_rows),
        "",
        *_optima_text(grids, refine),
        "## (b): the stability boundary in k at lambda = 15",
        "",
        f"The small-signal test (leader at rest, no disturbance, followers {PERTURB} rad off, "
        "the jittered channels of Table 4-2; unstable when the error grows from [1, 2] s to the "
        f"last second of 20 s), k in steps of 0.01 over [3, 5]: smallest unstable k = "
        f"**{unstable}** (the seed: 3.6). The grid's first diverged run (state bound 1e4) at "
        f"lambda = 15: k = {fmt(first_div)}; between the two the arms oscillate with growing, "
        "then saturating errors (the joints are unbounded revolute joints).",
        "",
        "## Per-channel kappa (the seed's Sec. 4.6 idea)",
        "",
        "The rule (`kappa_rule: per_channel`): kappa2_ij = kappa2 tau_hat_min,i / tau_hat_ij, "
        "so the self-delayed share shrinks on each agent's slower channels, where it costs the "
        f"most stability margin. `ch4_delay_arms_c_per_channel` (k = {pcg.k:g}, lambda = "
        f"{pcg.lam:g}, kappa1 = {pcg.kappa1:g}, the rule's refined optimum): J = {fmt(pc)}. "
        + _rules_text(refine, refine_pc, scan),
        "",
        *embedded(figs),
        "",
    ]


def _rules_text(refine: Any, refine_pc: Any, scan: dict[str, np.ndarray]) -> str:
    """The per-channel rule against the uniform one: refined optima, and where each rule's
    kappa1 scan at k = 30, lambda = 15 first stays stable."""
    parts = []
    if refine and refine["best"] and refine_pc and refine_pc["best"]:
        u, p = refine["best"]["cost"], refine_pc["best"]["cost"]
        word = "worse" if p > u else "better"
        parts.append(
            f"The refined optima: uniform J = {fmt(u)}, per-channel J = {fmt(p)}, the rule "
            f"{100 * abs(p / u - 1):.1f} % {word}."
        )
    for rule, J in scan.items():
        div = np.flatnonzero(np.isnan(J))
        first = 0 if len(div) == 0 else int(div[-1]) + 1  # after the last diverged run
        if first < len(J):
            i = first + int(np.argmin(J[first:]))
            parts.append(
                f"{rule}: in the scan of kappa1 at k = 30, lambda = 15 (kappa_c.png) no run "
                f"diverges from kappa1 = {KAPPA_SCAN[first]:g} on, the least J is {fmt(J[i])} "
                f"at kappa1 = {KAPPA_SCAN[i]:g}."
            )
    return " ".join(parts)


def _optima_text(grids: dict[str, Grid | None], refine: Any) -> list[str]:
    """(c)'s optimum against (a)'s and (b)'s, when all three searches are there."""
    best = {v: None if g is None else g.best() for v, g in grids.items()}
    if refine is None or refine["best"] is None or best["a"] is None or best["b"] is None:
        return []
    Jc = refine["best"]["cost"]
    seed = " and ".join(
        f"the seed's ({v}) k = {SEED_TABLE[v][0]:g}, lambda = {SEED_TABLE[v][1]:g}"
        for v in "ab"
        if math.isclose(best[v][0], SEED_TABLE[v][0]) and math.isclose(best[v][1], SEED_TABLE[v][1])
    )
    return [
        f"At the optima, (c) is {_pct(1 - Jc / best['a'][2])} better than (a) and "
        f"{_pct(1 - Jc / best['b'][2])} better than (b) (the seed: 12.5 % and 58.8 %)."
        + (f" The grids land on {seed}." if seed else ""),
        "",
    ]
