"""Neural-network adaptive synchronization, after [1] (Chen & Lewis 2011) — a reconstruction.

The seed compares its RISE law with [1] in Table 2-2. [1] is not available here; this module
implements the reconstruction of that family written in docs/baselines.md:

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

Inner products are sums in index order (the numpy reference sums over a non-last axis, which
numpy adds in order) and the kernel calls numpy's own tanh loop (numpy's vectorised tanh differs
from libm's in the last bits), so kernel and reference agree bit for bit; the robust term's
Frobenius norm agrees to rounding (numpy sums it pairwise).

Gains G: [lam, c, F, kappa, k_z, W_B, hidden, activation (0 tanh, 1 sigmoid)]. State S (per
follower, h = the largest `hidden`): [W (h x m, row-major) | V (n_in x h, row-major)],
n_in = 1 + 4m; V is drawn once per follower from its seeded stream (the same in every lane).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import ClassVar, Literal

import numba
import numpy as np
from pydantic import Field

from mjsync.controllers.base import Gains, Law, consensus, consensus_at, weight_sum, weight_sum_at
from mjsync.loop.abi import LAW
from mjsync.loop.ffi import call_unary_loop, ufunc_loop

ACTIVATIONS = ("tanh", "sigmoid")
TANH, TANH_DATA = 0, 1  # env: numpy's own float64 tanh loop (ffi.ufunc_loop)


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


@numba.njit(LAW, cache=True)
def nn_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """u_i into out, one Euler step of W_i."""
    m = lead.shape[2] // 3
    n_in = 1 + 4 * m
    hmax = (S.shape[2]) // (m + n_in)
    x = np.empty(n_in)
    r = np.empty(m)
    z = np.empty(hmax)
    ph = np.empty(hmax)
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            lam, c_gain, F, kappa = G[bb, i, 0], G[bb, i, 1], G[bb, i, 2], G[bb, i, 3]
            k_z, W_B, hidden, sigmoid = G[bb, i, 4], G[bb, i, 5], int(G[bb, i, 6]), G[bb, i, 7]
            x[0] = 1.0
            for c in range(m):
                e = consensus_at(bb, i, c, X, 0, inbox, a, eoff, lead, 0, b, poff)
                ed = consensus_at(bb, i, c, X, m, inbox, a, eoff, lead, m, b, poff)
                r[c] = ed + lam * e
                x[1 + c], x[1 + m + c] = X[bb, i, c], X[bb, i, m + c]
                x[1 + 2 * m + c], x[1 + 3 * m + c] = e, ed
            W0, V0 = 0, hmax * m
            for h in range(hidden):
                zh = x[0] * S[bb, i, V0 + h]
                for k in range(1, n_in):
                    zh += x[k] * S[bb, i, V0 + k * hmax + h]
                z[h] = 0.5 * zh if sigmoid != 0.0 else zh
            call_unary_loop(env[TANH], env[TANH_DATA], z.ctypes.data, ph.ctypes.data, hidden)
            if sigmoid != 0.0:
                for h in range(hidden):
                    ph[h] = 0.5 + 0.5 * ph[h]
            norm = 0.0
            if k_z > 0.0:
                for h in range(hidden):
                    for c in range(m):
                        w = S[bb, i, W0 + h * m + c]
                        norm += w * w
                norm = math.sqrt(norm)
            weight = weight_sum_at(bb, i, a, eoff) + weight_sum_at(bb, i, b, poff)
            for c in range(m):
                wph = S[bb, i, W0 + c] * ph[0]
                for h in range(1, hidden):
                    wph += S[bb, i, W0 + h * m + c] * ph[h]
                u = c_gain * r[c] + wph
                if k_z > 0.0:
                    u = u + k_z * (norm + W_B) * r[c]
                out[bb, i, c] = u
            for h in range(hidden):
                for c in range(m):
                    w = S[bb, i, W0 + h * m + c]
                    w_dot = F * (ph[h] * r[c]) * weight - kappa * F * w
                    S[bb, i, W0 + h * m + c] = w + dt * w_dot


class NNAdaptive(Law):
    name: ClassVar[str] = "nn_adaptive"
    GainsModel: ClassVar[type[Gains]] = NNGains
    sync_to_one_leader: ClassVar[bool] = True
    description: ClassVar[str] = "neural-network adaptive after [1] (reconstruction)"
    control_kernel: ClassVar[object] = staticmethod(nn_control)

    def env(self) -> np.ndarray:
        return np.array(ufunc_loop(np.tanh), dtype=np.int64)

    @property
    def n_in(self) -> int:
        return 1 + 4 * self.m

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, NNGains)
        return [g.lam, g.c, g.F, g.kappa, g.k_z, g.W_B, float(g.hidden),
                float(ACTIVATIONS.index(g.activation))]  # fmt: skip

    @staticmethod
    def _hmax(gains: Sequence[Sequence[Gains]]) -> int:
        return max(g.hidden for lane in gains for g in lane)  # type: ignore[attr-defined]

    def n_state(self, gains: Sequence[Sequence[Gains]]) -> int:
        return self._hmax(gains) * (self.m + self.n_in)

    def first_layer(self, g: NNGains, rng: np.random.Generator) -> np.ndarray:
        """V (n_in, hidden) ~ U(-v_scale, v_scale) / sqrt(n_in), from the follower's stream."""
        return rng.uniform(-g.v_scale, g.v_scale, (self.n_in, g.hidden)) / np.sqrt(self.n_in)

    def initial_state(self, gains, rngs):
        hmax = self._hmax(gains)
        S = np.zeros((len(gains), len(gains[0]), self.n_state(gains)))
        for bb, lane in enumerate(gains):
            for i, g in enumerate(lane):
                V = np.zeros((self.n_in, hmax))
                V[:, : g.hidden] = self.first_layer(g, _fresh(rngs[i]))
                S[bb, i, hmax * self.m :] = V.reshape(-1)
        return S

    def _split(self, S: np.ndarray, hmax: int) -> tuple[np.ndarray, np.ndarray]:
        B, N = S.shape[:2]
        W = S[..., : hmax * self.m].reshape(B, N, hmax, self.m)
        V = S[..., hmax * self.m :].reshape(B, N, self.n_in, hmax)
        return W, V

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m = self.m
        hmax = S.shape[2] // (m + self.n_in)
        q, qd = X[..., :m], X[..., m : 2 * m]
        e = consensus(q, inbox[..., :m], a, eoff, lead[..., :m], b, poff)
        ed = consensus(qd, inbox[..., m : 2 * m], a, eoff, lead[..., m : 2 * m], b, poff)
        lam, c, F, kappa, k_z, W_B = (G[..., j : j + 1] for j in range(6))
        r = ed + lam * e
        x = np.concatenate((np.ones((*q.shape[:-1], 1)), q, qd, e, ed), axis=-1)
        W, V = self._split(S.copy(), hmax)
        z = (x[..., :, None] * V).sum(axis=-2)  # V^T x, (B, N, hmax)
        sigmoid = G[..., 7:8] != 0.0
        ph = np.where(sigmoid, 0.5 + 0.5 * np.tanh(0.5 * z), np.tanh(z))
        ph = np.where(np.arange(hmax) < G[..., 6:7], ph, 0.0)  # units beyond `hidden` are off
        u = c * r + (W * ph[..., :, None]).sum(axis=-2)  # c r + W^T phi
        norm = np.sqrt((W * W).sum(axis=(-2, -1)))[..., None]
        u = np.where(k_z > 0.0, u + k_z * (norm + W_B) * r, u)
        weight = weight_sum(a, eoff) + weight_sum(b, poff)  # d_i + b_i
        Fc, kc = F[..., None], kappa[..., None]
        W_dot = Fc * (ph[..., :, None] * r[..., None, :]) * weight[..., None] - kc * Fc * W
        W_new = W + dt * W_dot  # W' = F phi r^T (d_i + b_i) - kappa F W, one Euler step
        S = S.copy()
        S[..., : hmax * m] = W_new.reshape(S.shape[0], S.shape[1], -1)
        return u, S


def _fresh(rng: np.random.Generator) -> np.random.Generator:
    """A generator in the state `rng` is in now (so that every lane draws the same numbers)."""
    g = np.random.Generator(type(rng.bit_generator)())
    g.bit_generator.state = rng.bit_generator.state
    return g
