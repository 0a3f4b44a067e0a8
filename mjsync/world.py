"""One MuJoCo model holding every agent of a scenario.

Agents are composed with MuJoCo's own `MjSpec.attach` (each agent's spec attached in a frame
under the name prefix "<agent>/"), not dm_control's `mjcf`: MjSpec edits the compiled
parameters (masses, inertias, damping) directly, compiles in C, and needs no XML round trip; it
is the composition API MuJoCo itself maintains. Agents stand on a ring, neighbours at least
`plant.spacing` apart;
visual geoms never collide (contype = conaffinity = 0).

Leaders are virtual: they are not in the physics. Each leader gets a separate kinematic *ghost*
model (one agent of the same plant, placed at the centre of the ring) that the recorder poses at
q_L(t) to draw the reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mjsync.plants.base import Plant
from mjsync.scenario import Loaded

INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
}


@dataclass(frozen=True)
class AgentSlot:
    name: str
    qadr: np.ndarray  # qpos addresses of the agent's coordinates
    dadr: np.ndarray  # dof addresses
    act: np.ndarray  # actuator ids
    body_ids: list[int]
    base: np.ndarray  # (3,) world position of the agent's base


def ring_positions(n: int, spacing: float, radius: float | None = None) -> list[np.ndarray]:
    """n points on a circle, neighbours at least `spacing` apart, the first at the top (+y),
    going clockwise. Edges of the graph then draw as distinct chords."""
    if n == 1:
        return [np.array([0.0, radius or 0.0, 0.0])]
    r = radius if radius is not None else max(spacing, spacing / (2 * np.sin(np.pi / n)))
    ang = np.pi / 2 - 2 * np.pi * np.arange(n) / n
    return [np.array([r * np.cos(a), r * np.sin(a), 0.0]) for a in ang]


def _ground(spec: mujoco.MjSpec, half: float) -> None:
    spec.worldbody.add_geom(
        name="ground",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[half, half, 0.1],
        pos=[0, 0, -0.1],
        rgba=[0.85, 0.85, 0.85, 1],
        contype=0,
        conaffinity=0,
    )
    spec.worldbody.add_light(pos=[0, 0, 6], dir=[0, 0, -1])


class World:
    """The composed model, its data, and where each agent lives in it."""

    def __init__(self, loaded: Loaded) -> None:
        spec_t = loaded.spec.time
        plant = loaded.plant
        self.plant = plant
        names = list(loaded.followers)
        bases = ring_positions(len(names), plant.spacing)
        world = mujoco.MjSpec()
        world.modelname = loaded.spec.name
        world.option.timestep = spec_t.dt
        world.option.integrator = INTEGRATORS[spec_t.integrator]
        _ground(world, plant.spacing * (len(names) + 1))
        for name, base in zip(names, bases, strict=True):
            frame = world.worldbody.add_frame(pos=base)
            world.attach(plant.spec(loaded.params[name]), prefix=f"{name}/", frame=frame)
        self.spec = world
        self.model = world.compile()
        self.data = mujoco.MjData(self.model)
        self.agents = [self._slot(name, base) for name, base in zip(names, bases, strict=True)]
        for slot in self.agents:
            self.data.qpos[slot.qadr] = plant.initial_qpos(loaded.q0[slot.name])
            self.data.qvel[slot.dadr] = loaded.qd0[slot.name]
        mujoco.mj_forward(self.model, self.data)
        n_lead = len(loaded.leaders)
        self.ghost_bases = ring_positions(
            n_lead, plant.spacing, radius=0.0 if n_lead == 1 else plant.spacing / 2
        )

    def _slot(self, name: str, base: np.ndarray) -> AgentSlot:
        m, p = self.model, self.plant
        jids = [m.joint(f"{name}/{j}").id for j in p.joints]
        prefix = f"{name}/"
        bodies = [b for b in range(1, m.nbody) if m.body(b).name.startswith(prefix)]
        return AgentSlot(
            name=name,
            qadr=np.array([m.jnt_qposadr[j] for j in jids]),
            dadr=np.array([m.jnt_dofadr[j] for j in jids]),
            act=np.array([m.actuator(f"{name}/{a}").id for a in p.actuators]),
            body_ids=bodies,
            base=base,
        )


def ghost_model(plant: Plant, base: np.ndarray) -> tuple[mujoco.MjModel, np.ndarray]:
    """A kinematic copy of one agent at `base`, and the qpos addresses of its coordinates."""
    spec = plant.ghost_spec()
    for body in spec.worldbody.bodies:  # top-level bodies move with the base
        body.pos = np.asarray(body.pos) + base
    model = spec.compile()
    qadr = np.array([model.jnt_qposadr[model.joint(j).id] for j in plant.joints])
    return model, qadr
