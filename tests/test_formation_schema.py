"""Scenario keys of formations and vehicles: offsets, generated slots, contacts, the vehicle
metrics; each bad input is one error naming the file, the key path and the reason."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from mjsync.paths import scenarios_dir
from mjsync.scenario import ScenarioError, load
from tests.conftest import DEFAULT, deep_update, error_line

SHIPS = scenarios_dir() / "ch2_formation_ships.yaml"
SCALE = scenarios_dir() / "scale_formation_ships_32.yaml"


def write(tmp_path: Path, base: Path, over: dict[str, Any], edit=None) -> Path:
    raw = deep_update(yaml.safe_load(base.read_text()), over)
    if edit is not None:
        edit(raw)
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return p


def first_offset(value: Any):
    def edit(raw: dict) -> None:
        raw["agents"][0]["offset"] = value

    return edit


def smc(raw: dict) -> None:
    raw["controller"] = {"type": "sliding_mode",
                         "gains": {"alpha": 1, "beta": 1, "K": 1, "beta_s": 1}}  # fmt: skip


@pytest.mark.parametrize(
    ("base", "over", "edit", "path", "reason"),
    [
        (SHIPS, {}, first_offset([1, 2]), "agents[0].offset", "needs 3 values (x, y, psi)"),
        (SHIPS, {}, first_offset([1, float("nan"), 0]), "agents[0].offset", "must be finite"),
        (SHIPS, {"controller": {"gains": {"k": [1, 2]}}}, None, "controller.gains",
         "k: needs one value or 3"),
        (SHIPS, {"controller": {"gains": {"k": [1, -2, 3]}}}, None, "controller.gains.k[1]",
         "greater than 0"),
        (DEFAULT, {"plant": {"contacts": True}}, None, "plant.contacts",
         "the two_link_arm plant has no hull geoms"),
        (SHIPS, {"metrics": {"foo": {"window": [0, 1]}}}, None, "metrics.foo",
         "unknown metric 'foo'"),
        (DEFAULT, {"checks": [{"metric": "min_separation", "min": 1}]}, None,
         "checks[0].metric", "unknown metric 'min_separation' (known for two_link_arm"),
        (SHIPS, {}, smc, "agents", "the sliding_mode controller has no formation error"),
        (SCALE, {"agents": {"offsets": None}}, None, "agents.q0", '"slot" needs agents.offsets'),
        (SCALE, {"agents": {"offsets": {"kind": "grid", "spacing": 3, "radius": None}}}, None,
         "agents.offsets.columns", "required for a grid"),
        (SCALE, {"agents": {"scatter": [1, 1]}}, None, "agents.scatter", "needs 3 values"),
        (SCALE, {"agents": {"scatter": 0.5}}, None, "agents.scatter", "valid list"),
        (SCALE, {"agents": {"q0": "slots"}}, None, "agents.q0", "'slot'"),
        (SCALE, {"agents": {"offsets": {"radius": float("inf")}}}, None, "agents.offsets.radius",
         "finite"),
        (SCALE, {"agents": {"offsets": {"columns": 3}}}, None, "agents.offsets.columns",
         "not a key of a circle"),
        (SCALE, {"leaders": [{"name": "L", "trajectory": {"expr": ["log(t)", "0", "0"]}}]}, None,
         "agents.q0", "the leader at t = 0"),
        (SHIPS, {"time": {"integrator": "RK4"}}, None, "time.integrator", "RK4's inner stages"),
        (SCALE, {"agents": {"offsets": {"kind": "circle", "radius": None}}}, None,
         "agents.offsets.radius", "required for a circle"),
    ],
)  # fmt: skip
def test_bad_formation_input(tmp_path, base, over, edit, path, reason) -> None:
    p = write(tmp_path, base, over, edit)
    with pytest.raises(ScenarioError) as err:
        load(p)
    line = str(err.value)
    assert error_line(line, p, path), line
    assert reason in line, line


def test_generated_slots_and_scatter(tmp_path) -> None:
    loaded = load(SCALE)
    off = np.array([loaded.offsets[i] for i in loaded.followers])
    assert np.allclose(np.linalg.norm(off[:, :2], axis=1), 13.0) and np.all(off[:, 2] == 0)
    qL0 = loaded.leaders["L"].sample(np.zeros(1))[0][0]
    jitter = np.array([loaded.q0[i] for i in loaded.followers]) - qL0 - off
    assert np.all(np.abs(jitter) <= [0.8, 0.8, 0.5]) and np.abs(jitter).max() > 0.4
    again = load(SCALE)
    assert all(np.array_equal(loaded.q0[i], again.q0[i]) for i in loaded.followers)
    other = load(SCALE, seed=8)
    assert not np.array_equal(other.q0["s1"], loaded.q0["s1"])
    layout = {"kind": "grid", "columns": 8, "spacing": 3.0, "behind": 2.0, "radius": None}
    grid = load(write(tmp_path, SCALE, {"agents": {"offsets": layout}}))
    g = np.array([grid.offsets[i] for i in grid.followers])
    assert g[0, 0] == -2.0 and g[8, 0] == -5.0 and g[0, 1] == 10.5 and g[7, 1] == -10.5


def test_contacts_flag_makes_hulls_collide() -> None:
    from mjsync.world import World

    plain = World(load(SHIPS))
    hit = World(load(scenarios_dir() / "ch2_formation_ships_contacts.yaml"))
    hull = [plain.model.geom(f"f1/{g}").id for g in ("hull_aft", "hull_bow")]
    assert np.all(plain.model.geom_contype[hull] == 0)
    assert np.all(hit.model.geom_contype[hull] == 1)
    assert np.all(hit.model.geom_contype[hit.model.geom("f1/deck").id] == 0)
