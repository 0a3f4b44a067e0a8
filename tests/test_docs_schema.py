"""docs/scenario.md's key table and the schema are one: every key of the schema has a row,
every row names a key of the schema, and a scalar default is the code's."""

from __future__ import annotations

import math
import re
import typing
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from mjsync.channels import ChannelSpec
from mjsync.scenario import Scenario, members

DOC = Path(__file__).resolve().parents[1] / "docs" / "scenario.md"
BEFORE_SCHEMA = {"extends"}  # read and merged before the schema sees the file
OPEN = ("agents[].params", "agents.params", "controller.gains", "controller.per_agent")
_KEY = re.compile(r"`([^`]+)`")


def _model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def schema_keys(model: type[BaseModel] = Scenario, prefix: str = "") -> dict[str, Any]:
    """Key path (the doc's notation: `[]` for list items, `<name>` for mapping keys) -> field."""
    out: dict[str, Any] = {}
    for name, f in model.model_fields.items():
        path = prefix + (f.alias or name)
        out[path] = f
        if path in OPEN:
            continue
        for tp in members(f.annotation):
            origin, args = typing.get_origin(tp), typing.get_args(tp)
            if _model(tp) and not issubclass(tp, ChannelSpec):  # channels: their own table
                out |= schema_keys(tp, path + ".")
            elif origin is list and args and _model(args[0]):
                out |= schema_keys(args[0], path + "[].")
            elif origin is dict and len(args) == 2 and _model(args[1]):
                out |= schema_keys(args[1], path + ".<name>.")
    return out


def doc_rows() -> dict[str, tuple[str, str]]:
    """Key path -> (type cell, default cell) of the key table (a row may name several keys:
    `a.x`, `.y`)."""
    rows: dict[str, tuple[str, str]] = {}
    for line in DOC.read_text().splitlines():
        cells = [c.strip() for c in line.split("|")[1:-1]]
        if len(cells) < 4 or not cells[0].startswith("`") or "(" in cells[0]:
            continue
        keys = _KEY.findall(cells[0])
        first = keys[0]
        for k in keys:
            if k.startswith("."):
                k = first.rsplit(".", 1)[0] + k
            rows[re.sub(r"<[^>]+>", "<name>", k)] = (cells[1], cells[2])
    return rows


def documented(key: str, rows: dict[str, tuple[str, str]]) -> bool:
    """A row of its own, rows below it (a mapping's keys), or a mention in its parent's row."""
    if key in rows or f"{key}[]" in rows:
        return True
    if any(r.startswith((f"{key}.", f"{key}[]")) for r in rows):
        return True
    parent, _, last = key.rpartition(".")
    row = rows.get(parent) or rows.get(parent.removesuffix("[]"))
    return row is not None and re.search(rf"\b{re.escape(last)}\b", row[0]) is not None


def _shown(default: Any) -> list[str]:
    if isinstance(default, bool):
        return [str(default).lower()]
    if isinstance(default, str):
        return [f"`{default}`", '`""`'] if default == "" else [f"`{default}`"]
    return []


def test_every_schema_key_has_a_row_and_every_row_a_key() -> None:
    schema, rows = schema_keys(), doc_rows()
    undocumented = sorted(k for k in schema if not documented(k, rows))
    known = schema.keys() | BEFORE_SCHEMA
    stale = sorted(k for k in rows if k not in known and k.removesuffix("[]") not in known)
    assert not undocumented, f"keys of the schema missing from {DOC.name}: {undocumented}"
    assert not stale, f"rows of {DOC.name} naming no key of the schema: {stale}"


def test_scalar_defaults_are_the_codes() -> None:
    rows, wrong = doc_rows(), []
    for key, f in schema_keys().items():
        d = f.default
        if d is PydanticUndefined or d is None or key not in rows:
            continue
        cell = rows[key][1]
        if isinstance(d, bool | str):
            ok = any(s in cell for s in _shown(d))
        elif isinstance(d, int | float):
            nums = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", cell)]
            ok = any(math.isclose(float(d), x) for x in nums)
        else:
            continue
        if not ok:
            wrong.append(f"{key}: code {d!r}, doc {cell!r}")
    assert not wrong, wrong


# ---------------------------------------------------------------- the generated JSON Schema
SCHEMA_FILE = DOC.with_name("scenario.schema.json")


def json_keys(schema: dict[str, Any]) -> dict[str, tuple[Any, Any]]:
    """Key path -> (default, description) of every property, $refs followed (a form that does
    not change with pydantic's way of writing unions)."""
    import json

    defs = schema.get("$defs", {})
    out: dict[str, tuple[Any, Any]] = {}

    def walk(node: Any, path: str, seen: frozenset[str]) -> None:
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str):
                name = ref.rsplit("/", 1)[-1]
                if name not in seen:
                    walk(defs[name], path, seen | {name})
            for key, sub in (node.get("properties") or {}).items():
                p = f"{path}.{key}" if path else key
                out[p] = (json.dumps(sub.get("default"), sort_keys=True), sub.get("description"))
                walk(sub, p, seen)
            for key in ("anyOf", "oneOf", "allOf", "prefixItems"):
                for sub in node.get(key) or []:
                    walk(sub, path, seen)
            for key in ("items", "additionalProperties"):
                if isinstance(node.get(key), dict):
                    walk(node[key], path + ("[]" if key == "items" else ".<name>"), seen)

    walk(schema, "", frozenset())
    return out


def test_the_json_schema_in_the_docs_is_the_schemas() -> None:
    """docs/scenario.schema.json is `mjsync schema`'s output, to the byte under the pydantic
    that wrote it (its $comment says which); under another, key for key with defaults and
    descriptions. Regenerate it with `mjsync schema > docs/scenario.schema.json`."""
    import json

    import pydantic

    from mjsync.scenario import json_schema

    text, now_text = SCHEMA_FILE.read_text(), json_schema()
    if f"(pydantic {pydantic.VERSION})" in json.loads(text)["$comment"]:
        assert text == now_text, f"{SCHEMA_FILE.name} is not `mjsync schema`'s output"
    committed, now = json_keys(json.loads(text)), json_keys(json.loads(now_text))
    assert len(now) > 100
    drift = sorted(k for k in committed.keys() | now.keys() if committed.get(k) != now.get(k))
    assert not drift, f"{SCHEMA_FILE.name} drifted from the schema at {drift[:10]}"


def test_every_packaged_scenario_and_example_meets_the_json_schema() -> None:
    """What an editor with the schema would say of the files mjsync ships: nothing."""
    import json

    import yaml

    jsonschema = pytest.importorskip("jsonschema")
    from mjsync.paths import scenarios_dir

    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA_FILE.read_text()))
    root = DOC.parents[1]
    files = [*scenarios_dir().glob("*.yaml"), *(root / "examples").glob("*/scenarios/ch2_*.yaml")]
    assert len(files) > 20
    for f in files:
        errors = [e.message for e in validator.iter_errors(yaml.safe_load(f.read_text()))]
        assert not errors, (f.name, errors[:3])
    bad = {"schema_version": 1, "name": "x", "time": {"duraton": 1}}
    assert list(validator.iter_errors(bad))  # it can fail: a typo, missing keys
