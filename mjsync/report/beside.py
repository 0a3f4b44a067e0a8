"""A user's law beside the seed's in Chapter 2 (`mjsync report ch2 --with S.yaml`): each given
scenario must be the Sec. 2.4 experiment (plant, agents, leader, network, disturbances, time,
channels, hardware as in the report's RISE scenario) with another controller; it is run, its
numbers are computed as Table 2-2's (over the RISE scenario's windows), and the section adds a
table and `ch2/beside.png` (the largest error of every law, and each law's joint-1 effort)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mjsync.report import run_scenario
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.text import fmt, md_table, pct, shown
from mjsync.scenario import Loaded, ScenarioError, load

# the sections of a scenario that make the experiment (the controller, metrics, checks and
# recording may differ)
EXPERIMENT = (
    "time", "plant", "agents", "leaders", "network", "disturbance", "localization",
    "actuators", "sensors", "sensing", "comms", "seed",
)  # fmt: skip


@dataclass(frozen=True)
class UserRun:
    loaded: Loaded
    result: Any  # runner.Result
    numbers: Any  # ch2.MethodNumbers

    @property
    def label(self) -> str:
        return self.loaded.spec.controller.type


@dataclass(frozen=True)
class Section:
    markdown: list[str]
    figures: list[Path]
    printed: list[str]


def same_experiment(ref: Loaded, user: Loaded) -> None:
    """ScenarioError at the first section of `user` that differs from `ref`'s."""
    for key in EXPERIMENT:
        if _dumped(getattr(ref.spec, key)) != _dumped(getattr(user.spec, key)):
            raise ScenarioError(
                user.file, key, f"differs from the Chapter 2 experiment ({shown(ref.file)}): "
                "a law is compared on the same plant, network, disturbances and time"
            )  # fmt: skip


def _dumped(x: Any) -> Any:
    if isinstance(x, list):
        return [_dumped(v) for v in x]
    if isinstance(x, dict):
        return {k: _dumped(v) for k, v in x.items()}
    return x.model_dump(mode="json") if hasattr(x, "model_dump") else x


def load_users(paths: Sequence[Path], ref: Loaded) -> list[Loaded]:
    """Load each scenario and hold it to the experiment of `ref` (before anything runs)."""
    out = [load(p) for p in paths]
    for loaded in out:
        same_experiment(ref, loaded)
    return out


def run_users(
    users: Sequence[Loaded],
    windows: Mapping[str, tuple[float, float]],
    numbers_of: Callable[[Any, Mapping[str, tuple[float, float]]], Any],
) -> list[UserRun]:
    """Run each scenario and compute its numbers over the report's `windows`."""
    out = []
    for loaded in users:
        res = run_scenario(loaded).result
        out.append(UserRun(loaded, res, numbers_of(res, windows)))
    return out


HEADER = [
    "law", "controller", "scenario", "J", "J / J(RISE)", "max‖u‖ (N m)",
    "max\\|u\\| per joint (N m)", "within \\|u\\| ≤ [500, 150]", "power > 25 Hz",
    "settles ≤ 0.1 rad at (s)", "residual RMS (rad)",
]  # fmt: skip


def _row(label: str, ctl: str, scen: str, n: Any, j_rise: float) -> list[str]:
    within = "yes" if max(n.bound_use) <= 1.0 else "**no**"
    return [
        label, f"`{ctl}`", scen, fmt(n.J), fmt(n.J / j_rise, 3), fmt(n.max_u_norm),
        fmt(n.max_abs_u), within, pct(float(np.mean(n.hf_fraction))), fmt(n.settling_time, 3),
        fmt(n.residual_rms, 3),
    ]  # fmt: skip


def section(seed_runs: Sequence[Any], numbers: Mapping[str, Any], users: Sequence[UserRun],
            folder: Path, rel: str) -> Section:  # fmt: skip
    """The markdown, the figure `folder/beside.png` (linked as `rel`) and the printed lines."""
    j_rise = numbers["rise"].J
    rows = [
        _row(f"{r.method.ref} {r.method.label}", r.loaded.spec.controller.type,
             f"`{shown(r.loaded.file)}`", numbers[r.method.key], j_rise)
        for r in seed_runs
    ]  # fmt: skip
    rows += [_row(u.loaded.spec.name, u.label, f"`{shown(u.loaded.file)}`", u.numbers, j_rise)
             for u in users]  # fmt: skip
    fig = figure(seed_runs, users, folder / "beside.png")
    w = seed_runs[0].loaded.windows
    md = [
        "## Your laws beside the seed's",
        "",
        "Scenarios given with `--with`, each the experiment above with its own controller, "
        "measured as Table 2-2 is (J over "
        f"[{w['J'][0]:g}, {w['J'][1]:g}] s, efforts over [{w['max_u_norm'][0]:g}, "
        f"{w['max_u_norm'][1]:g}] s; power above 25 Hz as in Reading the figures, the mean "
        "over joints).",
        "",
        *md_table(HEADER, rows),
        "",
        f"![Every law's largest error, and each law's joint-1 effort]({rel})",
        "",
    ]
    printed = [
        f"  beside: {u.label} J = {fmt(u.numbers.J)} ({fmt(u.numbers.J / j_rise, 3)} x RISE), "
        f"max‖u‖ {fmt(u.numbers.max_u_norm)} N m" for u in users
    ]  # fmt: skip
    return Section(md, [fig], printed)


def figure(seed_runs: Sequence[Any], users: Sequence[UserRun], path: Path) -> Path:
    """(a) max_i ||q_L - q_i|| of every law, log scale; then RISE's and each user law's
    joint-1 effort, every follower (clipped before the effort window, the bound drawn)."""
    rise = next(r for r in seed_runs if r.method.key == "rise")
    t = rise.result.t
    laws = [(f"{r.method.ref} {r.method.label}", r.result) for r in seed_runs]
    laws += [(u.loaded.spec.name, u.result) for u in users]
    worst = np.stack([np.linalg.norm(res.error, axis=2).max(axis=1) for _, res in laws], axis=1)
    panels = [Panel("(a) every law: max_i ‖q_L − q_i‖, log scale", t, worst,
                    [name for name, _ in laws], log=True, ylabel="rad")]  # fmt: skip
    bounds = rise.loaded.effort_bound()
    bound = () if bounds is None else (float(bounds[0]), -float(bounds[0]))
    start = rise.loaded.windows["max_abs_u"][0]
    for k, (name, res) in enumerate([("proposed RISE", rise.result), *laws[len(seed_runs) :]]):
        panels.append(Panel(f"({chr(ord('b') + k)}) {name}: u_i,1", res.t, res.u[:, :, 0],
                            res.agents, clip_before=start, hlines=bound, ylabel="N m"))  # fmt: skip
    return panel_figure(
        path, panels, suptitle="Chapter 2 experiment: your laws beside the seed's (mjsync)",
        ylabel="", unit="N m", mark_t=start, t_end=rise.loaded.spec.time.duration,
    )  # fmt: skip
