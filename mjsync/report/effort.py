"""Chapter 2 with effort charged: every sweep sample's J against its effort (max ||u|| and the
total variation of u per second), each method's Pareto front, ideal actuators against the motor
and encoder of `ch2_sync_*_motor` (docs/hardware.md). Reads the sweeps' records; runs nothing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mjsync.report.text import fmt, md_table, pct
from mjsync.sweep import results as res
from mjsync.sweep.report import best_of

PROTOCOLS = (("ideal", ""), ("motor", "_motor"))  # (name, suffix of the sweep and scenario)
AXES = (("max_u_norm", "max ||u|| (N m)"), ("effort_tv", "total variation of u (N m/s)"))


@dataclass(frozen=True)
class Samples:
    """One sweep's records as columns (n,): J, max ||u||, effort_tv (NaN where a record lacks
    it) and feasibility; the best feasible record (least J) or None."""

    J: np.ndarray
    max_u_norm: np.ndarray
    effort_tv: np.ndarray
    feasible: np.ndarray
    best: dict | None
    has_effort: bool  # every record with metrics has effort_tv (NaN where its run was too short)

    def column(self, name: str) -> np.ndarray:
        return getattr(self, name)


def _num(m: Mapping | None, key: str) -> float:
    v = (m or {}).get(key)
    return float(v) if isinstance(v, int | float) else math.nan


def read_samples(folder: Path) -> Samples | None:
    """The records of the sweep in `folder` (None without any)."""
    path = folder / res.RESULTS
    if not path.exists():
        return None
    records, _ = res.read_results(path)
    if not records:
        return None
    recs = [records[k] for k in sorted(records)]
    cols = {k: np.array([_num(r.get("metrics"), k) for r in recs])
            for k in ("J", "max_u_norm", "effort_tv")}  # fmt: skip
    feasible = np.array([bool(r.get("feasible")) for r in recs])
    best = best_of(records)
    has = all("effort_tv" in r["metrics"] for r in recs if isinstance(r.get("metrics"), dict))
    return Samples(cols["J"], cols["max_u_norm"], cols["effort_tv"], feasible, best, has)


def pareto_front(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points no other point beats in both x and y (smaller is better), by x
    ascending; NaN points are never on it."""
    idx = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    order = idx[np.lexsort((y[idx], x[idx]))]
    front, best_y = [], math.inf
    for i in order:
        if y[i] < best_y:
            front.append(i)
            best_y = y[i]
    return np.array(front, dtype=int)


def pareto_figure(samples: Mapping[tuple[str, str], Samples], methods: Sequence, path: Path,
                  seed_points: Mapping[str, tuple[float, float]]) -> Path:  # fmt: skip
    """Rows: the protocols; columns: J against max ||u|| and against effort_tv; every sample
    of each method's sweep (feasible ones solid), its front over the feasible ones as a line,
    and the seed's Table 2-2 points (J, max ||u||) on the ideal row."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(PROTOCOLS), len(AXES), figsize=(11, 8.5), squeeze=False)
    colors = dict(zip([m.key for m in methods], ["tab:blue", "tab:orange", "tab:green"],
                      strict=False))  # fmt: skip
    for r, (proto, _) in enumerate(PROTOCOLS):
        for c, (axis, label) in enumerate(AXES):
            ax = axes[r][c]
            for m in methods:
                s = samples.get((m.key, proto))
                if s is None:
                    continue
                x, y, f = s.column(axis), s.J, s.feasible
                col = colors[m.key]
                ax.scatter(x[~f], y[~f], s=3, color=col, alpha=0.08, linewidths=0)
                ax.scatter(x[f], y[f], s=4, color=col, alpha=0.35, linewidths=0,
                           label=f"{m.label} ({int(f.sum())} feasible)")  # fmt: skip
                fr = pareto_front(np.where(f, x, np.nan), y)
                if len(fr):
                    ax.step(x[fr], y[fr], where="post", color=col, linewidth=1.8)
                if proto == "ideal" and axis == "max_u_norm" and m.key in seed_points:
                    sj, su = seed_points[m.key]
                    ax.scatter([su], [sj], marker="*", s=180, color=col, edgecolors="black",
                               zorder=5, label=f"seed {m.label}")  # fmt: skip
            xs = [v for m in methods if (m.key, proto) in samples
                  for v in samples[m.key, proto].column(axis)]  # fmt: skip
            if any(math.isfinite(v) and v > 0 for v in xs):
                ax.set_xscale("log")
                ax.set_yscale("log")
            else:
                ax.text(0.5, 0.5, f"no sweep records with {axis}", ha="center",
                        transform=ax.transAxes)  # fmt: skip
            ax.set_xlabel(label)
            ax.set_ylabel("J (2-37), rad")
            ax.set_title(f"{proto} actuators and sensors: J against {axis}", fontsize=10)
            ax.grid(True, which="both", alpha=0.2)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, loc="upper right")
    fig.suptitle("Chapter 2 sweeps, every sample; lines: each method's Pareto front "
                 "(feasible: |u| <= [500, 150] N m)", fontsize=11)  # fmt: skip
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


@dataclass(frozen=True)
class Best:
    """A method's best feasible sample under one protocol."""

    method: str
    protocol: str
    J: float
    max_u_norm: float
    effort_tv: float
    samples: int
    feasible: int


def bests(samples: Mapping[tuple[str, str], Samples], methods: Sequence) -> list[Best]:
    out = []
    for proto, _ in PROTOCOLS:
        for m in methods:
            s = samples.get((m.key, proto))
            if s is None or s.best is None:
                continue
            b = s.best["metrics"]
            out.append(Best(m.key, proto, _num(b, "J"), _num(b, "max_u_norm"),
                            _num(b, "effort_tv"), len(s.J), int(s.feasible.sum())))  # fmt: skip
    return out


def ranking(rows: Sequence[Best], proto: str) -> list[str]:
    """The methods by their best J under `proto`, best first."""
    return [b.method for b in sorted((b for b in rows if b.protocol == proto), key=lambda b: b.J)]


def table(rows: Sequence[Best], labels: Mapping[str, str]) -> list[list[str]]:
    out = []
    for proto, _ in PROTOCOLS:
        order = ranking(rows, proto)
        for b in (b for b in rows if b.protocol == proto):
            out.append([proto, labels[b.method], fmt(b.J, 3), fmt(b.max_u_norm, 3),
                        fmt(b.effort_tv, 3), str(order.index(b.method) + 1),
                        f"{b.feasible:,} of {b.samples:,}"])  # fmt: skip
    return out


TABLE_HEADER = ["protocol", "method", "best J", "its max \\|\\|u\\|\\| (N m)",
                "its effort_tv (N m/s)", "rank by J", "feasible samples"]  # fmt: skip


def what_changed(rows: Sequence[Best], labels: Mapping[str, str]) -> str:
    """From the numbers: the ranking under each protocol, how much each method's best J and
    its effort_tv moved."""
    ideal, motor = ranking(rows, "ideal"), ranking(rows, "motor")
    if not ideal or not motor:
        return "The motor sweeps have not run yet."
    by = {(b.method, b.protocol): b for b in rows}
    both = [k for k in ideal if (k, "motor") in by]
    moves = ", ".join(f"{labels[k]} x{fmt(by[k, 'motor'].J / by[k, 'ideal'].J, 3)}" for k in both)
    tv = ", ".join(
        f"{labels[k]} x{fmt(by[k, 'motor'].effort_tv / by[k, 'ideal'].effort_tv, 3)}" for k in both
    )
    feas = ", ".join(
        f"{labels[k]} {pct(by[k, 'ideal'].feasible / by[k, 'ideal'].samples)} -> "
        f"{pct(by[k, 'motor'].feasible / by[k, 'motor'].samples)}"
        for k in both
    )
    order = "unchanged" if ideal == motor else "changed"
    fell = all(
        by[k, "motor"].feasible / by[k, "motor"].samples
        < by[k, "ideal"].feasible / by[k, "ideal"].samples
        for k in both
    )
    return (
        f"By best J the ranking is {' < '.join(labels[k] for k in ideal)} with ideal actuators "
        f"and {' < '.join(labels[k] for k in motor)} on the motor and encoder ({order}). Each "
        f"method's best J moved by {moves}; the total variation of its command by {tv}. The "
        f"share of samples that keep the effort bound moved by {feas}"
        + (
            ": the command, computed from differenced encoder readings, carries their noise "
            "times the gains, and most gains that tracked well now break the bound."
            if fell
            else "."
        )
    )


@dataclass(frozen=True)
class Section:
    """The report's effort section: its markdown lines, its figure, its terminal lines."""

    markdown: list[str]
    figures: list[Path]
    printed: list[str]


def section(sweeps: Path, folder: Path, methods: Sequence, rel: str) -> Section:
    """Read the ideal and motor sweeps of every method (sweeps/<sweep>{,_motor}/), draw
    folder/pareto.png (`rel`: its path as the markdown links it) and state the comparison."""
    samples = {}
    for proto, suffix in PROTOCOLS:
        for m in methods:
            s = read_samples(sweeps / f"{m.sweep}{suffix}")
            if s is not None:
                samples[m.key, proto] = s
    labels = {m.key: m.label for m in methods}
    seed = {m.key: (float(m.seed_J), float(m.seed_max_u)) for m in methods}
    fig = pareto_figure(samples, methods, folder / "pareto.png", seed)
    rows = bests(samples, methods)
    missing = [f"{m.sweep}{sfx}" for (p, sfx) in PROTOCOLS for m in methods
               if (m.key, p) not in samples]  # fmt: skip
    no_tv = [f"{m.sweep}{sfx}" for (p, sfx) in PROTOCOLS for m in methods
             if (m.key, p) in samples and not samples[m.key, p].has_effort]  # fmt: skip
    md = [
        "## Effort charged: ideal actuators against a motor and an encoder",
        "",
        "Every sample of each method's sweep: J against its largest ||u|| and against the total "
        "variation of its command per second (`effort_tv`), with each method's Pareto front over "
        "its feasible samples and the seed's Table 2-2 points (stars). The motor protocol is the "
        "same sweep (gains, ranges, seed, budget, constraint) on `ch2_sync_*_motor`: a 20 ms "
        "first-order lag saturating at [500, 150] N m and a 4,096-count encoder with q' by "
        "differences (docs/hardware.md).",
        "",
        f"![J against effort, every sweep sample]({rel})",
        "",
        *md_table(TABLE_HEADER, table(rows, labels)),
        "",
        what_changed(rows, labels),
    ]
    if missing:
        md += ["", "Not run yet: " + ", ".join(f"`{s}`" for s in missing) + "."]
    if no_tv:
        md += ["", "Records without `effort_tv` (made before it was a metric): "
               + ", ".join(f"`{s}`" for s in no_tv) + "."]  # fmt: skip
    printed = ["  effort: " + what_changed(rows, labels)]
    return Section(md, [fig], printed)
