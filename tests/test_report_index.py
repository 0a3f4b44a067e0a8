"""`mjsync report` without a chapter: every chapter rebuilt and index.md, the seed's claims
beside ours, each computed by this run (one full run here, about 90 s)."""

from __future__ import annotations

import contextlib
import io
import math
import re
from pathlib import Path

import pytest

from mjsync import cli
from mjsync.report import CHAPTERS, TOLERANCE, value_claim

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def index(tmp_path_factory: pytest.TempPathFactory) -> dict:
    out = tmp_path_factory.mktemp("index")
    so, se = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(so), contextlib.redirect_stderr(se):
        rc = cli.main(["report", "--out", str(out), "--sweeps", str(ROOT / "reports" / "sweeps")])
    md = (out / "index.md").read_text() if (out / "index.md").exists() else ""
    cells = [[c.strip() for c in re.split(r"(?<!\\)\|", ln.strip()[1:-1])]
             for ln in md.splitlines() if ln.startswith("| ")]  # fmt: skip
    rows = [c for c in cells if len(c) == 6 and c[0] != "where"]
    return {"rc": rc, "out": out, "md": md, "rows": rows, "stdout": so.getvalue(),
            "stderr": se.getvalue()}  # fmt: skip


def _rows(index: dict, where: str, claim: str = "") -> list[list[str]]:
    return [r for r in index["rows"] if r[0].startswith(where) and claim in r[1]]


def test_every_chapter_is_built_linked_and_its_progress_shown(index: dict) -> None:
    assert index["rc"] == 0
    n = len(CHAPTERS)
    for k, name in enumerate(CHAPTERS, 1):
        assert (index["out"] / f"{name}.md").is_file()
        assert f"[{name}]({name}.md)" in index["md"]
        assert f"[{k}/{n}] {name}: done in " in index["stderr"]
    for link in re.findall(r"\]\(([^)]+\.png)\)", index["md"]):
        assert (index["out"] / link).is_file(), link


@pytest.mark.parametrize(
    ("where", "claim", "count"),
    [
        ("Table 2-2", "J (2-37)", 3),
        ("Table 2-2", "max‖u‖", 4),  # three methods and the ranking by it
        ("Table 2-2", "ranked by J", 1),
        ("Fig. 2-", "", 4),
        ("Sec. 2.5.2", "formation", 2),
        ("Sec. 3.4", "", 2),
        ("Sec. 4.2.2, Fig. 4-2", "at tau = ", 6),
        ("Table 4-3", "J", 3),
        ("Sec. 4.5", "better than", 2),
        ("Sec. 4.5", "unstable from k", 1),
        ("Table 5-2", "with (5-6)", 3),
        ("Sec. 5.6", "larger than (5-6)'s by", 1),
        ("Sec. 5.5", "dwell time", 1),
        ("Sec. 5.5", "p_", 2),
    ],
)
def test_every_claim_the_issue_names_has_a_row(index: dict, where: str, claim: str,
                                               count: int) -> None:  # fmt: skip
    rows = _rows(index, where, claim)
    assert len(rows) == count, (where, claim, rows)
    assert all(r[4] in ("yes", "**no**") for r in rows)


def _number(cell: str) -> float:
    m = re.match(r"^\s*(-?[\d.]+(?:e[-+]?\d+)?)", cell)
    assert m, cell
    return float(m.group(1))


def test_a_values_verdict_is_the_stated_rule(index: dict) -> None:
    """Every row whose seed and ours are plain numbers: yes exactly when within TOLERANCE
    (the printed numbers are rounded: rows at the edge are skipped)."""
    checked = 0
    for r in index["rows"]:
        plain = r"^-?[\d.]+(?:e[-+]?\d+)?( (N m|%|s))?$"
        if not (re.match(plain, r[2]) and re.match(plain, r[3])):
            continue
        seed, ours = _number(r[2]), _number(r[3])
        gap = abs(ours - seed) / abs(seed)
        if abs(gap - TOLERANCE) < 2e-3:
            continue
        assert (r[4] == "yes") == (gap <= TOLERANCE), r
        checked += 1
    assert checked >= 20


def test_rows_are_the_chapters_numbers(index: dict) -> None:
    """The index repeats what the chapters' reports print: Table 5-2's J(160, 180) and the
    10.7 % of Sec. 5.6 as ch5 printed them, Table 2-2's J as ch2.md's table."""
    ch5 = (index["out"] / "ch5.md").read_text()
    j = _rows(index, "Table 5-2", "J(160, 180) with (5-6)")[0][3]
    assert f"| J(160, 180) | 4.3 | {j} |" in ch5
    pct = _rows(index, "Sec. 5.6", "larger than (5-6)'s by")[0][3]
    assert f"is {_number(pct):+.1f} % larger" in ch5
    ch2 = (index["out"] / "ch2.md").read_text()
    rise = _rows(index, "Table 2-2", "proposed RISE: J")[0][3]
    assert re.search(rf"\| proposed RISE \| 73\.4 \| [^|]+ \| 0\.0863 \| {re.escape(rise)} \|", ch2)


def test_the_summary_counts_the_rows(index: dict) -> None:
    held = sum(r[4] == "yes" for r in index["rows"])
    assert f"**{held} of {len(index['rows'])} claims hold.**" in index["md"]
    assert f"index: {held} of {len(index['rows'])} of the seed's claims hold" in index["stdout"]


def test_value_claim_rule() -> None:
    assert value_claim("T", "c", 10.0, 11.0).holds
    assert not value_claim("T", "c", 10.0, 11.01).holds
    assert not value_claim("T", "c", 10.0, math.nan).holds
    assert value_claim("T", "c", -2.0, -1.81).holds


def test_a_statements_verdict_is_its_inequality(index: dict) -> None:
    """Rows whose ours reads "x < y" or "x > y" (the orderings of Tables 4-3 and 5-2, Sec.
    5.6): yes exactly when the inequality holds for our numbers."""
    checked = 0
    for r in index["rows"]:
        m = re.fullmatch(r"(?:J )?(-?[\d.]+(?:e[-+]?\d+)?) ([<>]) (-?[\d.]+(?:e[-+]?\d+)?)", r[3])
        if not m:
            continue
        x, op, y = float(m.group(1)), m.group(2), float(m.group(3))
        assert (r[4] == "yes") == (x < y if op == "<" else x > y), r
        checked += 1
    assert checked >= 6
