"""Property: whatever one value of a valid scenario is turned into (a wrong type, a non-finite
or huge number, an empty or long or non-ASCII string, nesting, a missing or an unknown key),
loading it either succeeds or raises a one-line ScenarioError, never another exception."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mjsync.paths import scenarios_dir
from mjsync.scenario import ScenarioError, parse, read_scenario, resolve

BASES = ["ch2_sync_rise", "ch4_delay_arms_a", "ch4_example_a", "ch2_formation_ships",
         "ch3_containment_auvs"]  # fmt: skip
NASTY = [None, True, False, 0, -1, 1, 2**63, 10**400, 0.0, -0.0, 1e-320, 1e308, -1e308,
         math.inf, -math.inf, math.nan, "", "x" * 5000, "f1", "t", "1/0", "sin(t)", "\u00e9\u4e2d",
         "\x00", [], [[]], [1, 2], ["f1", "f2"], [None], {}, {"a": 1}, {"model": "ideal"},
         [[[[[[1]]]]]]]  # fmt: skip


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path into a YAML tree (mapping keys and list indices)."""
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _at(raw: Any, path: tuple) -> Any:
    """The node at `path`."""
    for key in path:
        raw = raw[key]
    return raw


def _mutated(raw: dict, path: tuple, value: Any) -> dict:
    """A copy of raw with the value at `path` replaced by `value` (DELETE: removed)."""
    out = copy.deepcopy(raw)
    parent = _at(out, path[:-1])
    if value is DELETE:
        del parent[path[-1]]
    else:
        parent[path[-1]] = copy.deepcopy(value)
    return out


DELETE = object()
RAWS = {name: read_scenario(scenarios_dir() / f"{name}.yaml") for name in BASES}
PATHS = {name: _paths(raw) for name, raw in RAWS.items()}


@st.composite
def mutated(draw) -> tuple[str, dict]:
    name = draw(st.sampled_from(BASES))
    path = draw(st.sampled_from(PATHS[name]))
    how = draw(st.sampled_from(["replace", "delete", "unknown key"]))
    if how == "unknown key":
        out = copy.deepcopy(RAWS[name])
        parent = _at(out, path[:-1])
        if isinstance(parent, dict):
            parent[draw(st.sampled_from(["tau", "zz", "model", "k", "\u00e9"]))] = 1
            return name, out
    if how == "delete":
        return name, _mutated(RAWS[name], path, DELETE)
    value = draw(st.sampled_from(NASTY) | st.floats() | st.integers() | st.text(max_size=20))
    return name, _mutated(RAWS[name], path, value)


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(mutated())
def test_a_mutated_scenario_loads_or_is_a_one_line_error(case: tuple[str, dict]) -> None:
    name, raw = case
    file = Path(f"{name}.yaml")
    try:
        resolve(parse(raw, file), file)
    except ScenarioError as e:
        assert "\n" not in str(e) and len(str(e)) < 1000, str(e)


@pytest.mark.parametrize("name", BASES)
def test_the_bases_load_unmutated(name: str) -> None:
    file = Path(f"{name}.yaml")
    resolve(parse(yaml.safe_load(yaml.safe_dump(RAWS[name])), file), file)


@pytest.mark.slow
@pytest.mark.parametrize("name", BASES)
def test_every_value_of_a_scenario_turned_into_every_nasty_value(name: str) -> None:
    """Exhaustive (slow, about 20 s a base): each key path of the base set to each NASTY value
    or deleted, ~5,000 files a base; `pytest -m slow tests/test_input_fuzz.py`."""
    file = Path(f"{name}.yaml")
    for path in PATHS[name]:
        for v in [*NASTY, DELETE]:
            raw = _mutated(RAWS[name], path, v)
            try:
                resolve(parse(raw, file), file)
            except ScenarioError as e:
                assert "\n" not in str(e) and len(str(e)) < 1000, (path, v, str(e))
