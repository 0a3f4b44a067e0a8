"""Decentralized RISE synchronization and formation: the seed's (2-5), (2-6), (2-13), (2-14),
with the formation error (2-38).

    e1_i = sum_j a_ij ((q_j - q_djL) - (q_i - q_diL)) + b_i (q_L - (q_i - q_diL))      (2-38)
         = sum_j a_ij (q_j - q_i) + b_i (q_L - q_i) + c_i                               (2-5)
    e2_i = e1_i' + alpha1 e1_i                                                         (2-6)
    u_i  = (k + 1) (e2_i - e2_i(0)) + nu_i                                             (2-13)
    nu_i' = (k + 1) alpha2 e2_i + b_i chi sgn(e2_i)
            + sum_j a_ij (chi_i sgn(e2_i) - chi_j sgn(e2_j)),   nu_i(0) = 0             (2-14)

Formation: c_i = sum_j a_ij (q_diL - q_djL) + b_i q_diL is constant, what the seed encodes
into agent i before control (its own offset and its neighbours', `formation_bias`); with every
offset zero, c_i = 0 and the law is synchronization (bit for bit: x + 0.0 is x). The offsets
being constant, e1' needs no term of them. k is diagonal (one gain per coordinate, the seed's
k_i = diag(400, 300, 150) of Sec. 2.5.2) or one number for all.

e1' uses the sensed and communicated velocities. Each agent publishes chi_i sgn(e2_i) in round 1
("chi_sgn_e2"), so the neighbour term uses chi_j sgn(e2_j) as received. nu is integrated with
forward Euler at the control rate: u at step k uses nu_k, then nu_{k+1} = nu_k + dt nu'_k.
With several pinned leaders b_i is the sum of the pin weights (the seed has one leader).

Gains G: [k (m) | alpha1 | alpha2 | chi | c (m)]. State S: [nu (m) | e2(0) (m) | e2 (m) |
started].
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numba
import numpy as np
from pydantic import Field, PositiveFloat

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


class RiseGains(Gains):
    k: PositiveFloat | list[PositiveFloat] = Field(
        description="k_i of (2-13): one number, or one per coordinate (diagonal)"
    )
    alpha1: float = Field(gt=0, description="alpha_1,i of (2-6); (2-28) asks > 1/2")
    alpha2: float = Field(gt=0, description="alpha_2,i of (2-14); (2-28) asks > 1/2")
    chi: float = Field(ge=0, description="chi_i of (2-14); (2-29) bounds it below")


@numba.njit(LAW, cache=True)
def rise_publish(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """e2 (2-6) into S, chi sgn(e2) into the published fields of out (= X)."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            alpha1, chi = G[bb, i, m], G[bb, i, m + 2]
            for c in range(m):
                e1, e1d = consensus_pair_at(bb, i, c, X, inbox, a, eoff, lead, b, poff, m)
                e1 = e1 + G[bb, i, m + 3 + c]  # (2-38)
                e2 = e1d + alpha1 * e1
                S[bb, i, 2 * m + c] = e2
                out[bb, i, 2 * m + c] = chi * sign(e2)


@numba.njit(LAW, cache=True)
def rise_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """u (2-13) into out, one Euler step of nu (2-14)."""
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            alpha2 = G[bb, i, m + 1]
            if S[bb, i, 3 * m] == 0.0:
                for c in range(m):
                    S[bb, i, m + c] = S[bb, i, 2 * m + c]
                S[bb, i, 3 * m] = 1.0
            b_i = weight_sum_at(bb, i, b, poff)
            for c in range(m):
                kp1 = G[bb, i, c] + 1.0
                nu, e2, e2_0 = S[bb, i, c], S[bb, i, 2 * m + c], S[bb, i, m + c]
                own = X[bb, i, 2 * m + c]
                nb = neighbour_sum_at(bb, i, own, 2 * m + c, inbox, a, eoff)
                out[bb, i, c] = kp1 * (e2 - e2_0) + nu
                S[bb, i, c] = nu + dt * (kp1 * alpha2 * e2 + b_i * own + nb)


class Rise(Law):
    name: ClassVar[str] = "rise"
    GainsModel: ClassVar[type[Gains]] = RiseGains
    publishes: ClassVar[tuple[str, ...]] = ("chi_sgn_e2",)
    sync_to_one_leader: ClassVar[bool] = True  # Assumption 2.5, one leader
    description: ClassVar[str] = "decentralized RISE synchronization, (2-13), (2-14)"
    formation: ClassVar[bool] = True
    publish_kernel: ClassVar[object] = staticmethod(rise_publish)
    control_kernel: ClassVar[object] = staticmethod(rise_control)

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, RiseGains)
        return [*self.diagonal("k", g.k), g.alpha1, g.alpha2, g.chi]

    def n_state(self, gains: Sequence[Sequence[Gains]]) -> int:
        return 3 * self.m + 1

    def reference_publish(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        q, qd = slice(0, m), slice(m, 2 * m)
        c_i = G[..., m + 3 : 2 * m + 3]
        e1 = consensus(X[..., q], inbox[..., q], a, eoff, lead[..., q], b, poff) + c_i  # (2-38)
        e1d = consensus(X[..., qd], inbox[..., qd], a, eoff, lead[..., qd], b, poff)
        e2 = e1d + G[..., m : m + 1] * e1  # (2-6)
        S = S.copy()
        S[..., 2 * m : 3 * m] = e2
        return G[..., m + 2 : m + 3] * np.sign(e2), S

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        S = S.copy()
        nu, e2_0, e2 = S[..., :m], S[..., m : 2 * m], S[..., 2 * m : 3 * m]
        first = S[..., 3 * m] == 0.0
        e2_0[first] = e2[first]
        S[..., 3 * m] = 1.0
        kp1 = G[..., :m] + 1.0
        own = X[..., 2 * m : 3 * m]  # chi_i sgn(e2_i)
        nb = neighbour_sum(own, inbox[..., 2 * m : 3 * m], a, eoff)
        u = kp1 * (e2 - e2_0) + nu  # (2-13)
        nu_dot = kp1 * G[..., m + 1 : m + 2] * e2 + weight_sum(b, poff) * own + nb  # (2-14)
        S[..., :m] = nu + dt * nu_dot
        return u, S
