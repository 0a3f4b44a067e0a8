"""CyberShip II: MuJoCo's generalized acceleration is the seed's earth-fixed model (2-40).

The reference below is written again from the seed's printed matrices (Sec. 2.5.2) and the
kinematic transformations of (2-40), independently of `mjsync.plants.hydro`."""

from __future__ import annotations

import mujoco
import numba
import numpy as np
import pytest
import yaml

from mjsync.paths import scenarios_dir
from mjsync.plants.cybership2 import (
    CRAFT,
    CyberShip2,
    Hydrodynamics,
    ShipParams,
    craft,
    damping_times,
)
from mjsync.plants.hydro import planar_acceleration
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import deep_update

SHIPS = scenarios_dir() / "ch2_formation_ships.yaml"


def seed_matrices(p: ShipParams, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, C(nu), D(nu) as the seed prints them (with the parameters' names for its numbers)."""
    u, v, r = nu
    M = np.array([[p.m11, 0, 0], [0, p.m22, p.m23], [0, p.m23, p.m33]])
    C = np.array(
        [
            [0, 0, -p.m22 * v - p.m23 * r],
            [0, 0, p.m11 * u],
            [p.m22 * v + p.m23 * r, -p.m11 * u, 0],
        ]
    )
    D = np.array(
        [
            [p.Xuu * abs(u) + p.Xuuu * u**2 + p.Xu, 0, 0],
            [0, p.Yvv * abs(v) + p.Yrv * abs(r) + p.Yv, p.Yvr * abs(v) + p.Yrr * abs(r) + p.Yr],
            [0, p.Nvv * abs(v) + p.Nrv * abs(r) + p.Nv, p.Nvr * abs(v) + p.Nrr * abs(r) + p.Nr],
        ]
    )
    return M, C, D


def earth_fixed_acceleration(p, q, qd, u, d) -> np.ndarray:
    """q'' of (2-40): M' q'' + C' q' + D' q' + d' = u'."""
    psi, r = q[2], qd[2]
    c, s = np.cos(psi), np.sin(psi)
    J = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    Jd = r * np.array([[-s, -c, 0], [c, -s, 0], [0, 0, 0]])
    Ji = np.linalg.inv(J)
    nu = Ji @ qd
    M, C, D = seed_matrices(p, nu)
    Mp = Ji.T @ M @ Ji
    Cp = Ji.T @ (C - M @ Ji @ Jd) @ Ji
    Dp = Ji.T @ D @ Ji
    return np.linalg.solve(Mp, u - d - Cp @ qd - Dp @ qd)


def random_params(rng: np.random.Generator) -> ShipParams:
    base = ShipParams()
    vals = {k: v * rng.uniform(0.7, 1.3) for k, v in base.model_dump().items()}
    return ShipParams(**vals)


def test_mujoco_acceleration_is_the_seeds_model() -> None:
    """>= 100 random states, velocities, inputs, disturbances and ship parameters."""
    rng = np.random.default_rng(2015)
    plant = CyberShip2()
    worst, n = 0.0, 0
    for _ in range(40):
        p = random_params(rng)
        model = plant.spec(p).compile()
        data = mujoco.MjData(model)
        qadr = np.array([[model.jnt_qposadr[model.joint(j).id] for j in plant.joints]])
        dadr = np.array([[model.jnt_dofadr[model.joint(j).id] for j in plant.joints]])
        hook = Hydrodynamics([p], dadr, model.dof_bodyid[dadr[:, 2]])
        fdata, idata = hook.data(0, 1)
        for _ in range(3):
            q = rng.uniform([-20, -20, -12], [20, 20, 12])
            qd = rng.uniform(-2, 2, 3) * rng.choice([0.01, 1.0, 5.0])
            u = rng.uniform(-500, 500, 3)
            d = rng.uniform(-5, 5, 3)
            data.qpos[qadr[0]], data.qvel[dadr[0]], data.ctrl[:] = q, qd, u
            data.qfrc_applied[:] = 0.0
            data.qfrc_applied[dadr[0]] = -d  # as the disturbance hook applies d
            mujoco.mj_kinematics(model, data)  # xmat of q, as after the kernel's mj_step1
            code = hook.kernel(0, 0, 0.0, 0, data.qpos, data.qvel, data.qfrc_applied,
                               data.xmat.ravel(), 0, u[None].copy(), fdata, idata)  # fmt: skip
            assert code == 0
            mujoco.mj_forward(model, data)
            ref = earth_fixed_acceleration(p, q, qd, u, d)
            err = np.linalg.norm(data.qacc[dadr[0]] - ref) / np.linalg.norm(ref)
            worst = max(worst, err)
            n += 1
    assert n >= 100
    assert worst <= 1e-9, worst


def test_body_frame_terms_are_the_seeds() -> None:
    """Kirchhoff's C(nu) nu and the damping terms reproduce the printed C and D, and the
    compiled kernels (the general one, the ship's planar one) give Craft's nu'."""
    rng = np.random.default_rng(3)

    @numba.njit
    def planar(f, nu, tau):
        du, dv, dr = damping_times(f, 0, nu[0], nu[1], nu[2])
        h = (tau[0] - du, tau[1] - dv, tau[2] - dr)
        return planar_acceleration(f, 0, CRAFT, nu[0], nu[1], nu[2], h[0], h[1], h[2])

    for _ in range(20):
        p = random_params(rng)
        nu, tau = rng.uniform(-2, 2, 3), rng.uniform(-50, 50, 3)
        M, C, D = seed_matrices(p, nu)
        c = craft(p)
        np.testing.assert_allclose(c.coriolis_times(nu), C @ nu, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(c.damping_matrix(nu), D, rtol=1e-13, atol=1e-13)
        ref = np.linalg.solve(M, tau - C @ nu - D @ nu)
        np.testing.assert_allclose(c.acceleration(nu, tau), ref, rtol=1e-12)
        ship = Hydrodynamics([p], np.zeros((1, 3), int), np.zeros(1, int)).fdata
        np.testing.assert_allclose(
            np.array(damping_times(ship, 0, nu[0], nu[1], nu[2])), D @ nu, rtol=1e-13
        )
        np.testing.assert_allclose(np.array(planar(ship, nu, tau)), ref, rtol=1e-12)


def test_one_loop_step_follows_the_model(tmp_path) -> None:
    """Through the runner (disturbance hook, then hydrodynamics, then MuJoCo's Euler step):
    q'(2 dt) = q'(dt) + dt q''(dt) of (2-40) with the law's u and the scenario's d (RISE's
    u(0) is zero)."""
    raw = deep_update(yaml.safe_load(SHIPS.read_text()), {"time": {"duration": 0.002}})
    raw["metrics"], raw["checks"] = {}, []
    raw["disturbance"] = {"*": {"expr": ["3 + 0*t", "-2 + 0*t", "0.5 + 0*t"]}}
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(raw))
    loaded = load(f)
    runner = Runner(loaded)
    d0 = runner.datas[0]
    qd0 = np.array([[0.5, -0.3, 0.2], [1.0, 0.1, -0.4], [-0.2, 0.7, 0.1], [0.0, 0.0, 1.5]])
    for i, slot in enumerate(runner.world.agents):
        d0.qvel[slot.dadr] = qd0[i]
    res = runner.run()[0]
    dt = loaded.spec.time.dt
    for i, (name, slot) in enumerate(zip(res.agents, runner.world.agents, strict=True)):
        q, qd, u = res.q[1, i], res.qd[1, i], res.u[1, i]
        acc = earth_fixed_acceleration(loaded.params[name], q, qd, u, np.array([3, -2, 0.5]))
        np.testing.assert_allclose(d0.qvel[slot.dadr], qd + dt * acc, rtol=1e-12, atol=1e-12)
    assert np.abs(res.u[1]).min() > 0


@pytest.mark.parametrize("params", [{"m23": 10.0}, {"m22": 1.0, "m23": 2.0}])
def test_mass_matrix_must_be_positive_definite(params: dict, tmp_path) -> None:
    raw = yaml.safe_load(SHIPS.read_text())
    raw["agents"][0]["params"] = params
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(raw))
    from mjsync.scenario import ScenarioError

    with pytest.raises(ScenarioError, match=r"agents\[0\]\.params: M = .* not positive definite"):
        load(f)
