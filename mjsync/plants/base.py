"""The plant interface shared by every plant kind."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict


class PlantParams(BaseModel):
    """Base of every plant's parameter model: strict, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Plant(ABC):
    """One kind of agent.

    Coordinates: `coords[k]` is realized by the MuJoCo joint `joints[k]` and driven by the
    actuator `actuators[k]` (gear 1, so ctrl is the generalized force of that coordinate).
    """

    kind: ClassVar[str]
    coords: ClassVar[tuple[str, ...]]
    joints: ClassVar[tuple[str, ...]]
    actuators: ClassVar[tuple[str, ...]]
    Params: ClassVar[type[PlantParams]]
    spacing: ClassVar[float] = 2.0  # metres between agents' bases when laid out in a row

    @property
    def m(self) -> int:
        return len(self.coords)

    @abstractmethod
    def spec(self, params: PlantParams) -> mujoco.MjSpec:
        """One agent's model, names unprefixed."""

    def ghost_spec(self) -> mujoco.MjSpec:
        """A kinematic copy drawn for a leader's reference (parameters do not matter)."""
        return self.spec(self.default_params())

    @abstractmethod
    def default_params(self) -> PlantParams: ...

    def parse_params(self, raw: dict) -> PlantParams:
        return self.Params.model_validate(raw)

    def initial_qpos(self, q0: np.ndarray) -> np.ndarray:
        """qpos entries of this agent's joints for generalized coordinates q0."""
        return np.asarray(q0, dtype=float)
