"""The recording of agents moving in one frame (ships): moving network, labels, fading trails,
formation slots and the leader's path, read back from the file a short ship run writes."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import yaml
from rerun.chunk import RrdReader

from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.scenario import load
from tests.conftest import deep_update
from tests.test_record import _rerun_cli


@pytest.fixture(scope="module")
def ship_run(tmp_path_factory) -> tuple[Path, object]:
    tmp = tmp_path_factory.mktemp("ships")
    base = yaml.safe_load((scenarios_dir() / "ch2_formation_ships.yaml").read_text())
    raw = deep_update(base, {"time": {"duration": 2.0}, "record": {"rate_hz": 20, "every": 5}})
    raw["metrics"], raw["checks"] = {}, []
    f = tmp / "s.yaml"
    f.write_text(yaml.safe_dump(raw))
    rep = run(load(f), tmp / "out")
    return tmp / "out" / "recording.rrd", rep


def test_file_verifies(ship_run) -> None:
    path, _ = ship_run
    res = subprocess.run([*_rerun_cli(), "rrd", "verify", str(path)], capture_output=True,
                         text=True, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stdout + res.stderr


def test_moving_layers(ship_run) -> None:
    path, rep = ship_run
    chunks = list(RrdReader(path).stream().to_chunks())
    temporal: dict[str, int] = {}
    static = set()
    for c in chunks:
        if c.is_static:
            static.add(c.entity_path)
        else:
            temporal[c.entity_path] = temporal.get(c.entity_path, 0) + c.num_rows
    frames = len(rep.result.frames.t)
    for entity in (
        "/world/network/edges",
        "/world/network/pins",
        "/world/agents/f1/label",
        "/world/formation/slots",
        "/world/formation/gaps",
        "/world/leaders/L/label",
    ):
        assert temporal.get(entity) == frames, (entity, temporal.get(entity), frames)
    assert temporal["/world/trails"] == len(np.arange(0, rep.result.frames.t[-1] + 1e-9, 0.2))
    assert "/world/leaders/L/path" in static
    assert "/world/agents/f1/hull/hull_bow" in static  # the hull drawn from its MJCF geoms
    assert temporal["/world/agents/f1/hull"] == frames  # and posed every frame
    assert "/plots/error/f4/psi" in temporal
    assert "/plots/force_norm/f2" in temporal and "/plots/moment_norm/f3" in temporal


def test_blueprint_titles_the_formation_error(ship_run) -> None:
    path, _ = ship_run
    reader = RrdReader(path)
    titles = []
    for c in reader.stream(store=reader.blueprints()[0]).to_chunks():
        for col in c.to_record_batch().columns:
            if pa.types.is_list(col.type) and "error" in str(col):
                titles.append(str(col))
    assert any("formation error" in t for t in titles)
    assert not any("tracking error" in t for t in titles)
