"""docs/reproduction.md and the scenarios agree: every packaged scenario that states an
assumption is named there, and every scenario it names exists."""

from __future__ import annotations

import re
from pathlib import Path

from mjsync.paths import scenarios_dir

DOC = Path(__file__).resolve().parents[1] / "docs" / "reproduction.md"
# "assumed" as our choice, not the seed's numbered Assumptions (2.5, 3.5, 5.1)
STATES = re.compile(r"\bassum(?:ed|e|ption)\b(?! [0-9])", re.I)


def _named(text: str) -> set[str]:
    """Scenario names in backticks, `{a,b}` and `*` patterns expanded over the packaged ones."""
    names = {p.stem for p in scenarios_dir().glob("*.yaml")}
    out: set[str] = set()
    for token in re.findall(r"`([A-Za-z0-9_{},*]+)`", text):
        m = re.fullmatch(r"([A-Za-z0-9_]*)\{([^}]*)\}([A-Za-z0-9_]*)", token)
        candidates = [m.group(1) + x + m.group(3) for x in m.group(2).split(",")] if m else [token]
        for c in candidates:
            if "*" in c:
                out |= {n for n in names if re.fullmatch(c.replace("*", ".*"), n)}
            elif c.startswith(("ch", "scale_")):
                out.add(c)
    return out


def test_every_scenario_that_assumes_something_is_in_the_notes() -> None:
    named = _named(DOC.read_text())
    stating = sorted(p.stem for p in scenarios_dir().glob("*.yaml") if STATES.search(p.read_text()))
    assert len(stating) >= 5
    missing = [s for s in stating if s not in named]
    assert not missing, f"scenarios stating assumptions that {DOC.name} does not name: {missing}"


def test_every_scenario_the_notes_name_exists() -> None:
    known = {p.stem for p in scenarios_dir().glob("*.yaml")}
    unknown = sorted(n for n in _named(DOC.read_text()) if n not in known)
    assert not unknown, f"{DOC.name} names scenarios that do not exist: {unknown}"
