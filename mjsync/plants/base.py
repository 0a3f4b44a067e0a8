"""The plant interface shared by every plant kind."""

from __future__ import annotations

import functools
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict

from mjsync.paths import model_path

if TYPE_CHECKING:
    from mjsync.loop.hooks import Hook
    from mjsync.world import AgentSlot, World


@functools.cache
def _parsed(path: str) -> mujoco.MjSpec:
    """An MJCF file as a spec; never edited (`Plant.spec` copies it)."""
    return mujoco.MjSpec.from_file(path)


class PlantParams(BaseModel):
    """Base of every plant's parameter model: strict types, finite numbers, unknown keys are
    errors."""

    # strict: "50" or true is not a number; a gain or parameter must be finite
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class AgentElements(Protocol):
    """One agent's MjSpec elements by their unprefixed names (an `MjSpec` is one)."""

    def body(self, name: str) -> Any: ...
    def geom(self, name: str) -> Any: ...
    def joint(self, name: str) -> Any: ...
    def site(self, name: str) -> Any: ...
    def actuator(self, name: str) -> Any: ...


class Plant(ABC):
    """One kind of agent.

    Coordinates: `coords[k]` is realized by the MuJoCo joint `joints[k]` and driven by the
    actuator `actuators[k]` (gear 1, so ctrl is the generalized force of that coordinate).
    `read` and `actuate` say what the loop does with an agent (the compiled loop applies the
    same maps: qpos / qvel at the coordinates' addresses, ctrl at their actuators); `hooks`
    add plant-side generalized forces before every physics step (e.g. hydrodynamics).
    One agent is the MJCF file `model_file` (in models/, names unprefixed) with `configure`
    writing its parameters; the world composes many from the same file (`mjsync.world`).
    """

    kind: ClassVar[str]
    coords: ClassVar[tuple[str, ...]]
    joints: ClassVar[tuple[str, ...]]
    actuators: ClassVar[tuple[str, ...]]
    Params: ClassVar[type[PlantParams]]
    model_file: ClassVar[str]  # one agent's MJCF in models/
    spacing: ClassVar[float] = 2.0  # metres between agents' bases when laid out in a row
    # every agent's coordinates in one earth-fixed frame (vehicles): all bases at the origin
    shared_frame: ClassVar[bool] = False
    gravity: ClassVar[bool] = True  # False: MuJoCo's gravity off (the plant's hook models it)
    rk4: ClassVar[bool] = True  # False: its hooks' forces, set once a step, would be stale in RK4
    # False: its hooks take the command u as the force the joints receive (the vehicles'
    # hydrodynamics), so a motor's lagged force (`actuators:`) would break its model
    motors: ClassVar[bool] = True
    # names of the body velocities a body-frame disturbance may use (none: no body frame)
    body_velocities: ClassVar[tuple[str, ...]] = ()
    hull_geoms: ClassVar[tuple[str, ...]] = ()  # geoms that collide when plant.contacts is on
    # coordinates that are positions (m) and angles (rad), for the formation metrics
    position_coords: ClassVar[tuple[int, ...]] = ()
    angle_coords: ClassVar[tuple[int, ...]] = ()
    # units of each coordinate and of its generalized force ("" where the seed gives none)
    units: ClassVar[tuple[str, ...]] = ()
    effort_units: ClassVar[tuple[str, ...]] = ()

    @property
    def m(self) -> int:
        return len(self.coords)

    @abstractmethod
    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """Write `params` into one agent's elements (masses, inertias, damping, ...)."""

    def spec(self, params: PlantParams) -> mujoco.MjSpec:
        """One agent's model, names unprefixed: a copy of `model_file` parsed once (a parse
        takes 0.2 ms, a copy 8 us), configured."""
        s = _parsed(str(model_path(self.model_file))).copy()
        self.configure(s, params)
        return s

    def ghost_spec(self) -> mujoco.MjSpec:
        """A kinematic copy drawn for a leader's reference (parameters do not matter)."""
        return self.spec(self.default_params())

    @abstractmethod
    def default_params(self) -> PlantParams: ...

    def parse_params(self, raw: dict) -> PlantParams:
        return self.Params.model_validate(raw)

    def read(self, data: mujoco.MjData, slot: AgentSlot) -> tuple[np.ndarray, np.ndarray]:
        """(q, q') (m,) each of one agent."""
        return data.qpos[slot.qadr].copy(), data.qvel[slot.dadr].copy()

    def actuate(self, data: mujoco.MjData, slot: AgentSlot, u: np.ndarray) -> None:
        """Apply u (m,), the generalized forces of the agent's coordinates."""
        data.ctrl[slot.act] = u

    def hooks(self, world: World) -> list[Hook]:
        """Plant-side forces applied before every physics step; none for a rigid arm."""
        return []

    def body_disturbance(
        self, world: World, forces: dict, seed: int, dt: float, n_sub: int
    ) -> Hook:
        """The hook applying body-frame disturbances (`Loaded.body_disturbances`) at physics
        step dt, n_sub physics steps per control step."""
        raise NotImplementedError(f"the {self.kind} plant has no body-frame disturbances")

    def world_position(self, q: np.ndarray) -> np.ndarray:
        """(..., 3) MuJoCo world position of the origin of an agent at coordinates q (..., m) of
        a shared-frame plant (default: its first position coordinates as x, y, z, missing
        ones 0)."""
        q = np.asarray(q, dtype=float)
        out = np.zeros((*q.shape[:-1], 3))
        for k, c in enumerate(self.position_coords[:3]):
            out[..., k] = q[..., c]
        return out

    def initial_qpos(self, q0: np.ndarray) -> np.ndarray:
        """qpos entries of this agent's joints for generalized coordinates q0."""
        return np.asarray(q0, dtype=float)
