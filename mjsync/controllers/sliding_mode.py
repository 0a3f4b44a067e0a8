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
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from mjsync.controllers.base import (
    Controller,
    Gains,
    Inbox,
    consensus_terms,
    neighbour_terms,
    sign,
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

    def __init__(self, agent: str, gains: Gains, m: int, rng: np.random.Generator) -> None:
        super().__init__(agent, gains, m, rng)
        # plain float arithmetic on lists, element by element as the vector form (bit-identical
        # to it): for a handful of coordinates numpy's per-call overhead would dominate
        self._v = [0.0] * m

    @property
    def v(self) -> np.ndarray:
        """The leader-velocity estimate v_i."""
        return np.array(self._v)

    def publish(self, inbox: Inbox) -> dict[str, list[float]]:
        return {"v": self._v}  # the network sends a read-only array copy

    def control(self, inbox: Inbox) -> np.ndarray:
        g = self.gains
        assert isinstance(g, SlidingModeGains)
        v = self._v
        # sum_j a_ij (v_i - v_j) + b_i (v_i - q_L'): the leader's velocity stands for its v
        mismatch = neighbour_terms(inbox, "v", v)
        for leader, b in inbox.b.items():
            qd_l = inbox.leaders[leader]["qd"].tolist()
            mismatch = [x + b * (vc - y) for x, vc, y in zip(mismatch, v, qd_l, strict=True)]
        e = consensus_terms(inbox, "q", inbox.q.tolist())
        alpha, K, beta_s = g.alpha, g.K, g.beta_s
        s = [y - (vc + alpha * x) for y, vc, x in zip(inbox.qd.tolist(), v, e, strict=True)]
        u = [-K * x - beta_s * sign(x) for x in s]
        step = inbox.dt * g.beta
        self._v = [vc - step * sign(x) for vc, x in zip(v, mismatch, strict=True)]
        return np.array(u)
