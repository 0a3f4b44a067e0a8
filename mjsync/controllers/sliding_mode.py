"""Distributed sliding-mode synchronization, after [2, Sec. IV] (Mei & Ren 2011) — a
reconstruction.

The seed compares its RISE law with [2, Sec. IV] in Table 2-2. [2] is not available here; this
module implements the reconstruction of that family written in shared/facts/baselines.md:

    v_i'   = -beta sgn( sum_j a_ij (v_i - v_j) + b_i (v_i - q_L') )   leader-velocity estimate
    q_ri'  = v_i - alpha ( sum_j a_ij (q_i - q_j) + b_i (q_i - q_L) ) = v_i + alpha e_i
    s_i    = q_i' - q_ri'
    u_i    = -K s_i - beta_s sgn(s_i)                                   model-independent

with e_i the seed's (2-5) and beta > sup ||q_L''||_inf for the estimator to converge. u_i is
discontinuous and chatters, as the seed's Fig. 2-4b shows. Neighbours exchange v_j (published in
round 1) besides (q_j, q_j'); v_i(0) = 0, integrated with forward Euler at the control rate.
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


class SlidingModeGains(Gains):
    alpha: float = Field(gt=0, description="position-consensus gain in q_r'")
    beta: float = Field(gt=0, description="estimator gain, > sup ||q_L''||_inf")
    K: float = Field(gt=0, description="linear gain on s")
    beta_s: float = Field(ge=0, description="switching gain on sgn(s)")


class SlidingMode(Controller):
    name: ClassVar[str] = "sliding_mode"
    GainsModel: ClassVar[type[Gains]] = SlidingModeGains
    publishes: ClassVar[tuple[str, ...]] = ("v",)
    sync_to_one_leader: ClassVar[bool] = True
    lanes: ClassVar[bool] = True

    def __init__(
        self, agent: str, gains: Gains | LaneGains, m: int, rng: np.random.Generator
    ) -> None:
        super().__init__(agent, gains, m, rng)
        self.v: np.ndarray | None = None  # the leader-velocity estimate v_i, 0 at the start

    def publish(self, inbox: Inbox) -> dict[str, np.ndarray]:
        if self.v is None:
            self.v = np.zeros_like(inbox.q)
        return {"v": self.v}  # the network sends a read-only copy

    def control(self, inbox: Inbox) -> np.ndarray:
        g = self.gains
        v = self.v if self.v is not None else np.zeros_like(inbox.q)
        # sum_j a_ij (v_i - v_j) + b_i (v_i - q_L'): the leader's velocity stands for its v
        mismatch = neighbour_sum(inbox, "v", v)
        for leader, b in inbox.b.items():
            mismatch = mismatch + b * (v - inbox.leaders[leader]["qd"])
        e = consensus_error(inbox, "q", inbox.q)
        s = inbox.qd - (v + g.alpha * e)
        u = -g.K * s - g.beta_s * np.sign(s)
        self.v = v - inbox.dt * g.beta * np.sign(mismatch)
        return u
