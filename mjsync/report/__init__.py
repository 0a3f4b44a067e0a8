"""`mjsync report CHAPTER`: rerun a chapter's simulation study of the seed (Klotz 2015) and
write its comparison with the seed: `OUT/<chapter>.md` and the figures under `OUT/<chapter>/`.

    analysis.py  the numbers (chattering, residual error, settling, rankings): plain functions
    sweeps.py    what a gain sweep's folder says so far (read only)
    plots.py     stacked-panel figures (matplotlib, Agg, headless)
    text.py      numbers, tables, paths and the commit as the reports print them
    ch2.py       Chapter 2, Sec. 2.4: Table 2-2 and Figs. 2-2 .. 2-5
    beside.py    a user's law beside the seed's on the Sec. 2.4 experiment (ch2 --with)
    ships.py     Chapter 2, Sec. 2.5.2: Figs. 2-7, 2-8 and the ships' metrics
    auvs.py      Chapter 3, Sec. 3.4: Figs. 3-2 to 3-4 and the containment metrics
    ch4.py       Chapter 4, Sec. 4.2.2 and 4.5: the example, Table 4-3, Figs. 4-2, 4-4 to 4-6
    ch5.py       Chapter 5, Sec. 5.5 and 5.6: Table 5-2, the dwell time, Figs. 5-2 to 5-6

A chapter is an entry of `CHAPTERS`: its name, a title and the module whose
`build(out, sweeps) -> Built` writes it. A later chapter adds a module and one entry; the
modules are imported only when their chapter is built (matplotlib stays out of other commands).
"""

from __future__ import annotations

import importlib
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mjsync.names import unknown


def say(text: str) -> None:
    """A progress line on stderr while a report runs (its stdout is the summary)."""
    print(f"  {text}", file=sys.stderr, flush=True)


def run_scenario(loaded: Any) -> Any:
    """`mjsync.job.run` of a loaded scenario (no files, no recording), announced."""
    from mjsync.job import run

    say(f"running {loaded.spec.name} ({loaded.spec.time.duration:g} s simulated)")
    return run(loaded, None, record=False)


def run_packaged(name: str) -> Any:
    """run_scenario of the packaged scenario `name`."""
    from mjsync.paths import scenarios_dir
    from mjsync.scenario import load

    return run_scenario(load(scenarios_dir() / f"{name}.yaml"))


TOLERANCE = 0.10  # a value of the seed holds when ours is within this share of it


@dataclass(frozen=True)
class Claim:
    """One quantitative claim of the seed beside ours: `holds` is True or False, computed by
    the run (a value: within TOLERANCE of the seed's; a statement: our numbers satisfy it)."""

    where: str  # the seed's table, figure or section
    claim: str  # what the seed states
    seed: str
    ours: str
    holds: bool
    note: str = ""  # why it differs, where known (the chapter's report has the whole reading)


def value_claim(where: str, claim: str, seed: float, ours: float, unit: str = "",
                note: str = "", digits: int = 4) -> Claim:  # fmt: skip
    """A number of the seed: holds when |ours - seed| <= TOLERANCE |seed|."""
    from mjsync.report.text import fmt

    u = f" {unit}" if unit else ""
    ok = math.isfinite(ours) and abs(ours - seed) <= TOLERANCE * abs(seed)
    return Claim(where, claim, f"{fmt(seed, digits)}{u}", f"{fmt(ours, digits)}{u}", ok, note)


def bound_claim(where: str, claim: str, seed: str, value: float, unit: str,
                window: tuple[float, float], bound: float) -> Claim:  # fmt: skip
    """A result the seed states without a number, held to our bound: max `value` over the
    window at most `bound`."""
    from mjsync.report.text import fmt

    ours = f"max {fmt(value, 3)} {unit} over [{window[0]:g}, {window[1]:g}] s"
    return Claim(where, claim, seed, ours, value <= bound, f"holds: <= {bound:g} {unit}")


@dataclass(frozen=True)
class Built:
    """What a chapter's build wrote, the lines the command prints, and the seed's claims
    beside ours (for reports/index.md)."""

    files: list[Path]
    lines: list[str] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)

    @property
    def held(self) -> int:
        """How many of its claims hold."""
        return sum(c.holds for c in self.claims)


@dataclass(frozen=True)
class Chapter:
    name: str
    title: str
    module: str  # defines build(out: Path, sweeps: Path) -> Built
    compares_users: bool = False  # its build takes `extra`: a user's scenarios beside the seed's

    def build(self, out: Path, sweeps: Path, extra: Sequence[Path] = ()) -> Built:
        mod = importlib.import_module(self.module)
        return mod.build(out, sweeps, extra) if extra else mod.build(out, sweeps)


CHAPTERS: dict[str, Chapter] = {
    c.name: c
    for c in (
        Chapter(
            "ch2",
            "Chapter 2, Sec. 2.4: decentralized RISE vs. NN-adaptive [1] and sliding mode "
            "[2, Sec. IV] (Table 2-2, Figs. 2-2 to 2-5)",
            "mjsync.report.ch2",
            compares_users=True,
        ),
        Chapter(
            "ships",
            "Chapter 2, Sec. 2.5.2: formation control of four CyberShip II under decentralized "
            "RISE (Figs. 2-7, 2-8)",
            "mjsync.report.ships",
        ),
        Chapter(
            "auvs",
            "Chapter 3, Sec. 3.4: containment of five REMUS 100 AUVs by four leaders "
            "(Figs. 3-2 to 3-4)",
            "mjsync.report.auvs",
        ),
        Chapter(
            "ch4",
            "Chapter 4, Sec. 4.2.2 and 4.5: communication-delayed PD with self-delayed feedback "
            "(Table 4-3, Figs. 4-2, 4-4 to 4-6)",
            "mjsync.report.ch4",
        ),
        Chapter(
            "ch5",
            "Chapter 5, Sec. 5.5 and 5.6: trust and reputation weighted consensus with dwell "
            "time (Table 5-2, Figs. 5-2 to 5-6)",
            "mjsync.report.ch5",
        ),
    )
}


class UnknownChapter(ValueError):
    pass


def get_chapter(name: str) -> Chapter:
    """The registered chapter `name`; UnknownChapter (naming the known ones) otherwise."""
    try:
        return CHAPTERS[name]
    except KeyError:
        raise UnknownChapter(unknown("chapter", name, sorted(CHAPTERS))) from None


def generate(name: str, out: Path, sweeps: Path) -> Built:
    """Build chapter `name` into `out`, reading gain sweeps from `sweeps/<sweep name>/`."""
    return get_chapter(name).build(out, sweeps)
