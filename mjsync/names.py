"""'unknown x' messages with the closest known name, for misspelled names and keys."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

CUTOFF = 0.75  # difflib ratio of a suggestion ('duraton' ~ 'duration': 0.93; 'fd3' ~ 'fd1': 0.67)
LISTED = 8  # known names listed in full


def closest(name: str, known: Iterable[str]) -> str | None:
    """The known name closest to `name` (case aside), if one is close."""
    by_lower: dict[str, str] = {}
    for k in known:
        by_lower.setdefault(str(k).lower(), str(k))
    hit = difflib.get_close_matches(str(name).lower(), list(by_lower), n=1, cutoff=CUTOFF)
    return by_lower[hit[0]] if hit else None


def listing(names: Iterable[str], limit: int = LISTED) -> str:
    """'a, b, c', or the first `limit` and how many in all."""
    names = list(names)
    head = ", ".join(names[:limit])
    return head + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """ "did you mean 'x'? " when a known name is close, else ""."""
    hint = closest(name, known)
    return f"did you mean '{hint}'? " if hint else ""


def unknown(what: str, name: str, known: Iterable[str], label: str = "known") -> str:
    """ "unknown {what} 'name' (did you mean 'x'? {label}: a, b, ...)"."""
    known = list(known)
    return f"unknown {what} '{name}' ({did_you_mean(name, known)}{label}: {listing(known)})"
