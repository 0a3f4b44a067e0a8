"""Leaders given by their start and acceleration (the seed's Sec. 3.4 leaders): integrated
exactly, and bad input named by key path."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync.scenario import ScenarioError, load
from tests.conftest import DEFAULT, error_line


def leader(tmp_path: Path, trajectory: dict) -> Path:
    raw = yaml.safe_load(DEFAULT.read_text())
    raw["leaders"] = [{"name": "L", "trajectory": trajectory}]
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def test_seed_leader_is_the_closed_form(tmp_path) -> None:
    """x'' = -0.02 sin 0.1t, y'' = -0.02 cos 0.1t from q' = (0.2, 0): x = x0 + 2 sin 0.1t,
    y = y0 + 2 cos 0.1t - 2 (two coordinates of the arm stand for x and y here)."""
    tr = {"acceleration": ["-0.02*sin(0.1*t)", "-0.02*cos(0.1*t)"], "q0": [3.0, -1.5],
          "qd0": [0.2, 0.0]}  # fmt: skip
    traj = load(leader(tmp_path, tr)).leaders["L"]
    t = np.linspace(0.0, 100.0, 1001)
    q, qd, qdd = traj.sample(t)
    np.testing.assert_allclose(q[:, 0], 3 + 2 * np.sin(0.1 * t), atol=1e-12)
    np.testing.assert_allclose(q[:, 1], -1.5 + 2 * np.cos(0.1 * t) - 2, atol=1e-12)
    np.testing.assert_allclose(qd[:, 0], 0.2 * np.cos(0.1 * t), atol=1e-13)
    np.testing.assert_allclose(qdd[:, 1], -0.02 * np.cos(0.1 * t), atol=1e-14)
    np.testing.assert_array_equal(q[0], [3.0, -1.5])


def test_constant_acceleration_and_zero_start(tmp_path) -> None:
    traj = load(leader(tmp_path, {"acceleration": ["2", "0"]})).leaders["L"]
    q, qd, _ = traj.sample(np.array([0.0, 1.0, 3.0]))
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0, 9.0])
    np.testing.assert_allclose(qd[:, 0], [0.0, 2.0, 6.0])


@pytest.mark.parametrize(
    ("trajectory", "path", "reason"),
    [
        ({"expr": ["t", "t"], "acceleration": ["0", "0"]}, "leaders[0].trajectory",
         "either expr or acceleration"),
        ({}, "leaders[0].trajectory", "either expr or acceleration"),
        ({"expr": ["t", "t"], "q0": [0, 0]}, "leaders[0].trajectory.q0", "only with acceleration"),
        ({"acceleration": ["0", "0"], "qd0": [1]}, "leaders[0].trajectory.qd0", "needs 2 finite"),
        ({"acceleration": ["0", "min(t, 1)"]}, "leaders[0].trajectory.acceleration",
         "entry 1: "),
        ({"acceleration": ["0"]}, "leaders[0].trajectory.acceleration", "needs 2 expressions"),
    ],
)  # fmt: skip
def test_bad_leader_input(tmp_path, trajectory, path, reason) -> None:
    p = leader(tmp_path, trajectory)
    with pytest.raises(ScenarioError) as err:
        load(p)
    line = str(err.value)
    assert error_line(line, p, path), line
    assert reason in line, line
