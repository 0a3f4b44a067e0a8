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

The inner products V^T x and W^T phi are elementwise products summed over an axis that is not
the last (numpy adds those terms in order), not a library matrix product, so that a lane's
numbers do not depend on how many lanes run together. Serves lanes (`controllers.base`).
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from mjsync.controllers.base import Controller, Gains, Inbox, LaneGains, consensus_error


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
    lanes: ClassVar[bool] = True

    def __init__(
        self, agent: str, gains: Gains | LaneGains, m: int, rng: np.random.Generator
    ) -> None:
        super().__init__(agent, gains, m, rng)
        g = self.gains
        n_in = 1 + 4 * m  # V: drawn once from this agent's seeded stream
        self.V = rng.uniform(-g.v_scale, g.v_scale, (n_in, g.hidden)) / np.sqrt(n_in)
        self.V.setflags(write=False)
        self.W: np.ndarray | None = None  # output weights, (..., hidden, m); 0 at the start

    def phi(self, x: np.ndarray) -> np.ndarray:
        """act(V^T x), (..., hidden), of the inputs x = [1, q, q', e, e'], (..., n_in)."""
        z = (x[..., :, None] * self.V).sum(axis=-2)
        if self.gains.activation == "tanh":
            return np.tanh(z)
        return 0.5 + 0.5 * np.tanh(0.5 * z)  # the logistic function, without overflow

    def control(self, inbox: Inbox) -> np.ndarray:
        g = self.gains
        q, qd = inbox.q, inbox.qd
        e = consensus_error(inbox, "q", q)
        ed = consensus_error(inbox, "qd", qd)
        r = ed + g.lam * e
        one = np.ones((*q.shape[:-1], 1))
        ph = self.phi(np.concatenate((one, q, qd, e, ed), axis=-1))
        W = self.W if self.W is not None else np.zeros((*q.shape[:-1], g.hidden, q.shape[-1]))
        u = g.c * r + (W * ph[..., :, None]).sum(axis=-2)  # c r + W^T phi
        if g.k_z > 0:
            norm = np.sqrt((W * W).sum(axis=(-2, -1)))[..., None]
            u = u + g.k_z * (norm + g.W_B) * r
        # W' = F phi r^T (d_i + b_i) - kappa F W, one forward-Euler step
        weight = sum(inbox.a.values()) + sum(inbox.b.values())
        F = _col(g.F)
        W_dot = F * (ph[..., :, None] * r[..., None, :]) * weight - _col(g.kappa) * F * W
        self.W = W + inbox.dt * W_dot
        return u


def _col(gain: float | np.ndarray) -> float | np.ndarray:
    """A lane gain (B, 1) as (B, 1, 1), to broadcast against (B, hidden, m); a number as is."""
    return gain[..., None] if isinstance(gain, np.ndarray) else gain
