"""What every decentralized controller gets and returns.

A controller object serves ONE follower. Each control step it is handed an `Inbox`: its own
sensed state, what its neighbours sent through the channels, what its pinned leaders sent, and
its own edge weights (configuration, not information). It never holds the world, the MjData or
the graph.

Each control step has two communication rounds:
  round 0: every follower broadcasts its state {"q", "qd"}; every leader {"q", "qd", "qdd"};
  round 1: `publish(inbox)` returns the extra fields this controller shares (declared in
           `publishes`, e.g. RISE's chi_i sgn(e2_i)); they pass through the same channels.
Then `control(inbox)` (inbox now also holding the round-1 fields) returns u_i and advances the
controller's own integrators by one control period `inbox.dt`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

Fields = Mapping[str, np.ndarray]


class Gains(BaseModel):
    """Base of every controller's gain model: strict, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True, slots=True)
class Inbox:
    t: float  # s, time of this control step
    dt: float  # s, control period
    q: np.ndarray  # own generalized coordinates (sensed)
    qd: np.ndarray  # own generalized velocities (sensed)
    neighbours: Mapping[str, Fields]  # j -> fields received from follower j in N_i
    a: Mapping[str, float]  # j -> a_ij
    leaders: Mapping[str, Fields]  # l -> fields received from pinned leader l
    b: Mapping[str, float]  # l -> b_il


class Controller(ABC):
    """One follower's control law."""

    name: ClassVar[str]
    GainsModel: ClassVar[type[Gains]]
    publishes: ClassVar[tuple[str, ...]] = ()

    def __init__(self, agent: str, gains: Gains, m: int) -> None:
        self.agent = agent
        self.gains = gains
        self.m = m

    def publish(self, inbox: Inbox) -> dict[str, np.ndarray]:
        """Round-1 fields for the neighbours (keys: `publishes`)."""
        return {}

    @abstractmethod
    def control(self, inbox: Inbox) -> np.ndarray:
        """u_i for this step; advance internal states by inbox.dt."""


def consensus_error(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (x_j - x_i) + sum_l b_il (x_l - x_i) of one state field: the seed's (2-5)
    for field "q" and its time derivative for field "qd"."""
    e = np.zeros_like(own)
    for j, a in inbox.a.items():
        e += a * (inbox.neighbours[j][field] - own)
    for leader, b in inbox.b.items():
        e += b * (inbox.leaders[leader][field] - own)
    return e


def neighbour_sum(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (own - y_j) of a published field y (as in the seed's (2-14))."""
    s = np.zeros_like(own)
    for j, a in inbox.a.items():
        s += a * (own - inbox.neighbours[j][field])
    return s
