"""Decentralized RISE synchronization: the seed's (2-5), (2-6), (2-13), (2-14).

    e1_i = sum_j a_ij (q_j - q_i) + b_i (q_L - q_i)                                (2-5)
    e2_i = e1_i' + alpha1 e1_i                                                     (2-6)
    u_i  = (k + 1) (e2_i - e2_i(0)) + nu_i                                         (2-13)
    nu_i' = (k + 1) alpha2 e2_i + b_i chi sgn(e2_i)
            + sum_j a_ij (chi_i sgn(e2_i) - chi_j sgn(e2_j)),   nu_i(0) = 0         (2-14)

e1' uses the sensed and communicated velocities. Each agent publishes chi_i sgn(e2_i) in round 1
(field "chi_sgn_e2"), so the neighbour term uses chi_j sgn(e2_j) as received. nu is integrated
with forward Euler at the control rate: u at step k uses nu_k, then nu_{k+1} = nu_k + dt nu'_k.
With several pinned leaders b_i is the sum of the pin weights (the seed has one leader).
Serves lanes (`controllers.base`).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from mjsync.controllers.base import (
    Controller,
    Gains,
    Inbox,
    LaneGains,
    consensus_error,
    neighbour_sum,
)


class RiseGains(Gains):
    k: float = Field(gt=0, description="k_i of (2-13)")
    alpha1: float = Field(gt=0, description="alpha_1,i of (2-6); (2-28) asks > 1/2")
    alpha2: float = Field(gt=0, description="alpha_2,i of (2-14); (2-28) asks > 1/2")
    chi: float = Field(ge=0, description="chi_i of (2-14); (2-29) bounds it below")


class Rise(Controller):
    name: ClassVar[str] = "rise"
    GainsModel: ClassVar[type[Gains]] = RiseGains
    publishes: ClassVar[tuple[str, ...]] = ("chi_sgn_e2",)
    sync_to_one_leader: ClassVar[bool] = True  # Assumption 2.5, one leader
    lanes: ClassVar[bool] = True

    def __init__(
        self, agent: str, gains: Gains | LaneGains, m: int, rng: np.random.Generator
    ) -> None:
        super().__init__(agent, gains, m, rng)
        g = self.gains
        self._kp1 = g.k + 1
        self._kp1_alpha2 = (g.k + 1) * g.alpha2
        self.nu: np.ndarray | None = None  # the integral state of (2-14), 0 at the start
        self.e2 = self.e2_0 = self._own = None

    def publish(self, inbox: Inbox) -> dict[str, np.ndarray]:
        g = self.gains
        e1 = consensus_error(inbox, "q", inbox.q)
        e1d = consensus_error(inbox, "qd", inbox.qd)
        self.e2 = e2 = e1d + g.alpha1 * e1  # (2-6)
        self._own = own = g.chi * np.sign(e2)
        return {"chi_sgn_e2": own}  # the network sends a read-only copy

    def control(self, inbox: Inbox) -> np.ndarray:
        e2, own = self.e2, self._own
        assert e2 is not None and own is not None, "publish() comes first in every step"
        if self.e2_0 is None:
            self.e2_0 = e2
        nu = self.nu if self.nu is not None else np.zeros_like(e2)
        b = sum(inbox.b.values())
        nb = neighbour_sum(inbox, "chi_sgn_e2", own)
        u = self._kp1 * (e2 - self.e2_0) + nu  # (2-13)
        self.nu = nu + inbox.dt * (self._kp1_alpha2 * e2 + b * own + nb)  # (2-14), Euler
        return u
