"""Plant fidelity: MuJoCo's dynamics of each Table 2-1 arm equal the seed's model (Sec. 2.4)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mjsync.plants import get_plant
from mjsync.plants.two_link_arm import ArmParams, coriolis, friction, inertials, mass_matrix
from mjsync.scenario import load
from mjsync.world import World
from tests.conftest import DEFAULT

TABLE_2_1 = [
    ArmParams(p1=3.7, p2=0.22, p3=0.19, fd1=5.3, fd2=1.1),
    ArmParams(p1=3.5, p2=0.20, p3=0.25, fd1=5.1, fd2=1.3),
    ArmParams(p1=3.2, p2=0.18, p3=0.23, fd1=5.2, fd2=1.0),
    ArmParams(p1=3.0, p2=0.17, p3=0.21, fd1=5.4, fd2=1.2),
]
PLANT = get_plant("two_link_arm")


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


@pytest.mark.parametrize("robot", range(4), ids=lambda r: f"robot{r + 1}")
def test_mass_matrix_and_bias_match_seed(robot: int) -> None:
    p = TABLE_2_1[robot]
    model = PLANT.spec(p).compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(robot)
    M = np.zeros((2, 2))
    for _ in range(200):
        data.qpos[:] = rng.uniform(-np.pi, np.pi, 2)
        data.qvel[:] = rng.uniform(-10, 10, 2)
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, M)
        q, qd = data.qpos.copy(), data.qvel.copy()
        assert rel_err(M, mass_matrix(q, p)) < 1e-9
        # MuJoCo: M q'' + qfrc_bias = qfrc_passive + tau; qfrc_passive = -F_d q'
        seed_terms = coriolis(q, qd, p) @ qd + friction(qd, p)
        assert rel_err(data.qfrc_bias - data.qfrc_passive, seed_terms) < 1e-9


def test_forward_acceleration_matches_seed() -> None:
    """With a torque and a disturbance applied, MuJoCo's q'' solves the seed's (2-2)."""
    p = TABLE_2_1[1]
    model = PLANT.spec(p).compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    for _ in range(100):
        q, qd = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-5, 5, 2)
        u, dist = rng.uniform(-50, 50, 2), rng.uniform(-5, 5, 2)
        data.qpos[:], data.qvel[:], data.ctrl[:], data.qfrc_applied[:] = q, qd, u, -dist
        mujoco.mj_forward(model, data)
        qdd = np.linalg.solve(
            mass_matrix(q, p), u - coriolis(q, qd, p) @ qd - friction(qd, p) - dist
        )
        assert rel_err(data.qacc, qdd) < 1e-9


def test_composed_world_matches_seed_per_agent() -> None:
    """In the four-arm world every agent's block of the mass matrix is its own seed model and
    the agents are dynamically decoupled."""
    world = World(load(DEFAULT))
    m, d = world.model, world.data
    rng = np.random.default_rng(3)
    full = np.zeros((m.nv, m.nv))
    params = [TABLE_2_1[k] for k in range(4)]
    for _ in range(100):
        d.qpos[:] = rng.uniform(-np.pi, np.pi, m.nq)
        d.qvel[:] = rng.uniform(-10, 10, m.nv)
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, full)
        for slot, p in zip(world.agents, params, strict=True):
            q, qd = d.qpos[slot.qadr], d.qvel[slot.dadr]
            assert rel_err(full[np.ix_(slot.dadr, slot.dadr)], mass_matrix(q, p)) < 1e-9
            other = np.setdiff1d(np.arange(m.nv), slot.dadr)
            assert np.all(full[np.ix_(slot.dadr, other)] == 0)
            bias = d.qfrc_bias[slot.dadr] - d.qfrc_passive[slot.dadr]
            assert rel_err(bias, coriolis(q, qd, p) @ qd + friction(qd, p)) < 1e-9


def test_named_elements_and_no_contacts() -> None:
    world = World(load(DEFAULT))
    m = world.model
    for agent in ("f1", "f2", "f3", "f4"):
        for kind, names in (
            (mujoco.mjtObj.mjOBJ_BODY, ("base", "link1", "link2")),
            (mujoco.mjtObj.mjOBJ_JOINT, ("q1", "q2")),
            (mujoco.mjtObj.mjOBJ_ACTUATOR, ("u1", "u2")),
            (mujoco.mjtObj.mjOBJ_SITE, ("tip",)),
        ):
            for n in names:
                assert mujoco.mj_name2id(m, kind, f"{agent}/{n}") >= 0, f"{agent}/{n}"
    assert m.nu == 8 and m.nv == 8
    assert np.all(m.geom_contype == 0) and np.all(m.geom_conaffinity == 0)
    assert np.allclose(m.jnt_axis, [0, 0, 1])  # vertical axes: G = 0


def test_inertials_positive_and_unrealizable_rejected() -> None:
    for p in TABLE_2_1:
        ine = inertials(p)
        assert min(ine.m1, ine.m2, ine.I1, ine.I2, ine.lc1, ine.lc2) > 0
    with pytest.raises(ValueError, match="too small"):
        inertials(ArmParams(p1=0.3, p2=0.22, p3=0.19, fd1=1, fd2=1))


def test_world_mjcf_loads_in_dm_control() -> None:
    """The composed world exports as MJCF that dm_control's Physics loads with the same names
    and dynamics, so users can take it into dm_control tooling."""
    from dm_control import mujoco as dm_mujoco

    world = World(load(DEFAULT))
    xml = world.spec.to_xml()
    physics = dm_mujoco.Physics.from_xml_string(xml)
    assert physics.model.nv == world.model.nv
    assert physics.model.id2name(0, "actuator") == "f1/u1"
    assert np.allclose(physics.model.body_mass, world.model.body_mass)
    assert np.allclose(physics.model.dof_damping, world.model.dof_damping)
