"""`mjsync list [controllers|plants|channels|disturbances|metrics|scenarios]`: what this
install knows, one
line each: the name, a description and where it comes from (built-in, or the installed
distribution whose entry point provides it)."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from typing import Any

KINDS = ("controllers", "plants", "channels", "disturbances", "metrics", "scenarios")
Row = tuple[str, str, str]  # name, description, source


def _first_line(text: str | None) -> str:
    return (text or "").strip().split("\n")[0].strip()


_SENTENCE_END = re.compile(r"(?<!Sec)(?<!Fig)(?<!Figs)(?<!Eq)\.\s+(?=[A-Z])")


def _first_sentence(text: str) -> str:
    """Up to the first full stop that ends a sentence (not "Sec. 2.4", "Fig. 5-1")."""
    text = " ".join(text.strip().split("\n\n")[0].split())  # the first paragraph
    m = _SENTENCE_END.search(text)
    return text if m is None else text[: m.start() + 1]


def _rows(registry: Any, describe: Callable[[Any], str]) -> list[Row]:
    """A registry's entries: name, `describe(obj)` (empty for one that fails to load), source."""
    return [(e.name, describe(e.obj) if e.obj is not None else "", e.source)
            for e in registry.entries()]  # fmt: skip


def _description(obj: Any) -> str:
    return obj.description


def controllers() -> list[Row]:
    from mjsync.controllers import LAWS

    return _rows(LAWS, _description)


def _plant_doc(plant: object) -> str:
    """The first sentence of a plant's own docstring, else of its module's (the built-ins
    are one module each, documented there)."""
    cls = type(plant)
    own = cls.__doc__ if "__doc__" in vars(cls) else None
    mod = sys.modules.get(cls.__module__)
    return _first_sentence(own or (mod.__doc__ if mod else None) or "")


def plants() -> list[Row]:
    from mjsync.plants import PLANT_KINDS

    return _rows(PLANT_KINDS, _plant_doc)


def channels() -> list[Row]:
    from mjsync.channels import CHANNEL_MODELS

    return _rows(CHANNEL_MODELS, _description)


def disturbances() -> list[Row]:
    from mjsync.disturbances import DISTURBANCES

    return _rows(DISTURBANCES, _description)


def metric_descriptions() -> dict[str, str]:
    """Each metric's definition as mjsync.metrics' docstring states it (`name  definition`)."""
    from mjsync import metrics

    parts: dict[str, list[str]] = {}
    last = None
    for line in (metrics.__doc__ or "").splitlines():
        m = re.match(r"^    ([A-Za-z][A-Za-z0-9_]*)\s{2,}(\S.*)$", line)
        if m:
            last = m.group(1)
            parts[last] = [m.group(2)]
        elif last is not None and re.match(r"^\s{8,}\S", line):
            parts[last].append(line.strip())  # the definition goes on
        else:
            last = None
    return {k: "; ".join(re.split(r"\s{2,}", " ".join(v).strip())) for k, v in parts.items()}


def metric_rows() -> list[Row]:
    from mjsync.scenario import (
        CONTAINMENT_METRICS,
        FORMATION_METRICS,
        METRIC_NAMES,
        ON_REQUEST_METRICS,
    )

    desc = metric_descriptions()
    groups = (
        (METRIC_NAMES, "every run"),
        (FORMATION_METRICS, "vehicles"),
        (CONTAINMENT_METRICS, "the containment law"),
        (ON_REQUEST_METRICS, "on request"),
    )
    from mjsync.metric_base import METRIC_PLUGINS

    built = [(n, desc.get(n, ""), f"built-in, {who}") for names, who in groups for n in names]
    return built + _rows(METRIC_PLUGINS, _description)


def scenarios() -> list[Row]:
    import yaml

    from mjsync.paths import scenarios_dir

    rows = []
    for p in sorted(scenarios_dir().glob("*.yaml")):
        try:
            raw = yaml.safe_load(p.read_text()) or {}
        except yaml.YAMLError:
            raw = {}
        rows.append((p.stem, _first_sentence(str(raw.get("description", ""))), "packaged"))
    return rows


LISTS: dict[str, Callable[[], list[Row]]] = {
    "controllers": controllers, "plants": plants, "channels": channels,
    "disturbances": disturbances, "metrics": metric_rows, "scenarios": scenarios,
}  # fmt: skip


def lines(kinds: list[str]) -> list[str]:
    out = []
    for kind in kinds:
        rows = LISTS[kind]()
        out.append(f"{kind} ({len(rows)}):")
        w = max((len(r[0]) for r in rows), default=0)
        out += [f"  {name:<{w}}  {desc}  [{src}]" if desc else f"  {name:<{w}}  [{src}]"
                for name, desc, src in rows]  # fmt: skip
    return out
