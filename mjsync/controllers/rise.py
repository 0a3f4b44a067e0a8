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
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from mjsync.controllers.base import (
    Controller,
    Gains,
    Inbox,
    consensus_terms_pair,
    neighbour_terms,
    sign,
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

    def __init__(self, agent: str, gains: Gains, m: int, rng: np.random.Generator) -> None:
        super().__init__(agent, gains, m, rng)
        assert isinstance(gains, RiseGains)
        # The law is evaluated in plain float arithmetic on lists (m is a handful of
        # coordinates: numpy's per-call overhead would dominate), with exactly the operations
        # and order of the vector form, so the result is bit-identical to it.
        self._kp1 = gains.k + 1
        self._kp1_alpha2 = (gains.k + 1) * gains.alpha2
        self._nu = [0.0] * m
        self._e2_0: list[float] | None = None
        self._e2 = [0.0] * m
        self._own = [0.0] * m  # chi sgn(e2), as published

    # The integrator and error states, as arrays (for inspection and resetting).
    @property
    def nu(self) -> np.ndarray:
        return np.array(self._nu)

    @nu.setter
    def nu(self, value: np.ndarray) -> None:
        self._nu = np.asarray(value, dtype=float).tolist()

    @property
    def e2(self) -> np.ndarray:
        return np.array(self._e2)

    @property
    def e2_0(self) -> np.ndarray | None:
        return None if self._e2_0 is None else np.array(self._e2_0)

    def publish(self, inbox: Inbox) -> dict[str, list[float]]:
        g = self.gains
        alpha1, chi = g.alpha1, g.chi
        e1, e1d = consensus_terms_pair(inbox, "q", inbox.q.tolist(), "qd", inbox.qd.tolist())
        if self.m == 2:  # unrolled (the same operations as the general lines below)
            (x0, x1), (y0, y1) = e1, e1d
            e20, e21 = y0 + alpha1 * x0, y1 + alpha1 * x1
            e2 = [e20, e21]
            own = [chi * sign(e20), chi * sign(e21)]
        else:
            e2 = [xd + alpha1 * x for xd, x in zip(e1d, e1, strict=True)]
            own = [chi * sign(x) for x in e2]
        self._e2, self._own = e2, own
        return {"chi_sgn_e2": own}  # the network sends a read-only array copy

    def control(self, inbox: Inbox) -> np.ndarray:
        e2, own, nu = self._e2, self._own, self._nu
        if self._e2_0 is None:
            self._e2_0 = list(e2)
        e2_0 = self._e2_0
        kp1, kp1_alpha2 = self._kp1, self._kp1_alpha2
        b = sum(inbox.b.values())
        nb = neighbour_terms(inbox, "chi_sgn_e2", own)
        dt = inbox.dt
        if self.m == 2:  # unrolled (the same operations as the general lines below)
            (x0, x1), (z0, z1), (n0, n1), (o0, o1), (s0, s1) = e2, e2_0, nu, own, nb
            self._nu = [
                n0 + dt * (kp1_alpha2 * x0 + b * o0 + s0),
                n1 + dt * (kp1_alpha2 * x1 + b * o1 + s1),
            ]
            return np.array([kp1 * (x0 - z0) + n0, kp1 * (x1 - z1) + n1])
        u = [kp1 * (x - x0) + n for x, x0, n in zip(e2, e2_0, nu, strict=True)]
        self._nu = [
            n + dt * (kp1_alpha2 * x + b * o + s)
            for n, x, o, s in zip(nu, e2, own, nb, strict=True)
        ]
        return np.array(u)
