"""Decentralized robust containment: the seed's (3-3), (3-5), (3-8), (3-9) (Chapter 3).

    e1_i = sum_{j in N_Fi} a_ij (q_i - q_j) + sum_l b_il (q_i - q_l)                   (3-3)
    e2_i = e1_i' + alpha1_i e1_i                                                       (3-5)
    u_i  = sum_j a_ij (P_j - P_i) - b_ii P_i + nu_i,          P = (k_s + I) e2           (3-8)
    nu_i' = sum_j a_ij (A_j - A_i) + sum_j a_ij (X_j - X_i) - b_ii A_i - b_ii X_i,       (3-9)
            A = alpha2 (k_s + I) e2,  X = chi sgn(e2),  nu_i(0) = 0

with b_ii = sum_l b_il (several leaders), k_s and chi diagonal (one gain per coordinate, or
one number for all). Each agent publishes P, A and X in round 1 ("ks_e2", "alpha2_ks_e2",
"chi_sgn_e2"), so the sums use its neighbours' as received: nothing of a neighbour's gains is
needed. e1' uses the sensed and communicated velocities; nu is forward Euler at the control
rate (u at step k uses nu_k). Note the sign of (3-3): e1 is minus Chapter 2's (2-5).

Gains G: [k_s (m) | chi (m) | alpha1 | alpha2]. State S: [nu (m) | e2 (m)].
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numba
import numpy as np
from pydantic import Field, NonNegativeFloat, PositiveFloat

from mjsync.controllers.base import (
    Gains,
    Law,
    consensus,
    consensus_pair_at,
    neighbour_sum,
    neighbour_sum_at,
    sign,
    weight_sum,
    weight_sum_at,
)
from mjsync.loop.abi import LAW


class ContainmentGains(Gains):
    k: PositiveFloat | list[PositiveFloat] = Field(
        description="k_s,i of (3-8): one number, or one per coordinate (diagonal)"
    )
    chi: NonNegativeFloat | list[NonNegativeFloat] = Field(
        description="chi_i of (3-9): one number, or one per coordinate (diagonal)"
    )
    alpha1: float = Field(gt=0, description="alpha_1,i of (3-5)")
    alpha2: float = Field(gt=0, description="alpha_2,i of (3-9)")


@numba.njit(LAW, cache=True)
def containment_publish(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env,
                        out):  # fmt: skip
    """e2 (3-5) into S; P, A, X of (3-8), (3-9) into the published fields of out (= X)."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            alpha1, alpha2 = G[bb, i, 2 * m], G[bb, i, 2 * m + 1]
            for c in range(m):
                s, sd = consensus_pair_at(bb, i, c, X, inbox, a, eoff, lead, b, poff, m)
                e2 = -sd + alpha1 * -s  # e1 = -(2-5)
                S[bb, i, m + c] = e2
                p = (G[bb, i, c] + 1.0) * e2
                out[bb, i, 2 * m + c] = p
                out[bb, i, 3 * m + c] = alpha2 * p
                out[bb, i, 4 * m + c] = G[bb, i, m + c] * sign(e2)


@numba.njit(LAW, cache=True)
def containment_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env,
                        out):  # fmt: skip
    """u (3-8) into out, one Euler step of nu (3-9)."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            b_i = weight_sum_at(bb, i, b, poff)
            for c in range(m):
                fp, fa, fx = 2 * m + c, 3 * m + c, 4 * m + c
                p, pa, px = X[bb, i, fp], X[bb, i, fa], X[bb, i, fx]
                # sum_j a_ij (y_j - y_i) = -neighbour_sum_at (negation is exact)
                sp = -neighbour_sum_at(bb, i, p, fp, inbox, a, eoff)
                sa = -neighbour_sum_at(bb, i, pa, fa, inbox, a, eoff)
                sx = -neighbour_sum_at(bb, i, px, fx, inbox, a, eoff)
                nu = S[bb, i, c]
                out[bb, i, c] = sp - b_i * p + nu
                S[bb, i, c] = nu + dt * (sa + sx - b_i * pa - b_i * px)


class Containment(Law):
    name: ClassVar[str] = "containment"
    GainsModel: ClassVar[type[Gains]] = ContainmentGains
    publishes: ClassVar[tuple[str, ...]] = ("ks_e2", "alpha2_ks_e2", "chi_sgn_e2")
    containment: ClassVar[bool] = True  # Assumption 3.5, any number of leaders
    description: ClassVar[str] = "decentralized robust containment, (3-8), (3-9)"
    publish_kernel: ClassVar[object] = staticmethod(containment_publish)
    control_kernel: ClassVar[object] = staticmethod(containment_control)

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, ContainmentGains)
        return [*self.diagonal("k", g.k), *self.diagonal("chi", g.chi), g.alpha1, g.alpha2]

    def n_state(self, gains: Sequence[Sequence[Gains]]) -> int:
        return 2 * self.m

    def reference_publish(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        q, qd = slice(0, m), slice(m, 2 * m)
        e1 = -consensus(X[..., q], inbox[..., q], a, eoff, lead[..., q], b, poff)  # (3-3)
        e1d = -consensus(X[..., qd], inbox[..., qd], a, eoff, lead[..., qd], b, poff)
        e2 = e1d + G[..., 2 * m : 2 * m + 1] * e1  # (3-5)
        S = S.copy()
        S[..., m : 2 * m] = e2
        p = (G[..., :m] + 1.0) * e2
        pub = np.concatenate([p, G[..., 2 * m + 1 : 2 * m + 2] * p,
                              G[..., m : 2 * m] * np.sign(e2)], axis=-1)  # fmt: skip
        return pub, S

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        S = S.copy()
        own = X[..., 2 * m : 5 * m]
        sums = -neighbour_sum(own, inbox[..., 2 * m : 5 * m], a, eoff)  # sum_j a_ij (y_j - y_i)
        b_i = weight_sum(b, poff)
        p, pa, px = own[..., :m], own[..., m : 2 * m], own[..., 2 * m :]
        nu = S[..., :m]
        u = sums[..., :m] - b_i * p + nu  # (3-8)
        nu_dot = sums[..., m : 2 * m] + sums[..., 2 * m :] - b_i * pa - b_i * px  # (3-9)
        S[..., :m] = nu + dt * nu_dot
        return u, S
