"""The point mass of Sec. 4.2.2 in MuJoCo is the double integrator m q'' = u."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mjsync.plants import get_plant


@pytest.mark.parametrize("mass", [1.0, 3.0, 7.5])
def test_point_mass_is_a_double_integrator(mass: float) -> None:
    plant = get_plant("point_mass")
    model = plant.spec(plant.Params(mass=mass)).compile()
    model.opt.timestep = 1e-3
    data = mujoco.MjData(model)
    data.qpos[0], data.qvel[0] = 0.4, -0.7
    rng = np.random.default_rng(3)
    q, qd = 0.4, -0.7
    for _ in range(200):
        u = float(rng.uniform(-5, 5))
        data.ctrl[0] = u
        mujoco.mj_step(model, data)
        # MuJoCo's semi-implicit Euler: q' first, then q with the new q'
        qd = qd + 1e-3 * u / mass
        q = q + 1e-3 * qd
    assert data.qpos[0] == pytest.approx(q, rel=0, abs=1e-12)
    assert data.qvel[0] == pytest.approx(qd, rel=0, abs=1e-12)
    mujoco.mj_forward(model, data)
    M = np.zeros((1, 1))
    mujoco.mj_fullM(model, data, M)
    assert M[0, 0] == pytest.approx(mass, rel=1e-12)  # no armature, no other inertia
