"""Errors carry the line where their key is written, in the file that writes it."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from mjsync.lines import key_lines
from mjsync.scenario import ScenarioError, load
from mjsync.sweep import load_sweep
from tests.conftest import DEFAULT


def _line_of(file: Path, text: str) -> int:
    """1-based line of the first line of `file` that contains `text`."""
    return next(k for k, ln in enumerate(file.read_text().splitlines(), 1) if text in ln)


def _error(file: Path) -> ScenarioError:
    with pytest.raises(ScenarioError) as err:
        load(file)
    return err.value


def test_a_bad_value_is_reported_on_its_line(tmp_path) -> None:
    p = tmp_path / "s.yaml"
    p.write_text(DEFAULT.read_text().replace("duration: 10.0", "duration: -1"))
    err = _error(p)
    assert (err.file, err.path, err.line) == (str(p), "time.duration", _line_of(p, "duration: -1"))
    assert str(err).startswith(f"{p}:{err.line}: time.duration: ")


def test_a_missing_key_is_reported_where_its_mapping_is(tmp_path) -> None:
    p = tmp_path / "s.yaml"
    p.write_text(DEFAULT.read_text().replace("duration: 10.0, ", ""))
    err = _error(p)
    assert err.path == "time.duration" and err.reason == "required key missing"
    assert err.line == _line_of(p, "time:")


def _family(tmp_path: Path, child_text: str) -> tuple[Path, Path]:
    """(parent, child): the default scenario, and a variant of it with `child_text`."""
    parent, child = tmp_path / "parent.yaml", tmp_path / "child.yaml"
    parent.write_text(DEFAULT.read_text())
    child.write_text("extends: parent.yaml\n" + child_text)
    return parent, child


def test_a_variant_names_the_file_that_writes_the_key(tmp_path) -> None:
    parent, child = _family(tmp_path, "\ntime: {dt: 0.0}\n")
    err = _error(child)  # the child's key
    assert (err.file, err.path, err.line) == (str(child), "time.dt", 3)
    child.write_text("extends: parent.yaml\nseed: 3\n")
    parent.write_text(parent.read_text().replace("duration: 10.0", "duration: -1"))
    err = _error(child)  # the parent's key, untouched by the child
    assert err.file == str(tmp_path / "parent.yaml") and err.path == "time.duration"
    assert err.line == _line_of(parent, "duration: -1")


def test_a_list_the_variant_replaces_hides_the_parents_lines(tmp_path) -> None:
    parent = tmp_path / "parent.yaml"
    parent.write_text(DEFAULT.read_text())
    child = tmp_path / "child.yaml"
    child.write_text("extends: parent.yaml\nnetwork:\n  edges:\n    - [f1, f1]\n")
    err = _error(child)
    assert (err.file, err.path, err.line) == (str(child), "network.edges[0]", 4)


def test_an_invalid_yaml_file_reports_its_line(tmp_path) -> None:
    p = tmp_path / "s.yaml"
    p.write_text("name: x\nseed: 1\nseed: 2\n")
    err = _error(p)
    assert err.line == 3 and err.reason == "invalid YAML (column 1): duplicate key 'seed'"


def test_a_sweep_file_reports_its_lines(tmp_path) -> None:
    p = tmp_path / "w.yaml"
    p.write_text(
        f"schema_version: 1\nname: w\nbase: {DEFAULT}\nseed: 1\nsampler: random\n"
        "budget: 2\ncost: J\ngains:\n  k: {low: 1, hihg: 2}\n"
    )
    with pytest.raises(ScenarioError) as err:
        load_sweep(p)
    assert (err.value.path, err.value.line) == ("gains.k.hihg", 9)


def test_locating_an_alias_bomb_walks_each_node_once(tmp_path) -> None:
    rows = ["a0: &a0 [1, 2]"] + [f"a{k}: &a{k} [*a{k - 1}, *a{k - 1}]" for k in range(1, 40)]
    text = "\n".join(rows) + "\n"
    lines, _ = key_lines(yaml.compose(text, Loader=yaml.SafeLoader), Path("bomb.yaml"))
    assert len(lines) < 200  # 2^40 paths if every alias were walked again
    p = tmp_path / "bomb.yaml"
    p.write_text(text)
    assert "\n" not in str(_error(p))
