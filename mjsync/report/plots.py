"""Stacked-panel figures of per-agent time series, like the seed's: one panel per method
sharing the time axis, one line per follower, a legend, units on the axes.

Uses matplotlib's object API with the Agg canvas (no pyplot, no global backend, no display).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Panel:
    title: str
    t: np.ndarray  # (N,)
    y: np.ndarray  # (N, n_lines)
    labels: Sequence[str]
    clip_before: float | None = None  # y-limits from samples at t >= this (the rest clipped)
    zoom: tuple[float, float] | None = None  # this time window beside the panel, sample by sample
    log: bool = False  # |y| on a log scale (residuals next to a large transient)
    hlines: tuple[float, ...] = ()  # horizontal reference lines, e.g. an effort bound
    ylabel: str | None = None  # this panel's own y label (else the figure's)


# the followers' lines: colour and style both differ, so overlapping lines stay apart
STYLES = ("-", "--", "-.", ":")


def panel_figure(
    path: Path,
    panels: Sequence[Panel],
    *,
    suptitle: str,
    ylabel: str,
    xlabel: str = "t (s)",
    unit: str = "",
    mark_t: float | None = None,
    dpi: int = 110,
    sharey: bool = False,
    t_end: float | None = None,
) -> Path:
    """Write a PNG of `panels` stacked top to bottom (shared time axis). A panel with
    `clip_before` gets y-limits from its samples at t >= clip_before and a note of the clipped
    peak (in `unit`); a panel with `zoom` gets that time window drawn beside it, its samples
    marked (switching from one control step to the next shows there); `mark_t` draws a
    dotted vertical line (e.g. where an effort window starts). `sharey`: the linear panels
    share one y range (the methods compared on one scale); the time axis ends at `t_end`
    (default: the last sample)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    zoomed = any(p.zoom is not None for p in panels)
    fig = Figure(figsize=(10.0 if zoomed else 8.0, 2.6 * len(panels) + 0.9), layout="constrained")
    FigureCanvasAgg(fig)
    if zoomed:
        grid = fig.subplots(
            len(panels), 2, sharex="col", squeeze=False, gridspec_kw={"width_ratios": [4, 1]}
        )
        axes, zooms = grid[:, 0], list(grid[:, 1])
    else:
        axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
        zooms = [None] * len(panels)
    limits = []
    for ax, zax, p in zip(axes, zooms, panels, strict=True):
        note = ""
        for k, label in enumerate(p.labels):
            y = np.abs(p.y[:, k]) if p.log else p.y[:, k]
            ax.plot(p.t, y, lw=0.7, ls=STYLES[k % len(STYLES)], label=label)
        for h in p.hlines:
            ax.axhline(h, color="0.35", lw=0.8, ls="--")
        ax.set_ylabel(p.ylabel or ylabel)
        ax.grid(True, lw=0.3, alpha=0.6)
        if p.log:
            ax.set_yscale("log")
        keep = p.t >= (p.clip_before if p.clip_before is not None else np.inf) - 1e-9
        if p.clip_before is not None and keep.any() and not p.log:
            lo, hi = float(p.y[keep].min()), float(p.y[keep].max())
            lo, hi = min([lo, *p.hlines]), max([hi, *p.hlines])
            pad = 0.08 * (hi - lo if hi > lo else 1.0)
            ax.set_ylim(lo - pad, hi + pad)
            peak = float(np.abs(p.y[~keep]).max()) if (~keep).any() else 0.0
            if peak > max(abs(lo), abs(hi)) + pad:
                note = f"  [t < {p.clip_before:g} s clipped: peak {f'{peak:.4g} {unit}'.strip()}]"
        if not p.log:
            limits.append(ax.get_ylim())
        ax.set_title(p.title + note, loc="left", fontsize=10)
        if zax is not None:
            _zoom(zax, p)
        if mark_t is not None:
            ax.axvline(mark_t, color="0.4", lw=0.6, ls=":")
        ax.legend(loc="upper right", ncol=len(p.labels), fontsize=7, framealpha=0.85)
    if sharey and limits:
        lo, hi = min(a for a, _ in limits), max(b for _, b in limits)
        for ax, p in zip(axes, panels, strict=True):
            if not p.log:
                ax.set_ylim(lo, hi)
    if zoomed:
        zooms[-1].set_xlabel(xlabel)
    axes[-1].set_xlabel(xlabel)
    end = float(panels[0].t[-1]) if t_end is None else float(t_end)
    axes[-1].set_xlim(float(panels[0].t[0]), end)
    fig.suptitle(suptitle, fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path


def _zoom(ax: Any, p: Panel) -> None:
    """A panel's zoom window beside it, every sample marked."""
    if p.zoom is None:
        ax.set_axis_off()
        return
    z0, z1 = p.zoom
    m = (p.t >= z0 - 1e-9) & (p.t <= z1 + 1e-9)
    for k in range(p.y.shape[1]):
        ax.plot(p.t[m], p.y[m, k], lw=0.6, marker=".", ms=2)
    ax.set_xlim(z0, z1)
    ax.set_title(f"zoom {z0:g} to {z1:g} s", fontsize=8, loc="left")
    ax.tick_params(labelsize=7)
    ax.grid(True, lw=0.3, alpha=0.6)
