"""`mjsync report` without a chapter: every chapter rebuilt in one run, then `OUT/index.md`,
a table per chapter of the seed's quantitative claims (each chapter's `Built.claims`) with
the seed's value, ours and whether it holds, every row computed by this run; the chapters'
reports and figures linked. Progress goes to stderr."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path

from mjsync import __version__
from mjsync.report import CHAPTERS, TOLERANCE, Built, Chapter, say
from mjsync.report.text import md_table, revision, this_commit

HEADER = ["where", "the seed's claim", "seed", "ours", "holds", "note"]


def build(out: Path, sweeps: Path, extra: Sequence[Path] = (),
          chapters: Mapping[str, Chapter] = CHAPTERS) -> Built:  # fmt: skip
    """Build every chapter into `out` (a user's `extra` scenarios beside the seed's where a
    chapter compares them), then write `out/index.md`."""
    built: dict[str, Built] = {}
    seconds: dict[str, float] = {}
    n = len(chapters)
    for k, c in enumerate(chapters.values(), 1):
        say(f"[{k}/{n}] {c.name}: {c.title}")
        t0 = time.perf_counter()
        built[c.name] = c.build(out, sweeps, extra if c.compares_users else ())
        seconds[c.name] = time.perf_counter() - t0
        b = built[c.name]
        say(f"[{k}/{n}] {c.name}: done in {seconds[c.name]:.0f} s, {b.held} of {len(b.claims)} "
            "claims hold")  # fmt: skip
    md = out / "index.md"
    md.write_text(render(out, chapters, built, seconds, this_commit()))
    claims = [x for b in built.values() for x in b.claims]
    held = sum(b.held for b in built.values())
    lines = [f"index: {held} of {len(claims)} of the seed's claims hold in this run"]
    for name, b in built.items():
        lines.append(f"  {name:<6} {b.held:>3} of {len(b.claims):>3}")
    lines.append(f"  wrote {md} (and each chapter's report)")
    files = [md, *(f for b in built.values() for f in b.files)]
    return Built(files, lines, claims)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render(out: Path, chapters: Mapping[str, Chapter], built: Mapping[str, Built],
           seconds: Mapping[str, float], commit: tuple[str | None, bool]) -> str:  # fmt: skip
    claims = [x for b in built.values() for x in b.claims]
    held = sum(b.held for b in built.values())
    lines = [
        "# mjsync: the seed's claims, reproduced",
        "",
        "Written by `mjsync report`: every chapter's simulation study of the seed (Klotz 2015) "
        "rerun in MuJoCo, and each quantitative claim beside ours, computed by this run.",
        "",
        f"- mjsync {__version__}, commit {revision(commit)}",
        f"- **{held} of {len(claims)} claims hold.** A value of the seed holds when ours is "
        f"within {100 * TOLERANCE:g} % of it; a statement (a ranking, a convergence, an "
        "instability) holds when our numbers satisfy it. Where the seed gives no number "
        "(the formation and containment results) the bound it is held to is in the note.",
        "- A claim that does not hold is a finding, with its cause in the chapter's report "
        "where we know it; nothing here is tuned to agree.",
        "",
        "| chapter | claims | hold | ran (s) |",
        "|---|---|---|---|",
    ]
    for name, b in built.items():
        lines.append(f"| [{name}]({name}.md) | {len(b.claims)} | "
                     f"{b.held} | {seconds[name]:.0f} |")  # fmt: skip
    for name, b in built.items():
        lines += ["", f"## {chapters[name].title}", "", f"Report: [{name}.md]({name}.md)", ""]
        rows = [[_cell(x.where), _cell(x.claim), _cell(x.seed), _cell(x.ours),
                 "yes" if x.holds else "**no**", _cell(x.note)] for x in b.claims]  # fmt: skip
        lines += md_table(HEADER, rows)
        figures = [f for f in b.files if f.suffix == ".png"]
        if figures:
            links = ", ".join(f"[{f.stem}]({f.relative_to(out).as_posix()})" for f in figures)
            lines += ["", f"Figures: {links}"]
    return "\n".join(lines) + "\n"
