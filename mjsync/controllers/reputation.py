"""Trust and reputation weighted consensus with dwell time: the seed's (5-2)-(5-7) and (5-21).

    e_i   = sum_j a_ij (x_hat_j - x_hat_i) + b_i (x_L - x_hat_i)                         (5-2)
    r_i   = the same of the velocities + lambda e_i                                      (5-3)
    u_i   = k r_i                                                                        (5-4)
    sigma_ij = 1 without a measurement in [t - t_bar, t], else the mean over those
               measurements of exp(-s ||x~_ij - x_hat_ij||)                              (5-5)
    zeta_ij' = sum_{n in N_i and N_j} eta_zeta zeta_in (zeta_nj - zeta_ij)
               + eta_sigma (sigma_ij - zeta_ij),  zeta_ij(0) = 1                          (5-6)
               (without the factor zeta_in: (5-21), `reputation: unweighted`)
    a_ij  = zeta_ij / sum_n zeta_in at agent i's update times, constant in between       (5-7)

x~_ij = x_j - x_i is what i's sensor measured (its inbox's sensing row of edge j -> i, stamped
when sensed, `mjsync.sensing`), x_hat_ij = x_hat_j - x_hat_i what the messages said at that
instant. Agent i's update times: t_di^l = first_update + (p_i + (l - 1) F) tau_d for its
position p_i among the F followers, l = 1 .. `rounds` (round robin: the network switches at
most every tau_d; the seed's Sec. 5.6 is one round), and a_ij(0) = 1/|N_i| by (5-7) at
t = 0. With `sever_below` = sigma_T > 0 (Remark 5.1, beyond the seed) an update sets a_ij = 0
for a neighbour whose trust is below sigma_T and normalizes over the others. The law writes
the loop's edge weights a of its own in-edges.

Round 1 publishes zeta_i,. (F values, by follower index; 0 where i does not hear j) and the
mask of whom i hears (F values, 1 or 0): the recommendations of (5-6) and N_i and N_j.

Gains G: [k | lambda | s | t_bar | eta_zeta | eta_sigma | weighted (1: (5-6), 0: (5-21)) |
sigma_T | rounds (0: no end) | t_d1 (agent's first update) | period (F tau_d) | sender of each
in-edge slot (D)].
State S: [updates done | D slots of (sigma, zeta, dzeta, last stamp, oldest time in the window,
ring head, C trust terms, C their times)], C = the most measurements a window can hold.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import ClassVar, Literal

import numba
import numpy as np
from pydantic import Field

from mjsync.controllers.base import Gains, Law, consensus, consensus_pair_at, receivers
from mjsync.loop.abi import LAW
from mjsync.sensing import NEVER

HEAD = 1  # S columns before the slots: [updates done]
SIGMA, ZETA, DZETA, LAST, OLDEST, RING, VALUES = range(7)  # columns of a slot
ROUNDS, TURN, PERIOD = 8, 9, 10  # G columns of the schedule
G_IDS = 11  # G column of the first slot's sender
MAX_WINDOW = 100_000  # measurements a trust window may hold (its ring, per in-edge)


class ReputationGains(Gains):
    k: float = Field(gt=0, description="k of (5-4)")
    lam: float = Field(gt=0, description="lambda of (5-3)")
    s: float = Field(gt=0, description="sharpness of the trust metric (5-5), per unit of x")
    t_bar: float = Field(gt=0, description="trust window of (5-5), s")
    eta_zeta: float = Field(gt=0, description="weight of the neighbours' recommendations, (5-6)")
    eta_sigma: float = Field(gt=0, description="weight of the agent's own trust, (5-6)")
    reputation: Literal["weighted", "unweighted"] = Field(
        "weighted", description="weighted: (5-6), recommendations times the recommender's "
        "reputation; unweighted: (5-21)"
    )  # fmt: skip
    dwell_time: float = Field(gt=0, description="tau_d: the network's weight updates are at "
                              "least this far apart (round robin), s")  # fmt: skip
    first_update: float = Field(ge=0, description="the first agent's first update (5-7), s")
    sever_below: float = Field(0.0, ge=0, lt=1, description="sigma_T of Remark 5.1: an update "
                               "sets a_ij = 0 if sigma_ij < sigma_T; 0: never")  # fmt: skip
    rounds: int | None = Field(None, ge=1, description="rounds of updates (each agent once per "
                               "round); none: on every turn to the end")  # fmt: skip


@numba.njit(cache=True, inline="always")
def _slot(d, C):
    """S column of in-edge slot d, C the ring's capacity."""
    return HEAD + d * (VALUES + 2 * C)


@numba.njit(cache=True, inline="always")
def _capacity(n_state, D):
    """C of a state row of n_state columns with D slots (0 without slots)."""
    return ((n_state - HEAD) // D - VALUES) // 2 if D > 0 else 0


@numba.njit(LAW, cache=True)
def reputation_publish(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env,
                       out):  # fmt: skip
    """Round 1: zeta_i,. and the mask of i's in-neighbours into out[..., 2m:]."""
    m = lead.shape[2] // 3
    N = X.shape[1]
    D = G.shape[2] - G_IDS
    C = _capacity(S.shape[2], D)
    for bb in range(X.shape[0]):
        for i in range(N):
            for j in range(2 * N):
                out[bb, i, 2 * m + j] = 0.0
            for d in range(eoff[i + 1] - eoff[i]):
                j = int(G[bb, i, G_IDS + d])
                out[bb, i, 2 * m + j] = S[bb, i, _slot(d, C) + ZETA]
                out[bb, i, 2 * m + N + j] = 1.0


@numba.njit(LAW, cache=True)
def reputation_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env,
                       out):  # fmt: skip
    """u (5-4) into out; trust, weight updates and the reputation step in S and a."""
    m = lead.shape[2] // 3
    N = X.shape[1]
    E = eoff[N]
    D = G.shape[2] - G_IDS
    C = _capacity(S.shape[2], D)
    for bb in range(X.shape[0]):
        for i in range(N):
            k, lam, s, t_bar = G[bb, i, 0], G[bb, i, 1], G[bb, i, 2], G[bb, i, 3]
            eta_z, eta_s, weighted, sigma_T = G[bb, i, 4], G[bb, i, 5], G[bb, i, 6], G[bb, i, 7]
            n_i = eoff[i + 1] - eoff[i]
            # (5-5): measurements sensed this step enter the window; expired ones leave it
            for d in range(n_i):
                e, o = eoff[i] + d, _slot(d, C)
                stamp = inbox_t[bb, E + e]
                changed = stamp > S[bb, i, o + LAST]
                if changed:
                    gap = 0.0
                    for c in range(m):
                        x_hat = inbox[bb, e, c] - X[bb, i, c]
                        gap += (inbox[bb, E + e, c] - x_hat) ** 2
                    h = int(S[bb, i, o + RING])
                    S[bb, i, o + VALUES + h] = math.exp(-s * math.sqrt(gap))
                    S[bb, i, o + VALUES + C + h] = stamp
                    S[bb, i, o + RING] = (h + 1) % C
                    S[bb, i, o + LAST] = stamp
                if changed or t - t_bar > S[bb, i, o + OLDEST]:
                    total, count, oldest = 0.0, 0, np.inf
                    for c in range(C):
                        tc = S[bb, i, o + VALUES + C + c]
                        if tc >= t - t_bar:
                            total += S[bb, i, o + VALUES + c]
                            count += 1
                            oldest = min(oldest, tc)
                    S[bb, i, o + SIGMA] = total / count if count > 0 else 1.0
                    S[bb, i, o + OLDEST] = oldest
            # (5-7) at t = 0 and at the agent's update times
            done, rounds = S[bb, i, 0], G[bb, i, ROUNDS]
            turn = G[bb, i, TURN] + (done - 1.0) * G[bb, i, PERIOD]
            if done == 0.0 or ((rounds == 0.0 or done <= rounds) and t >= turn - 0.5 * dt):
                cut = sigma_T if done > 0.0 else 0.0  # a_ij(0) = 1/|N_i|: no severing at t = 0
                total = 0.0
                for d in range(n_i):
                    o = _slot(d, C)
                    if not S[bb, i, o + SIGMA] < cut:
                        total += S[bb, i, o + ZETA]
                for d in range(n_i):  # a NaN total stays NaN (the run then stops on u)
                    o = _slot(d, C)
                    keep = not S[bb, i, o + SIGMA] < cut and not total <= 0.0
                    a[bb, eoff[i] + d] = S[bb, i, o + ZETA] / total if keep else 0.0
                S[bb, i, 0] = done + 1.0
            # (5-2)-(5-4)
            for c in range(m):
                e_i, e_d = consensus_pair_at(bb, i, c, X, inbox, a, eoff, lead, b, poff, m)
                out[bb, i, c] = k * (e_d + lam * e_i)
            # (5-6) / (5-21), one Euler step from the reputations of this step
            for d in range(n_i):
                o = _slot(d, C)
                j = int(G[bb, i, G_IDS + d])
                z = S[bb, i, o + ZETA]
                rec = 0.0
                for d2 in range(n_i):
                    e2 = eoff[i] + d2
                    if d2 != d and inbox[bb, e2, 2 * m + N + j] > 0.5:
                        w = S[bb, i, _slot(d2, C) + ZETA] if weighted > 0.5 else 1.0
                        rec += eta_z * w * (inbox[bb, e2, 2 * m + j] - z)
                S[bb, i, o + DZETA] = rec + eta_s * (S[bb, i, o + SIGMA] - z)
            for d in range(n_i):
                o = _slot(d, C)
                S[bb, i, o + ZETA] += dt * S[bb, i, o + DZETA]


class Reputation(Law):
    name: ClassVar[str] = "reputation"
    GainsModel: ClassVar[type[Gains]] = ReputationGains
    publishes: ClassVar[tuple[str, ...]] = ("zeta", "heard")
    senses: ClassVar[bool] = True
    needs_wiring: ClassVar[bool] = True
    edge_trace: ClassVar[tuple[str, ...]] = ("sigma", "zeta")  # then the loop's a
    description: ClassVar[str] = "trust and reputation weighted consensus with dwell time, (5-4)"
    publish_kernel: ClassVar[object] = staticmethod(reputation_publish)
    control_kernel: ClassVar[object] = staticmethod(reputation_control)

    @property
    def n_published(self) -> int:
        return 2 * self.wiring.n  # type: ignore[union-attr]

    def window(self, gains: Sequence[Sequence[Gains]]) -> int:
        """C: the most sensor ticks in a window [t - t_bar, t], for the longest t_bar of any
        follower of any lane (a tick on every control step when no period is known)."""
        w = self.wiring
        assert w is not None
        period = w.sensing_period_s if w.sensing_period_s is not None else w.dt_control
        t_bar = max(g.t_bar for lane in gains for g in lane)  # type: ignore[attr-defined]
        return math.floor(t_bar / period + 1e-9) + 1

    def check_gains(self, gains: Sequence[Gains]) -> None:
        """One schedule for the network: the same dwell_time, first_update and rounds for every
        follower (the round robin), and the first update at least tau_d after t = 0."""
        keys = ("dwell_time", "first_update", "rounds")
        first = [getattr(gains[0], k) for k in keys] if gains else []
        for g in gains:
            for k, v in zip(keys, first, strict=True):
                if getattr(g, k) != v:
                    raise ValueError(f"{k}: one value for every follower (the round robin of the "
                                     f"updates), got {v} and {getattr(g, k)}")  # fmt: skip
        for g in gains[:1]:
            assert isinstance(g, ReputationGains)
            if g.first_update < g.dwell_time:
                raise ValueError(
                    f"first_update: {g.first_update:g} s is less than the dwell time "
                    f"{g.dwell_time:g} s after t = 0 (the weights are set at t = 0)"
                )

    def gain_row(self, g: Gains) -> list[float]:
        """[k .. sigma_T | rounds | first_update | dwell_time]; `gain_array` places each
        agent's turn.
        ValueError for a dwell time shorter than the control period or a trust window that
        would hold more than MAX_WINDOW measurements."""
        assert isinstance(g, ReputationGains)
        w = self.wiring
        if w is not None and g.dwell_time < w.dt_control * (1 - 1e-9):
            raise ValueError(
                f"dwell_time: {g.dwell_time:g} s is shorter than the control period "
                f"{w.dt_control:g} s (the weights change only on control steps)"
            )
        if w is not None and self.window([[g]]) > MAX_WINDOW:
            raise ValueError(
                f"t_bar: a window of {g.t_bar:g} s holds {self.window([[g]]):,} measurements at "
                f"the sensing rate, more than {MAX_WINDOW:,}"
            )
        return [g.k, g.lam, g.s, g.t_bar, g.eta_zeta, g.eta_sigma,
                1.0 if g.reputation == "weighted" else 0.0, g.sever_below,
                float(g.rounds or 0), g.first_update, g.dwell_time]  # fmt: skip

    def gain_array(self, gains: Sequence[Sequence[Gains]], bias: np.ndarray | None = None
                   ) -> np.ndarray:  # fmt: skip
        w = self.wiring
        assert w is not None
        D = w.max_in_degree
        rows = []
        for lane in gains:
            lane_rows = []
            for p, g in enumerate(lane):
                *row, first, dwell = self.gain_row(g)
                ids = [float(j) for j in w.senders[w.eoff[p] : w.eoff[p + 1]]]
                turn = [first + p * dwell, w.n * dwell]  # round robin
                lane_rows.append([*row, *turn, *ids, *[-1.0] * (D - len(ids))])
            rows.append(lane_rows)
        return np.ascontiguousarray(np.asarray(rows, dtype=float).reshape(len(gains), w.n, -1))

    def n_state(self, gains: Sequence[Sequence[Gains]]) -> int:
        assert self.wiring is not None
        return HEAD + self.wiring.max_in_degree * (VALUES + 2 * self.window(gains))

    def initial_state(self, gains, rngs) -> np.ndarray:
        S = super().initial_state(gains, rngs)
        D, C = self.wiring.max_in_degree, self.window(gains)  # type: ignore[union-attr]
        for d in range(D):
            o = _slot(d, C)
            S[..., o + SIGMA] = S[..., o + ZETA] = 1.0
            S[..., o + LAST] = NEVER
            S[..., o + OLDEST] = np.inf
            S[..., o + VALUES + C : o + VALUES + 2 * C] = -np.inf
        return S

    def edge_trace_columns(self, n_state: int) -> tuple[int, int]:
        """(column of slot 0's first traced field, columns per slot) in S."""
        D = self.wiring.max_in_degree  # type: ignore[union-attr]
        return HEAD, (n_state - HEAD) // D if D else 0

    # -- the readable form -----------------------------------------------------------------
    def _layout(self, S: np.ndarray) -> tuple[int, np.ndarray]:
        """(C, the S column of each follower edge's slot (E,)); some follower edge exists."""
        w = self.wiring
        assert w is not None and w.max_in_degree > 0
        C = _capacity(S.shape[2], w.max_in_degree)
        slot = np.arange(len(w.senders)) - w.eoff[receivers(w.eoff)]
        return C, _slot(slot, C)

    @staticmethod
    def _due(t: float, dt: float, G: np.ndarray, S: np.ndarray) -> np.ndarray:
        """(B, N) bool: the followers that apply (5-7) at t (t = 0, then their turns)."""
        done, rounds = S[..., 0], G[..., ROUNDS]
        turn = G[..., TURN] + (done - 1.0) * G[..., PERIOD]
        left = (rounds == 0.0) | (done <= rounds)
        return (done == 0.0) | (left & (t >= turn - 0.5 * dt))

    def reference_publish(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        w = self.wiring
        assert w is not None
        _, col = self._layout(S)
        r, N = receivers(eoff), w.n
        pub = np.zeros((X.shape[0], N, 2 * N))
        pub[:, r, w.senders] = S[:, r, col + ZETA]
        pub[:, r, N + w.senders] = 1.0
        return pub, S.copy()

    def reference_control(self, t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S):
        w = self.wiring
        assert w is not None
        m, N, E = self.m, w.n, len(w.senders)
        S = S.copy()
        if E == 0:  # no follower edges: the leader's feedback only; the turns still count
            S[..., 0] += self._due(t, dt, G, S)
            e_i = consensus(X[..., :m], inbox[:, :0, :m], a, eoff, lead[..., :m], b, poff)
            e_d = consensus(X[..., m : 2 * m], inbox[:, :0, m : 2 * m], a, eoff,
                            lead[..., m : 2 * m], b, poff)  # fmt: skip
            return G[..., :1] * (e_d + G[..., 1:2] * e_i), S
        C, col = self._layout(S)
        r, j = receivers(eoff), w.senders
        ln = np.arange(S.shape[0])[:, None]
        g = {
            name: G[:, r, c]
            for c, name in enumerate(
                ("k", "lam", "s", "t_bar", "eta_z", "eta_s", "weighted", "sigma_T")
            )
        }  # (B, E)
        # (5-5)
        stamp = inbox_t[:, E : 2 * E]
        new = stamp > S[ln, r, col + LAST]
        x_hat = inbox[:, :E, :m] - X[:, r, :m]
        gap = np.cumsum((inbox[:, E : 2 * E, :m] - x_hat) ** 2, axis=-1)[..., -1]
        h = S[ln, r, col + RING].astype(int)
        bi, ei = np.nonzero(new)
        S[bi, r[ei], col[ei] + VALUES + h[bi, ei]] = [
            math.exp(-s * math.sqrt(x)) for s, x in zip(g["s"][bi, ei], gap[bi, ei], strict=True)
        ]
        S[bi, r[ei], col[ei] + VALUES + C + h[bi, ei]] = stamp[bi, ei]
        S[bi, r[ei], col[ei] + RING] = (h[bi, ei] + 1) % C
        S[bi, r[ei], col[ei] + LAST] = stamp[bi, ei]
        redo = new | (t - g["t_bar"] > S[ln, r, col + OLDEST])
        cols = col[:, None] + VALUES + np.arange(C)
        vals, times = S[ln[..., None], r[:, None], cols], S[ln[..., None], r[:, None], cols + C]
        inside = times >= (t - g["t_bar"])[..., None]
        total = np.cumsum(np.where(inside, vals, 0.0), axis=-1)[..., -1]
        count = inside.sum(axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            sigma = np.where(count > 0, total / count, 1.0)
        oldest = np.where(inside, times, np.inf).min(axis=-1)
        S[ln, r, col + SIGMA] = np.where(redo, sigma, S[ln, r, col + SIGMA])
        S[ln, r, col + OLDEST] = np.where(redo, oldest, S[ln, r, col + OLDEST])
        # (5-7)
        done = S[..., 0]
        due = self._due(t, dt, G, S)
        zeta, sig = S[ln, r, col + ZETA], S[ln, r, col + SIGMA]
        cut = np.where(done[:, r] > 0.0, g["sigma_T"], 0.0)  # no severing at t = 0
        kept = ~(sig < cut)
        total = np.zeros(done.shape)
        np.add.at(total, (slice(None), r), np.where(kept, zeta, 0.0))
        tot_e = total[:, r]
        with np.errstate(invalid="ignore", divide="ignore"):
            a_new = np.where(kept & ~(tot_e <= 0.0), zeta / tot_e, 0.0)
        a[...] = np.where(due[:, r], a_new, a)  # the loop's weights, as the kernel writes them
        S[..., 0] = np.where(due, done + 1.0, done)
        # (5-2)-(5-4)
        q, qd = slice(0, m), slice(m, 2 * m)
        e_i = consensus(X[..., q], inbox[:, :E, q], a, eoff, lead[..., q], b, poff)
        e_d = consensus(X[..., qd], inbox[:, :E, qd], a, eoff, lead[..., qd], b, poff)
        u = G[..., :1] * (e_d + G[..., 1:2] * e_i)
        # (5-6) / (5-21): pairs (edge e: j -> i, edge e2: n -> i), e2 != e, in edge order
        pe = np.array([(e, e2) for e in range(E) for e2 in range(eoff[r[e]], eoff[r[e] + 1])
                       if e2 != e], dtype=int).reshape(-1, 2)  # fmt: skip
        pe_e, pe_n = pe[:, 0], pe[:, 1]
        heard = inbox[:, pe_n, 2 * m + N + j[pe_e]] > 0.5
        recommender = np.where(g["weighted"][:, pe_e] > 0.5, zeta[:, pe_n], 1.0)
        term = g["eta_z"][:, pe_e] * recommender * (inbox[:, pe_n, 2 * m + j[pe_e]]
                                                     - zeta[:, pe_e])  # fmt: skip
        rec = np.zeros(zeta.shape)
        np.add.at(rec, (slice(None), pe_e), np.where(heard, term, 0.0))
        dzeta = rec + g["eta_s"] * (S[ln, r, col + SIGMA] - zeta)
        S[ln, r, col + DZETA] = dzeta
        S[ln, r, col + ZETA] = zeta + dt * dzeta
        return u, S
