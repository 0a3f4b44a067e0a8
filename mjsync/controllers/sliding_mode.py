"""Distributed sliding-mode synchronization, after [2, Sec. IV] (Mei & Ren 2011) — a
reconstruction.

The seed compares its RISE law with [2, Sec. IV] in Table 2-2. [2] is not available here; this
module implements the reconstruction of that family written in docs/baselines.md:

    v_i'   = -beta sgn( sum_j a_ij (v_i - v_j) + b_i (v_i - q_L') )   leader-velocity estimate
    q_ri'  = v_i - alpha ( sum_j a_ij (q_i - q_j) + b_i (q_i - q_L) ) = v_i + alpha e_i
    s_i    = q_i' - q_ri'
    u_i    = -K s_i - beta_s sgn(s_i)                                   model-independent

with e_i the seed's (2-5) and beta > sup ||q_L''||_inf for the estimator to converge. u_i is
discontinuous and chatters, as the seed's Fig. 2-4b shows. Neighbours exchange v_j (published in
round 1) besides (q_j, q_j'); v_i(0) = 0, integrated with forward Euler at the control rate.

Gains G: [alpha, beta, K, beta_s]. State S: [v (m)].
"""

from __future__ import annotations

from typing import ClassVar

import numba
import numpy as np
from pydantic import Field

from mjsync.controllers.base import (
    Gains,
    Law,
    consensus,
    consensus_at,
    neighbour_sum,
    neighbour_sum_at,
    receivers,
    segment_sum,
    sign,
)
from mjsync.loop.abi import LAW


class SlidingModeGains(Gains):
    alpha: float = Field(gt=0, description="position-consensus gain in q_r'")
    beta: float = Field(gt=0, description="estimator gain, > sup ||q_L''||_inf")
    K: float = Field(gt=0, description="linear gain on s")
    beta_s: float = Field(ge=0, description="switching gain on sgn(s)")


@numba.njit(LAW, cache=True)
def smc_publish(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """v_i into the published fields."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            for c in range(m):
                out[bb, i, 2 * m + c] = S[bb, i, c]


@numba.njit(LAW, cache=True)
def smc_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """u_i into out, one Euler step of v_i."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            alpha, beta, K, beta_s = G[bb, i, 0], G[bb, i, 1], G[bb, i, 2], G[bb, i, 3]
            for c in range(m):
                v = S[bb, i, c]
                mismatch = neighbour_sum_at(bb, i, v, 2 * m + c, inbox, a, eoff)
                for p in range(poff[i], poff[i + 1]):  # the leader's q_L' stands for its v
                    mismatch = mismatch + b[bb, p] * (v - lead[bb, p, m + c])
                e = consensus_at(bb, i, c, X, 0, inbox, a, eoff, lead, 0, b, poff)
                s = X[bb, i, m + c] - (v + alpha * e)
                out[bb, i, c] = -K * s - beta_s * sign(s)
                S[bb, i, c] = v - dt * beta * sign(mismatch)


class SlidingMode(Law):
    name: ClassVar[str] = "sliding_mode"
    GainsModel: ClassVar[type[Gains]] = SlidingModeGains
    publishes: ClassVar[tuple[str, ...]] = ("v",)
    sync_to_one_leader: ClassVar[bool] = True
    description: ClassVar[str] = "distributed sliding mode after [2, Sec. IV] (reconstruction)"
    publish_kernel: ClassVar[object] = staticmethod(smc_publish)
    control_kernel: ClassVar[object] = staticmethod(smc_control)

    def n_state(self, gains):
        return self.m

    def reference_publish(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        return S[..., : self.m].copy(), S.copy()

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        alpha, beta, K, beta_s = (G[..., j : j + 1] for j in range(4))
        v = S[..., :m]
        # sum_j a_ij (v_i - v_j) + b_i (v_i - q_L'): the leader's velocity stands for its v
        mismatch = segment_sum(
            b[..., None] * (v[:, receivers(poff)] - lead[..., m : 2 * m]),
            poff,
            into=neighbour_sum(v, inbox[..., 2 * m : 3 * m], a, eoff),
        )
        e = consensus(X[..., :m], inbox[..., :m], a, eoff, lead[..., :m], b, poff)
        s = X[..., m : 2 * m] - (v + alpha * e)
        u = -K * s - beta_s * np.sign(s)
        return u, v - dt * beta * np.sign(mismatch)
