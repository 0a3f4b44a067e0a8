"""Where each key of a scenario or sweep file is written: file and line of every key path.

Computed only when an error is reported (the file is composed again, not constructed), and
for a scenario that `extends` another, with the merge's rules: a child's key shadows its
parent's, and a child's list or whole-replaced value hides what the parent had below it.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import yaml

from mjsync.paths import extended

Located = dict[str, tuple[Path, int]]  # key path ("agents[0].q0") -> (file, 1-based line)

MAX_ENTRIES = 200_000  # key paths mapped per file (an alias bomb is walked once per node)
_PART = re.compile(r"\.|\[")


def _compose(text: str, loader: type[yaml.SafeLoader]) -> yaml.Node | None:
    try:
        return yaml.compose(text, Loader=loader)
    except (yaml.YAMLError, RecursionError):
        return None


def key_lines(root: yaml.Node | None, file: Path) -> tuple[Located, set[str]]:
    """(path -> (file, line), the paths whose values are not mappings) of a composed file."""
    out: Located = {}
    leaves: set[str] = set()
    seen: set[int] = set()
    stack: list[tuple[str, yaml.Node]] = [("", root)] if root is not None else []
    while stack and len(out) < MAX_ENTRIES:
        path, node = stack.pop()
        if id(node) in seen:  # an alias: mapped where its anchor is
            continue
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if not isinstance(k, yaml.ScalarNode):
                    continue
                sub = f"{path}.{k.value}" if path else str(k.value)
                out[sub] = (file, k.start_mark.line + 1)
                stack.append((sub, v))
                if not isinstance(v, yaml.MappingNode):
                    leaves.add(sub)
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                sub = f"{path}[{i}]"
                out[sub] = (file, v.start_mark.line + 1)
                stack.append((sub, v))
    return out, leaves


def merged_lines(
    file: Path,
    read: Callable[[Path], str],
    loader: type[yaml.SafeLoader],
    replaced_whole: frozenset[str],
    follow_extends: bool = True,
    _chain: tuple[Path, ...] = (),
) -> Located:
    """The key lines of `file` merged over those of the files it extends."""
    try:
        root = _compose(read(file), loader)
    except Exception:  # unreadable: no lines (the error that brought us here says why)
        return {}
    own, leaves = key_lines(root, file)
    base: Located = {}
    parent_ref = _extends(root) if follow_extends else None
    if parent_ref is not None:
        parent = extended(file, parent_ref)
        if parent.is_file() and parent.resolve() not in (*_chain, file.resolve()):
            base = merged_lines(
                parent, read, loader, replaced_whole, True, (*_chain, file.resolve())
            )
    hidden = tuple(p for p in leaves | (replaced_whole & own.keys()) if p != "extends")
    out = {p: v for p, v in base.items() if not _under(p, hidden)}
    out.update(own)
    return out


def _extends(root: yaml.Node | None) -> str | None:
    if isinstance(root, yaml.MappingNode):
        for k, v in root.value:
            if isinstance(k, yaml.ScalarNode) and k.value == "extends":
                return v.value if isinstance(v, yaml.ScalarNode) else None
    return None


def _under(path: str, roots: tuple[str, ...]) -> bool:
    return any(path.startswith(r) and path[len(r) : len(r) + 1] in (".", "[") for r in roots)


def line_of(path: str, lines: Located) -> tuple[Path, int] | None:
    """(file, line) of `path`, or of its nearest ancestor that is written (a missing key is
    reported where its mapping is); None when not even the top key is written."""
    if path in lines:
        return lines[path]
    cuts = [m.start() for m in _PART.finditer(path)]
    for c in reversed(cuts):
        if c and path[:c] in lines:
            return lines[path[:c]]
    return None
