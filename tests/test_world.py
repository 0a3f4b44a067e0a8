"""The composed world: the same model as attaching agent by agent, and large worlds on a grid."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import mujoco
import numpy as np
import pytest

from mjsync.hardware import Actuation
from mjsync.paths import model_path, scenarios_dir
from mjsync.plants import get_plant
from mjsync.plants.base import Plant, PlantParams
from mjsync.plants.two_link_arm import ArmParams, inertials
from mjsync.scenario import load
from mjsync.world import (
    INTEGRATORS,
    RING_MAX,
    World,
    _ground,
    grid_shape,
    layout,
    ring_positions,
    shared_extent,
)

PLANT = get_plant("two_link_arm")
TABLE_2_1 = [
    ArmParams(p1=3.7, p2=0.22, p3=0.19, fd1=5.3, fd2=1.1),
    ArmParams(p1=3.5, p2=0.20, p3=0.25, fd1=5.1, fd2=1.3),
    ArmParams(p1=3.2, p2=0.18, p3=0.23, fd1=5.2, fd2=1.0),
    ArmParams(p1=3.0, p2=0.17, p3=0.21, fd1=5.4, fd2=1.2),
]


def reference_model(loaded: Any) -> mujoco.MjModel:
    """The composition this module replaced: each agent's spec, parsed from the plant's file,
    attached under prefix "<agent>/" in a frame on the ring (at the origin for a plant whose
    agents share one frame)."""
    plant, names = loaded.plant, list(loaded.followers)
    world = mujoco.MjSpec()
    world.modelname = loaded.spec.name
    world.option.timestep = loaded.spec.time.dt
    world.option.integrator = INTEGRATORS[loaded.spec.time.integrator]
    if not plant.gravity:
        world.option.gravity = [0.0, 0.0, 0.0]
    if plant.shared_frame:
        _ground(world, shared_extent(loaded) + plant.spacing)
        bases = [np.zeros(3)] * len(names)
    else:
        _ground(world, plant.spacing * (len(names) + 1))
        bases = ring_positions(len(names), plant.spacing)
    for name, base in zip(names, bases, strict=True):
        agent = mujoco.MjSpec.from_file(str(model_path(plant.model_file)))
        plant.configure(agent, loaded.params[name])
        act = getattr(loaded, "actuation", None)
        if act is not None and not act.ideal:  # this agent's motors, on the agent's own spec
            k = names.index(name)
            one = Actuation(
                act.tau[k : k + 1], act.force_limit[k : k + 1], act.rate_limit[k : k + 1]
            )
            one.apply(agent, [list(plant.actuators)])
        if loaded.spec.plant.contacts:
            for g in plant.hull_geoms:
                agent.geom(g).contype = agent.geom(g).conaffinity = 1
        world.attach(agent, prefix=f"{name}/", frame=world.worldbody.add_frame(pos=base))
    return world.compile()


def arrays(m: mujoco.MjModel) -> dict[str, np.ndarray]:
    return {k: getattr(m, k) for k in dir(m) if isinstance(getattr(m, k, None), np.ndarray)}


def small_scenarios() -> list[Path]:
    """The packaged scenarios whose agents stand on a ring (as the reference builder puts them)."""
    return [p for p in sorted(scenarios_dir().glob("*.yaml")) if len(load(p).followers) <= RING_MAX]


def test_there_are_small_scenarios() -> None:
    assert len(small_scenarios()) >= 6


@pytest.mark.parametrize("path", small_scenarios(), ids=lambda p: p.stem)
def test_same_model_and_trajectory_as_agent_by_agent(path: Path) -> None:
    loaded = load(path)
    world, ref = World(loaded), reference_model(loaded)
    new, old = world.model, ref
    a, b = arrays(old), arrays(new)
    assert a.keys() == b.keys() and len(a) > 400
    differ = [k for k in a if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k])]
    assert differ == []
    assert new.names == old.names
    for s in ("opt", "stat"):
        for k in (k for k in dir(getattr(old, s)) if not k.startswith("_")):
            assert np.array_equal(getattr(getattr(new, s), k), getattr(getattr(old, s), k)), k

    # 2 s of mj_step under the same controls and applied forces: bit-identical qpos
    d_new, d_old = mujoco.MjData(new), mujoco.MjData(old)
    rng = np.random.default_rng(0)
    for d in (d_new, d_old):
        d.qpos[:] = world.data.qpos
        d.qvel[:] = world.data.qvel
    for step in range(round(2.0 / old.opt.timestep)):
        ctrl, frc = rng.uniform(-20, 20, old.nu), rng.uniform(-5, 5, old.nv)
        for d in (d_new, d_old):
            d.ctrl[:], d.qfrc_applied[:] = ctrl * np.sin(0.01 * step), frc
        mujoco.mj_step(new, d_new)
        mujoco.mj_step(old, d_old)
    assert np.array_equal(d_new.qpos, d_old.qpos) and np.all(np.isfinite(d_new.qpos))


@dataclass
class StandIn:
    """The attributes of a `Loaded` that World reads, for worlds no scenario file holds."""

    spec: Any
    plant: Plant
    followers: tuple[str, ...]
    params: dict[str, PlantParams]
    q0: dict[str, np.ndarray]
    qd0: dict[str, np.ndarray]
    leaders: dict[str, Any]
    actuation: Any = None  # ideal


def stand_in(n: int, n_leaders: int = 2) -> StandIn:
    names = tuple(f"a{k}" for k in range(n))
    return StandIn(
        spec=SimpleNamespace(
            name="big",
            time=SimpleNamespace(dt=0.001, integrator="Euler"),
            plant=SimpleNamespace(contacts=False),
        ),
        plant=PLANT,
        followers=names,
        params={a: TABLE_2_1[k % 4] for k, a in enumerate(names)},
        q0={a: np.array([0.01 * k, -0.02 * k]) for k, a in enumerate(names)},
        qd0={a: np.array([0.5, -0.5]) for a in names},
        leaders={f"L{k}": None for k in range(n_leaders)},
    )


def test_large_world_on_a_grid() -> None:
    n, sp = 300, PLANT.spacing
    loaded = stand_in(n)
    world = World(loaded)  # type: ignore[arg-type]
    m, d = world.model, world.data
    assert (m.nbody, m.njnt, m.nu, m.nv) == (1 + 3 * n, 2 * n, 2 * n, 2 * n)

    # every name "<agent>/<element>", each once
    expected = {
        mujoco.mjtObj.mjOBJ_BODY: ("base", "link1", "link2"),
        mujoco.mjtObj.mjOBJ_JOINT: ("q1", "q2"),
        mujoco.mjtObj.mjOBJ_GEOM: ("pedestal", "link1_geom", "link2_geom"),
        mujoco.mjtObj.mjOBJ_SITE: ("tip",),
        mujoco.mjtObj.mjOBJ_ACTUATOR: ("u1", "u2"),
    }
    counts = (m.nbody, m.njnt, m.ngeom, m.nsite, m.nu)
    for (obj, elements), count in zip(expected.items(), counts, strict=True):
        names = [mujoco.mj_id2name(m, obj, i) for i in range(count)]
        want = {f"{a}/{e}" for a in loaded.followers for e in elements}
        assert len(set(names)) == len(names) and want <= set(names)

    # addresses, parameters and initial state of every agent
    bodies = expected[mujoco.mjtObj.mjOBJ_BODY]
    assert world.qadr.shape == world.dadr.shape == world.act.shape == (n, 2)
    assert world.qadr.dtype == world.dadr.dtype == world.act.dtype == np.intp
    for k, slot in enumerate(world.agents):
        a = slot.name
        jnt = [m.joint(f"{a}/{j}").id for j in ("q1", "q2")]
        assert np.array_equal(slot.qadr, m.jnt_qposadr[jnt]) and slot.qadr.dtype == np.intp
        assert np.array_equal(slot.dadr, m.jnt_dofadr[jnt])
        assert np.array_equal(world.qadr[k], slot.qadr)
        assert [m.actuator(i).name for i in slot.act] == [f"{a}/u1", f"{a}/u2"]
        assert np.array_equal(m.actuator_trnid[slot.act, 0], jnt)
        assert [m.body(b).name for b in slot.body_ids] == [f"{a}/{b}" for b in bodies]
        ine, p = inertials(loaded.params[a]), loaded.params[a]
        assert m.body(f"{a}/link2").mass[0] == ine.m2
        assert np.array_equal(m.dof_damping[slot.dadr], [p.fd1, p.fd2])
        assert np.array_equal(d.qpos[slot.qadr], loaded.q0[a])
        assert np.array_equal(m.body(f"{a}/base").pos, slot.base)

    # grid: row-major from the top-left, centred, no two bases closer than the spacing
    bases = np.array([s.base for s in world.agents])
    rows, cols = grid_shape(n)
    assert rows * cols >= n > (rows - 1) * cols and abs(rows - cols) <= 1
    assert bases[0, 0] < bases[1, 0] and bases[0, 1] > bases[cols, 1]
    assert np.allclose(bases[:, :2].min(0) + bases[:, :2].max(0), [0, 0])
    dist = np.linalg.norm(bases[:, None] - bases[None], axis=-1) + np.eye(n) * 1e9
    assert dist.min() >= sp * (1 - 1e-12)
    ghosts = np.array(world.ghost_bases)
    assert len(ghosts) == 2
    assert np.linalg.norm(ghosts[:, None] - bases[None], axis=-1).min() >= sp * (1 - 1e-12)
    ground = m.geom("ground").size[0]
    assert ground >= np.abs(np.vstack([bases, ghosts])).max() + 1.0


def test_ring_up_to_ring_max_then_grid() -> None:
    sp = PLANT.spacing
    for n in (1, 4, RING_MAX):
        assert np.array_equal(layout(n, sp), ring_positions(n, sp))
    grid = np.array(layout(RING_MAX + 1, sp))  # 17 agents: 5 x 4 grid
    assert grid_shape(RING_MAX + 1) == (4, 5)
    assert np.allclose(grid[:5, 1], grid[0, 1]) and np.allclose(np.diff(grid[:5, 0]), sp)
