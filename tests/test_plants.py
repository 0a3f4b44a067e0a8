"""Every plant kind, as the loop uses it: the compiled loop reads and actuates each agent
exactly as the plant's `read` and `actuate` say (suite_test style: every registered plant)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync.paths import scenarios_dir
from mjsync.plants import PLANTS
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import DEFAULT, SHORT, deep_update

# a scenario per plant kind (the Chapter 2 network for the arm)
SCENARIOS = {
    "two_link_arm": DEFAULT,
    "cybership2": scenarios_dir() / "ch2_formation_ships.yaml",
    "remus100": Path(__file__).parent / "data" / "auv_rise.yaml",  # until Chapter 3's scenario
    "point_mass": scenarios_dir() / "ch4_example_a.yaml",
    "unit_coriolis": Path(__file__).parent / "data" / "unit_coriolis_pd.yaml",  # until Ch. 5's
}


def test_every_plant_has_a_scenario() -> None:
    assert set(SCENARIOS) == set(PLANTS)


@pytest.mark.parametrize("kind", sorted(PLANTS))
def test_loop_reads_and_actuates_as_the_plant_says(kind: str, tmp_path) -> None:
    raw = deep_update(yaml.safe_load(SCENARIOS[kind].read_text()), SHORT)
    raw["metrics"] = SHORT["metrics"]  # the short run's windows only
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(raw))
    runner = Runner(load(p))
    plant, d = runner.loaded.plant, runner.datas[0]
    rng = np.random.default_rng(5)
    d.qpos[:] = rng.uniform(-1, 1, d.qpos.shape)
    d.qvel[:] = rng.uniform(-1, 1, d.qvel.shape)
    runner.control_step(0.0)
    X = runner._net.X[0]
    m = plant.m
    for i, slot in enumerate(runner.world.agents):
        q, qd = plant.read(d, slot)
        assert np.array_equal(X[i, :m], q) and np.array_equal(X[i, m : 2 * m], qd)
    # the loop applies u through the same actuators as Plant.actuate
    run = Runner(load(p))
    res = run.run()[0]
    ref = Runner(load(p))
    dr = ref.datas[0]
    for i, slot in enumerate(ref.world.agents):
        plant.actuate(dr, slot, res.u[-1, i])
    assert np.array_equal(dr.ctrl, run.datas[0].ctrl)
    assert np.abs(res.u).max() > 0  # the plant moved under the law
