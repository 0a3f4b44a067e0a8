"""Text helpers shared by the chapters' reports: numbers as printed, markdown tables, paths
as shown, and the commit a report was written at."""

from __future__ import annotations

import math
import subprocess
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np


def fmt(v: Any, digits: int = 4) -> str:
    """A number as the report prints it: `digits` significant digits, lists bracketed."""
    if isinstance(v, list | tuple | np.ndarray):
        return "[" + ", ".join(fmt(x, digits) for x in v) + "]"
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    if isinstance(v, bool | int):
        return str(v)
    if isinstance(v, float | np.floating):
        return f"{float(v):.{digits}g}"
    return str(v)


def git_commit(root: Path) -> tuple[str | None, bool]:
    """(HEAD's hash, whether tracked files have uncommitted changes); (None, False) outside a
    git checkout or without git."""
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        if head.returncode != 0:
            return None, False
        st = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        return head.stdout.strip(), bool(st.stdout.strip())
    except (OSError, subprocess.SubprocessError):
        return None, False


def revision(commit: tuple[str | None, bool]) -> str:
    """A report's "commit ..." text from git_commit's (hash, dirty)."""
    head, dirty = commit
    if head is None:
        return "not in a git checkout"
    return f"`{head}`" + (" (with uncommitted changes in tracked files)" if dirty else "")


@cache
def this_commit() -> tuple[str | None, bool]:
    """git_commit of the checkout this package runs from, once per process: `mjsync report`
    asks before it writes anything, so that its own figures do not count as changes."""
    return git_commit(Path(__file__).resolve().parents[2])


def shown(path: Path) -> str:
    """A path relative to the working directory when it is below it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def columns(header: Sequence[str], rows: Sequence[Sequence[str]], indent: str = "  ") -> list[str]:
    """A table as the terminal prints it: each column as wide as its widest cell, columns
    separated by " | ", the header underlined."""
    widths = [max(len(str(r[k])) for r in [header, *rows]) for k in range(len(header))]

    def line(cells: Sequence[str]) -> str:
        return (
            indent
            + " | ".join(str(c).ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()
        )

    return [line(header), indent + "-+-".join("-" * w for w in widths), *(line(r) for r in rows)]


def embedded(figs: Sequence[Path]) -> list[str]:
    """Markdown lines showing each figure, its path relative to the report (folder/name)."""
    return [f"![{p.stem}]({p.parent.name}/{p.name})" for p in figs]


def write_markdown(path: Path, lines: Sequence[str]) -> Path:
    """Write a report's lines to `path` (its folder made)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))
    return path


def md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def pct(v: Any) -> str:
    """A fraction in [0, 1] as a percentage (3 significant digits; below 0.001 % as such)."""
    if isinstance(v, list | tuple | np.ndarray):
        return "[" + ", ".join(pct(x) for x in v) + "]"
    if v is None or math.isnan(v):
        return "n/a"
    return "< 0.001 %" if 100 * v < 1e-3 else f"{100 * v:.3g} %"
