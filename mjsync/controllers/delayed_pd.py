"""Communication-delayed PD with self-delayed feedback: the seed's (4-2), (4-3), (4-4).

    e_tau,i = kappa1 / |N_i| sum_j a_ij (q_j(t - tau_ji) - q_i(t))
            + kappa1 b_i (q_L(t - tau_Li) - q_i(t))
            + kappa2 / |N_i| sum_j a_ij (q_j(t - tau_ji) - q_i(t - tau_hat_ji))
            + kappa2 b_i (q_L(t - tau_Li) - q_i(t - tau_hat_Li))                        (4-2)
    r_tau,i = the same of the velocities + lambda e_tau,i                               (4-3)
    u_i     = k r_tau,i                                                                 (4-4)

kappa1 + kappa2 = 1. The delayed q_j, q_j' are the messages as received (the channels delay
them); q_i(t - tau_hat_ji) is the agent's own history read at its estimate of that channel's
delay: the echo rows of its inbox (`self_delay`: rows E + e for follower edge e, 2E + p for pin
p, `mjsync.channels.echo`). |N_i| counts follower neighbours; without any, their sums are 0.
With several pins, each adds its own b term.

`kappa_rule: per_channel` (the seed's Sec. 4.6 idea, beyond it): kappa2 is spread over the
channels by their estimates, kappa2_ij = kappa2 tau_hat_min,i / tau_hat_ij, kappa1_ij =
1 - kappa2_ij, with tau_hat_min,i the smallest estimate of i's in-channels (a channel estimated
at 0 keeps kappa2): the self-delayed share shrinks on the slower channels, where it costs the
most stability margin (docs/delays.md). The estimate of a channel is read from its echo's
stamp, tau_hat = t - stamp.

Gains G: [k | lambda | kappa1 | kappa2 | per_channel (0 or 1)]. No state.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numba
import numpy as np
from pydantic import Field, model_validator

from mjsync.controllers.base import Gains, Law, receivers, segment_sum
from mjsync.loop.abi import LAW

KAPPA_SUM_TOL = 1e-9


class DelayedPDGains(Gains):
    k: float = Field(gt=0, description="k of (4-4)")
    lam: float = Field(gt=0, description="lambda of (4-3)")
    kappa1: float | None = Field(None, ge=0, le=1, description="weight of feedback without "
                                 "self-delay, (4-2)")  # fmt: skip
    kappa2: float | None = Field(None, ge=0, le=1, description="weight of self-delayed "
                                 "feedback; kappa1 + kappa2 = 1")  # fmt: skip
    kappa_rule: Literal["uniform", "per_channel"] = Field(
        "uniform", description="per_channel: kappa2 spread by the channels' delay estimates"
    )

    @model_validator(mode="after")
    def _kappas(self) -> DelayedPDGains:
        if self.kappa1 is None and self.kappa2 is None:
            raise ValueError("give kappa1 or kappa2 (kappa1 + kappa2 = 1)")
        both = self.kappa1 is not None and self.kappa2 is not None
        if both and abs(self.kappa1 + self.kappa2 - 1.0) > KAPPA_SUM_TOL:  # type: ignore[operator]
            raise ValueError(
                f"kappa1 + kappa2 must be 1, got {self.kappa1} + {self.kappa2} = "
                f"{self.kappa1 + self.kappa2}"  # type: ignore[operator]
            )
        return self

    def kappas(self) -> tuple[float, float]:
        if self.kappa1 is None:
            assert self.kappa2 is not None
            return 1.0 - self.kappa2, self.kappa2
        return self.kappa1, 1.0 - self.kappa1 if self.kappa2 is None else self.kappa2


@numba.njit(cache=True, inline="always")
def channel_kappas(k1, k2, per_channel, tau_hat, tau_min):
    """(kappa1, kappa2) of one channel (see the module docstring)."""
    if per_channel == 0.0 or tau_hat <= 0.0:
        return k1, k2
    k2e = k2 * (tau_min / tau_hat)
    return 1.0 - k2e, k2e


@numba.njit(LAW, cache=True)
def delayed_pd_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env,
                       out):  # fmt: skip
    """u (4-4) into out."""
    m = lead.shape[2] // 3
    N = X.shape[1]
    E = eoff[N]
    for bb in range(X.shape[0]):
        for i in range(N):
            k, lam, k1, k2, rule = G[bb, i, 0], G[bb, i, 1], G[bb, i, 2], G[bb, i, 3], G[bb, i, 4]
            n_i = eoff[i + 1] - eoff[i]
            w = 1.0 / n_i if n_i > 0 else 0.0
            tau_min = np.inf
            for e in range(eoff[i], eoff[i + 1]):
                tau_min = min(tau_min, t - inbox_t[bb, E + e])
            for p in range(poff[i], poff[i + 1]):
                tau_min = min(tau_min, t - inbox_t[bb, 2 * E + p])
            for c in range(m):
                own, own_d = X[bb, i, c], X[bb, i, m + c]
                s1, s2, s1d, s2d = 0.0, 0.0, 0.0, 0.0
                for e in range(eoff[i], eoff[i + 1]):
                    k1e, k2e = channel_kappas(k1, k2, rule, t - inbox_t[bb, E + e], tau_min)
                    x, xd = inbox[bb, e, c], inbox[bb, e, m + c]
                    s1 += a[bb, e] * k1e * (x - own)
                    s2 += a[bb, e] * k2e * (x - inbox[bb, E + e, c])
                    s1d += a[bb, e] * k1e * (xd - own_d)
                    s2d += a[bb, e] * k2e * (xd - inbox[bb, E + e, m + c])
                p1, p2, p1d, p2d = 0.0, 0.0, 0.0, 0.0
                for p in range(poff[i], poff[i + 1]):
                    k1e, k2e = channel_kappas(k1, k2, rule, t - inbox_t[bb, 2 * E + p], tau_min)
                    x, xd = lead[bb, p, c], lead[bb, p, m + c]
                    p1 += b[bb, p] * k1e * (x - own)
                    p2 += b[bb, p] * k2e * (x - inbox[bb, 2 * E + p, c])
                    p1d += b[bb, p] * k1e * (xd - own_d)
                    p2d += b[bb, p] * k2e * (xd - inbox[bb, 2 * E + p, m + c])
                e_tau = w * s1 + p1 + w * s2 + p2  # (4-2)
                r_tau = w * s1d + p1d + w * s2d + p2d + lam * e_tau  # (4-3)
                out[bb, i, c] = k * r_tau  # (4-4)


class DelayedPD(Law):
    name: ClassVar[str] = "delayed_pd"
    GainsModel: ClassVar[type[Gains]] = DelayedPDGains
    self_delay: ClassVar[bool] = True
    description: ClassVar[str] = "communication-delayed PD with self-delayed feedback, (4-4)"
    control_kernel: ClassVar[object] = staticmethod(delayed_pd_control)

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, DelayedPDGains)
        k1, k2 = g.kappas()
        return [g.k, g.lam, k1, k2, 1.0 if g.kappa_rule == "per_channel" else 0.0]

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        m, N = self.m, X.shape[1]
        E, P = eoff[N], poff[N]
        r_e, r_p = receivers(eoff), receivers(poff)
        k, lam, k1, k2, rule = (G[..., j] for j in range(5))
        # each channel's estimate from its echo's stamp, the smallest of each agent's
        tau_e, tau_p = t - inbox_t[:, E : 2 * E], t - inbox_t[:, 2 * E : 2 * E + P]
        tau_min = np.full(X.shape[:2], np.inf)
        np.minimum.at(tau_min, (slice(None), r_e), tau_e)
        np.minimum.at(tau_min, (slice(None), r_p), tau_p)

        def kappas(recv: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            spread = (rule[:, recv] != 0.0) & (tau > 0.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                k2s = k2[:, recv] * (tau_min[:, recv] / tau)
            k2e = np.where(spread, k2s, k2[:, recv])
            return np.where(spread, 1.0 - k2s, k1[:, recv])[..., None], k2e[..., None]

        k1e, k2e = kappas(r_e, tau_e)
        k1p, k2p = kappas(r_p, tau_p)
        n_i = np.diff(eoff)
        w = np.where(n_i > 0, 1.0 / np.maximum(n_i, 1), 0.0)[None, :, None]
        aw, bw = a[..., None], b[..., None]

        def feedback(f: slice) -> np.ndarray:
            """The four sums of (4-2) for the fields f (q or q'), in the seed's order."""
            own = X[..., f]
            x_in, x_echo = inbox[:, :E, f], inbox[:, E : 2 * E, f]
            x_lead, x_lecho = lead[..., f], inbox[:, 2 * E : 2 * E + P, f]
            s1 = segment_sum(aw * k1e * (x_in - own[:, r_e]), eoff)
            s2 = segment_sum(aw * k2e * (x_in - x_echo), eoff)
            p1 = segment_sum(bw * k1p * (x_lead - own[:, r_p]), poff)
            p2 = segment_sum(bw * k2p * (x_lead - x_lecho), poff)
            return w * s1 + p1 + w * s2 + p2

        e_tau = feedback(slice(0, m))  # (4-2)
        r_tau = feedback(slice(m, 2 * m)) + lam[..., None] * e_tau  # (4-3)
        return k[..., None] * r_tau, S.copy()  # (4-4)
