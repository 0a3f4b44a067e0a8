"""Neural-network adaptive synchronization, after [1] (Chen & Lewis 2011) — a reconstruction.

The seed compares its RISE law with [1] in Table 2-2. [1] is not available here; this module
implements the reconstruction of that family written in shared/facts/baselines.md:

    e_i  = sum_j a_ij (q_j - q_i) + b_i (q_L - q_i)        (the seed's (2-5))
    r_i  = e_i' + lambda e_i
    x_i  = [1, q_i, q_i', e_i, e_i']
    phi  = act(V^T x_i),  V fixed random first-layer weights (seeded), act = tanh or sigmoid
    u_i  = c r_i + W_i^T phi(x_i) + k_z (||W_i||_F + W_B) r_i      (robust term: k_z = 0 default)
    W_i' = F phi r_i^T (d_i + b_i) - kappa F W_i,   d_i = sum_j a_ij    (sigma-modification)

W_i(0) = 0, integrated with forward Euler at the control rate (u_k uses W_k). The result of
[1] is uniformly ultimately bounded, not asymptotic: a residual error remains (the seed's
Fig. 2-2a). The robust term is added with the sign that pushes along r_i (the stabilizing
direction of c r_i); the facts write it as an optional term whose sign they leave implicit.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from mjsync.controllers.base import Controller, Gains, Inbox, consensus_error


class NNGains(Gains):
    lam: float = Field(gt=0, description="lambda of r = e' + lambda e (typical 5-10)")
    c: float = Field(gt=0, description="feedback gain on r (typical 20-100)")
    F: float = Field(gt=0, description="weight adaptation gain (typical 10-50)")
    kappa: float = Field(ge=0, description="sigma-modification (typical 0.01-0.1)")
    hidden: int = Field(8, ge=1, le=64, description="hidden units (6-10)")
    activation: Literal["tanh", "sigmoid"] = "tanh"
    k_z: float = Field(0.0, ge=0, description="robust term gain (off by default)")
    W_B: float = Field(0.0, ge=0, description="bound on ||W|| in the robust term")
    v_scale: float = Field(1.0, gt=0, description="first-layer weights ~ U(-v, v) / sqrt(n_in)")


class NNAdaptive(Controller):
    name: ClassVar[str] = "nn_adaptive"
    GainsModel: ClassVar[type[Gains]] = NNGains
    sync_to_one_leader: ClassVar[bool] = True

    def __init__(self, agent: str, gains: Gains, m: int, rng: np.random.Generator) -> None:
        super().__init__(agent, gains, m, rng)
        assert isinstance(gains, NNGains)
        n_in = 1 + 4 * m  # V: drawn once from this agent's seeded stream
        self.V = rng.uniform(-gains.v_scale, gains.v_scale, (n_in, gains.hidden)) / np.sqrt(n_in)
        self.W = np.zeros((gains.hidden, m))

    def phi(self, x: np.ndarray) -> np.ndarray:
        z = x @ self.V
        if self.gains.activation == "tanh":  # type: ignore[attr-defined]
            return np.tanh(z)
        return 1.0 / (1.0 + np.exp(-z))

    def control(self, inbox: Inbox) -> np.ndarray:
        g = self.gains
        assert isinstance(g, NNGains)
        e = consensus_error(inbox, "q", inbox.q)
        ed = consensus_error(inbox, "qd", inbox.qd)
        r = ed + g.lam * e
        x = np.concatenate(([1.0], inbox.q, inbox.qd, e, ed))
        ph = self.phi(x)
        u = g.c * r + self.W.T @ ph
        if g.k_z > 0:
            u = u + g.k_z * (np.linalg.norm(self.W) + g.W_B) * r
        weight = sum(inbox.a.values()) + sum(inbox.b.values())
        W_dot = g.F * np.outer(ph, r) * weight - g.kappa * g.F * self.W
        self.W = self.W + inbox.dt * W_dot
        return u
