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

import math
from math import fsum
from operator import mul
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from mjsync.controllers.base import Controller, Gains, Inbox, consensus_terms_pair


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
        self.V.setflags(write=False)
        # Speed: V^T x is one numpy product; the rest of the law runs in plain float
        # arithmetic on lists (a plant has a handful of coordinates and 6-10 hidden units, where
        # numpy's per-call overhead would dominate), its inner products by math.fsum (exactly
        # rounded: the same bits on every Python version).
        self._W_cols = [[0.0] * gains.hidden for _ in range(m)]  # W as [m][hidden]
        self._act = math.tanh if gains.activation == "tanh" else _sigmoid

    @property
    def W(self) -> np.ndarray:
        """The output-layer weights W_i, shape (hidden, m)."""
        return np.array(self._W_cols).T

    def phi(self, x: list[float]) -> list[float]:
        """act(V^T x) of the input vector x = [1, q, q', e, e']."""
        z = _array(x) @ self.V
        if self._act is math.tanh:
            return _tanh(z).tolist()
        return [_sigmoid(zh) for zh in z.tolist()]

    def control(self, inbox: Inbox) -> np.ndarray:
        g = self.gains
        assert isinstance(g, NNGains)
        q, qd = inbox.q.tolist(), inbox.qd.tolist()
        e, ed = consensus_terms_pair(inbox, "q", q, "qd", qd)
        lam, c = g.lam, g.c
        r = [y + lam * x for y, x in zip(ed, e, strict=True)]
        ph = self.phi([1.0, *q, *qd, *e, *ed])
        W_cols = self._W_cols
        u = [c * rj + fsum(map(mul, w, ph)) for rj, w in zip(r, W_cols, strict=True)]
        if g.k_z > 0:
            robust = g.k_z * (math.sqrt(fsum(w * w for col in W_cols for w in col)) + g.W_B)
            u = [uj + robust * rj for uj, rj in zip(u, r, strict=True)]
        # W' = F phi r^T (d_i + b_i) - kappa F W, one forward-Euler step
        Fw = g.F * (sum(inbox.a.values()) + sum(inbox.b.values()))
        kF, dt = g.kappa * g.F, inbox.dt
        self._W_cols = [
            [w + dt * (Fw * p * rj - kF * w) for w, p in zip(col, ph, strict=True)]
            for rj, col in zip(r, W_cols, strict=True)
        ]
        return np.array(u)


_array, _tanh = np.array, np.tanh


def _sigmoid(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-z)) if z >= 0.0 else math.exp(z) / (1.0 + math.exp(z))
