"""Shared fixtures: the packaged scenarios and variants of them written to tmp files."""

from __future__ import annotations

import copy
import os
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

import tests.plugins  # noqa: F401  (puts the example package examples/consensus_pd on the path)
from mjsync.paths import scenarios_dir

# dm_control picks a renderer at import; tests never render, and there is no display in CI.
os.environ.setdefault("MUJOCO_GL", "egl")

DEFAULT = scenarios_dir() / "ch2_sync_rise.yaml"

# Overrides that shorten the default scenario to 1 s (windows moved inside it, no checks).
SHORT_METRICS = {
    "J": {"window": [0.5, 1.0]},
    "max_u_norm": {"window": [0.2, 1.0]},
    "max_abs_u": {"window": [0.2, 1.0]},
    "final_tracking_error": {"window": [0.9, 1.0]},
}
SHORT = {"time": {"duration": 1.0}, "metrics": SHORT_METRICS, "checks": []}


def deep_update(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and v and isinstance(out.get(k), dict):  # {} replaces
            out[k] = deep_update(out[k], v)
        else:
            out[k] = v
    return out


@pytest.fixture
def variant(tmp_path: Path):
    """variant(overrides, name=...) -> path of a copy of the default scenario with overrides."""

    def make(overrides: dict[str, Any] | None = None, name: str = "variant.yaml") -> Path:
        raw = yaml.safe_load(DEFAULT.read_text())
        raw = deep_update(raw, overrides or {})
        p = tmp_path / name
        p.write_text(yaml.safe_dump(raw, sort_keys=False))
        return p

    return make


def error_line(text: str, file: Path | str, path: str, prefix: str = "") -> bool:
    """`text` is one line `prefix file:N: path: ...`, N a line of `file`."""
    m = re.match(rf"{re.escape(prefix)}{re.escape(str(file))}:(\d+): {re.escape(path)}: ", text)
    n_lines = len(Path(file).read_text().splitlines())
    return "\n" not in text.rstrip("\n") and m is not None and 1 <= int(m[1]) <= n_lines
