"""One MuJoCo model holding every agent of a scenario.

Composition: agents are parsed from MJCF text made from the plant's file in groups of `GROUP`
(each in a `<frame>` at its base, names "<agent>/<element>"), `plant.configure` writes each
agent's parameters, and the groups are merged by `MjSpec.attach` in a tree of fan-in `FAN_IN`.
Why: every element an MjSpec gains rebuilds its element lists, so attaching agent by agent is
quadratic (1,024 arms: 3.7 s; this way 0.15 s plus 0.14 s compiling). The compiled model is the
same. The merges' prefixes "<i>/" are stripped afterwards (an empty prefix makes MuJoCo warn).

Layout: up to `RING_MAX` agents on a ring, neighbours at least `plant.spacing` apart (each graph
edge a visible chord); more on a square-ish grid `plant.spacing` apart, row-major from the top
left (+y up), centred at the origin. Visual geoms never collide (contype = conaffinity = 0).

A plant whose agents share one earth-fixed frame (`Plant.shared_frame`: the ships) puts every
base at the origin, so its coordinates are positions in that frame; its ground covers the
leaders' path and the agents' start. `plant.contacts: true` lets the plant's hull geoms collide.

Leaders are virtual: not in the physics. Each has a kinematic *ghost* model (one agent of the
same plant) that the recorder poses at q_L(t): at the ring's centre, or for a grid in a row one
spacing beyond its first row, centred in x (the grid's centre may hold an agent).
"""

from __future__ import annotations

import collections
import functools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from mjsync.paths import model_path
from mjsync.plants.base import Plant, PlantParams
from mjsync.scenario import Loaded

INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
}
RING_MAX = 16  # more agents than this stand on a grid
GROUP = 64  # agents parsed per MJCF group (parsing is quadratic in the group's size)
FAN_IN = 8  # groups attached per merge


@dataclass(frozen=True)
class AgentSlot:
    name: str
    qadr: np.ndarray  # (m,) intp, qpos addresses of the agent's coordinates
    dadr: np.ndarray  # (m,) intp, dof addresses
    act: np.ndarray  # (m,) intp, actuator ids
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


def grid_shape(n: int) -> tuple[int, int]:
    """(rows, cols) of the square-ish grid holding n agents."""
    if n <= 0:
        return 0, 0
    cols = math.isqrt(n - 1) + 1  # ceil(sqrt(n))
    return -(-n // cols), cols


def grid_positions(n: int, spacing: float) -> list[np.ndarray]:
    """n points row-major on a `grid_shape(n)` grid `spacing` apart, the first row at the top
    (+y), the rows x cols box centred at the origin."""
    rows, cols = grid_shape(n)
    r, c = np.divmod(np.arange(n), max(cols, 1))
    x, y = (c - (cols - 1) / 2) * spacing, ((rows - 1) / 2 - r) * spacing
    return [np.array([xi, yi, 0.0]) for xi, yi in zip(x, y, strict=True)]


def layout(n: int, spacing: float) -> list[np.ndarray]:
    """Agents' bases: a ring up to `RING_MAX` agents, else a grid."""
    return ring_positions(n, spacing) if n <= RING_MAX else grid_positions(n, spacing)


def ghost_positions(n_lead: int, n_agents: int, spacing: float) -> list[np.ndarray]:
    """Leaders' ghost bases: the ring's centre, or a row one spacing beyond the grid's top."""
    if n_agents <= RING_MAX:
        return ring_positions(n_lead, spacing, radius=0.0 if n_lead == 1 else spacing / 2)
    rows, _ = grid_shape(n_agents)
    y = ((rows - 1) / 2 + 1) * spacing
    return [np.array([(k - (n_lead - 1) / 2) * spacing, y, 0.0]) for k in range(n_lead)]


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


# ------------------------------------------------------------------ MJCF groups of agents
_P, _X = "@agent@/", "@base@"  # placeholders: an agent's name prefix, its base position
_SHARED = {"compiler", "option", "size", "visual", "statistic", "default"}  # once per group
_PER_AGENT = ("worldbody", "actuator", "sensor")  # children repeated per agent
_REFS = (  # attributes naming another element of the agent
    "name", "joint", "jointinparent", "tendon", "site", "refsite", "body", "cranksite",
    "slidersite", "objname", "refname", "target",
)  # fmt: skip


@functools.cache
def _mjcf(path: str) -> tuple[str, dict[str, str]]:
    """The plant's MJCF as a group head (per-agent sections replaced by "@<section>@") and the
    text of one agent per section, with `_P` before every name and reference."""
    root = ET.parse(path).getroot()
    parts: dict[str, str] = {}
    for sec in root:
        if sec.tag not in _SHARED and sec.tag not in _PER_AGENT:
            raise ValueError(f"{path}: <{sec.tag}> is not supported in a plant's MJCF")
        if sec.tag in _PER_AGENT:
            for el in sec.iter():
                for a in _REFS:
                    if el is not sec and a in el.attrib:
                        el.set(a, _P + el.attrib[a])
            parts[sec.tag] = "".join(ET.tostring(c, encoding="unicode") for c in sec)
            sec.clear()
            sec.text = f"@{sec.tag}@"
    parts["worldbody"] = f'<frame pos="{_X}">{parts.get("worldbody", "")}</frame>'
    head = ET.tostring(root, encoding="unicode")
    if _P in head or _X in head:
        raise ValueError(f"{path}: contains a placeholder {_P} or {_X}")
    return head, parts


class _Prefixed:
    """`AgentElements` of one agent in a spec holding several: lookups by prefixed name."""

    def __init__(self, spec: mujoco.MjSpec, prefix: str) -> None:
        self._spec, self._prefix = spec, prefix

    def body(self, name: str) -> Any:
        return self._spec.body(self._prefix + name)

    def geom(self, name: str) -> Any:
        return self._spec.geom(self._prefix + name)

    def joint(self, name: str) -> Any:
        return self._spec.joint(self._prefix + name)

    def site(self, name: str) -> Any:
        return self._spec.site(self._prefix + name)

    def actuator(self, name: str) -> Any:
        return self._spec.actuator(self._prefix + name)


def _group(plant: Plant, agents: list[tuple[str, PlantParams, np.ndarray]]) -> mujoco.MjSpec:
    """One spec of a few agents, parsed from one MJCF text, parameters written by the plant."""
    head, parts = _mjcf(str(model_path(plant.model_file)))
    fill = [(f"{n}/", " ".join(repr(float(x)) for x in b)) for n, _, b in agents]
    text = head
    for sec, part in parts.items():
        every = "".join(part.replace(_P, p).replace(_X, x) for p, x in fill)
        text = text.replace(f"@{sec}@", every)
    spec = mujoco.MjSpec.from_string(text)
    for n, params, _ in agents:
        plant.configure(_Prefixed(spec, f"{n}/"), params)
    return spec


def _attach_all(parent: mujoco.MjSpec, children: list[mujoco.MjSpec]) -> None:
    for i, child in enumerate(children):
        parent.attach(child, prefix=f"{i}/", frame=parent.worldbody.add_frame())


def _strip(spec: mujoco.MjSpec, depth: int) -> None:
    """Remove the `depth` merge prefixes "<i>/" from every name and reference."""

    def cut(el: Any, *attrs: str) -> None:
        for a in attrs:
            parts = getattr(el, a).split("/", depth)
            if len(parts) > depth:
                setattr(el, a, parts[depth])

    stack = [spec.worldbody]
    while stack:
        body = stack.pop()
        if body is not spec.worldbody:
            cut(body, "name")
        for el in (*body.geoms, *body.joints, *body.sites):
            cut(el, "name")
        for el in (*body.cameras, *body.lights):
            cut(el, "name", "targetbody")
        stack.extend(body.bodies)
    for el in spec.actuators:
        cut(el, "name", "target", "refsite", "slidersite")
    for el in spec.sensors:
        cut(el, "name", "objname", "refname")


def compose(plant: Plant, agents: list[tuple[str, PlantParams, np.ndarray]]) -> mujoco.MjSpec:
    """A spec holding `agents` (name, parameters, base), names "<agent>/<element>", in order."""
    level = [_group(plant, agents[k : k + GROUP]) for k in range(0, len(agents), GROUP)]
    depth = 1
    while len(level) > FAN_IN:
        merged = []
        for k in range(0, len(level), FAN_IN):
            merged.append(mujoco.MjSpec())
            _attach_all(merged[-1], level[k : k + FAN_IN])
        level, depth = merged, depth + 1
    world = mujoco.MjSpec()
    _attach_all(world, level)
    _strip(world, depth)
    return world


# ------------------------------------------------------------------ the world
WARNINGS: collections.deque[str] = collections.deque(maxlen=16)  # MuJoCo's latest warnings


def _keep_warning(msg: str) -> None:
    WARNINGS.append(msg)


def quiet_mujoco() -> None:
    """Route MuJoCo's warnings to WARNINGS instead of stdout and a MUJOCO_LOG.TXT in the
    current directory (the loop reports what they mean: a divergence, with its time); a
    handler the caller installed is kept."""
    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(_keep_warning)


class World:
    """The composed model, its data, and where each agent lives in it; `qadr`, `dadr`, `act`
    are the agents' (N, m) qpos addresses, dof addresses and actuator ids, stacked."""

    def __init__(self, loaded: Loaded) -> None:
        quiet_mujoco()
        spec_t = loaded.spec.time
        plant = self.plant = loaded.plant
        names = list(loaded.followers)
        self.params = [loaded.params[n] for n in names]
        if plant.shared_frame:
            bases = [np.zeros(3) for _ in names]
            self.ghost_bases = [np.zeros(3) for _ in loaded.leaders]
        else:
            bases = layout(len(names), plant.spacing)
            self.ghost_bases = ghost_positions(len(loaded.leaders), len(names), plant.spacing)
        world = compose(plant, list(zip(names, self.params, bases, strict=True)))
        world.modelname = loaded.spec.name
        world.option.timestep = spec_t.dt
        world.option.integrator = INTEGRATORS[spec_t.integrator]
        if not plant.gravity:
            world.option.gravity = [0.0, 0.0, 0.0]
        if loaded.spec.plant.contacts:
            set_contacts(world, plant, names, True)
        if loaded.actuation is not None and not loaded.actuation.ideal:
            loaded.actuation.apply(world, [[f"{n}/{a}" for a in plant.actuators] for n in names])
        if plant.shared_frame:
            half = shared_extent(loaded) + plant.spacing
        elif len(names) <= RING_MAX:
            half = plant.spacing * (len(names) + 1)
        else:
            half = float(np.max(np.abs([*bases, *self.ghost_bases]))) + plant.spacing
        _ground(world, half)
        self.spec = world
        self.model = world.compile()
        self.data = mujoco.MjData(self.model)
        self.qadr, self.dadr, self.act = self._addresses(names)
        bodies = self._bodies(names)
        self.agents = [
            AgentSlot(n, self.qadr[k], self.dadr[k], self.act[k], bodies[k], bases[k])
            for k, n in enumerate(names)
        ]
        for slot in self.agents:
            self.data.qpos[slot.qadr] = plant.initial_qpos(loaded.q0[slot.name])
            self.data.qvel[slot.dadr] = loaded.qd0[slot.name]
        mujoco.mj_forward(self.model, self.data)

    def _addresses(self, names: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(N, m) qpos addresses, dof addresses and actuator ids (hashed name lookups)."""
        m, p = self.model, self.plant

        def ids(kind: mujoco.mjtObj, elements: tuple[str, ...]) -> np.ndarray:
            out = np.array(
                [[mujoco.mj_name2id(m, kind, f"{n}/{e}") for e in elements] for n in names],
                dtype=np.intp,
            ).reshape(len(names), len(elements))
            if np.any(out < 0):
                raise KeyError(f"{kind.name}: missing one of {elements} in some agent")
            return out

        jnt = ids(mujoco.mjtObj.mjOBJ_JOINT, p.joints)
        act = ids(mujoco.mjtObj.mjOBJ_ACTUATOR, p.actuators)
        return m.jnt_qposadr[jnt].astype(np.intp), m.jnt_dofadr[jnt].astype(np.intp), act

    def _bodies(self, names: list[str]) -> list[list[int]]:
        """Each agent's body ids, ascending: one pass over the trees hanging from the world."""
        m = self.model
        index = {n: k for k, n in enumerate(names)}
        owner = np.full(m.nbody, -1)
        for b in np.flatnonzero(m.body_parentid == 0)[1:]:
            owner[b] = index[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b).split("/")[0]]
        owner = owner[m.body_rootid]
        order = np.argsort(owner[1:], kind="stable") + 1
        counts = np.bincount(owner[1:], minlength=len(names))
        return [ids.tolist() for ids in np.split(order, np.cumsum(counts)[:-1])]


def set_contacts(spec: mujoco.MjSpec, plant: Plant, names: list[str], on: bool) -> None:
    """Let the plant's hull geoms of different agents collide (or not)."""
    flag = 1 if on else 0
    for n in names:
        for g in plant.hull_geoms:
            geom = spec.geom(f"{n}/{g}")
            geom.contype = geom.conaffinity = flag


def shared_extent(loaded: Loaded) -> float:
    """Half-width of a square around the origin holding the agents' start and the leaders'
    planar path (sampled at 1 s), for a shared-frame plant's ground."""
    T = loaded.spec.time.duration
    t = np.linspace(0.0, T, max(2, int(T) + 1))
    pts = [np.abs(np.asarray(q)[:2]) for q in loaded.q0.values()]
    for traj in loaded.leaders.values():
        pts.append(np.abs(traj.sample(t)[0][:, :2]).max(axis=0))
    far = max((float(np.max(p)) for p in pts), default=0.0)
    off = max((float(np.max(np.abs(o[:2]))) for o in loaded.offsets.values()), default=0.0)
    return far + off


def ghost_model(plant: Plant, base: np.ndarray) -> tuple[mujoco.MjModel, np.ndarray]:
    """A kinematic copy of one agent at `base`, and the qpos addresses of its coordinates."""
    spec = plant.ghost_spec()
    for body in spec.worldbody.bodies:  # top-level bodies move with the base
        body.pos = np.asarray(body.pos) + base
    model = spec.compile()
    qadr = np.array([model.jnt_qposadr[model.joint(j).id] for j in plant.joints])
    return model, qadr
