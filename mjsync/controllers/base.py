"""What a decentralized law is: one object serving every follower of every lane.

Each control step has two communication rounds (`mjsync.loop.kernel`):
    round 0  every follower broadcasts [q_i | q_i'], every leader [q_L | q_L' | q_L''];
    round 1  `publish` writes the fields the law shares (`publishes`, m values each, e.g. RISE's
             chi_i sgn(e2_i)) into the follower's row; they travel the same channels;
then `control` returns u (B, N, m) and advances the law's state by one control period.

A law sees its own rows and the messages on its incoming edges, never the world: its arrays
are those of the LAW signature (`mjsync.loop.abi`): X (B, N, F) own rows, inbox (B, E, F)
messages on the follower edges (edges of follower i: eoff[i]:eoff[i+1], senders ascending),
lead (B, P, 3m) on the pin edges, edge weights a (B, E) and b (B, P), gains G (B, N, n_gains),
state S (B, N, n_state). Gains chosen centrally are configuration, not information.

Every law exists twice: a numba kernel (what the loop runs) and a numpy reference written as
the seed's equations on these arrays (gather, edge term, segment sum: the jraph pattern);
tests/test_laws.py holds them equal bit for bit. Sums over a follower's edges run in edge order
(neighbours ascending, then pins), the order of the seed's sums as the project always added them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict

from mjsync.loop.abi import LAW, U8, Compiled

Array = np.ndarray


class Gains(BaseModel):
    """Base of every law's gain model: strict types, finite numbers, unknown keys are errors."""

    # strict: "50" or true is not a number; a gain or parameter must be finite
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


@dataclass(frozen=True)
class Wiring:
    """What a law may be configured with besides its gains: each follower's in-edges (CSR
    offsets eoff (N + 1,) by receiver, senders (E,) by follower index: an agent knows whom it
    hears), the control period and, for a law that senses, its sensors' tick period."""

    eoff: np.ndarray
    senders: np.ndarray
    dt_control: float
    sensing_period_s: float | None = None

    @property
    def n(self) -> int:
        return len(self.eoff) - 1

    @property
    def max_in_degree(self) -> int:
        return int(np.diff(self.eoff).max()) if self.n else 0


class Law:
    """A control law (subclasses: one module per law, the seed's equation numbers)."""

    name: ClassVar[str]
    GainsModel: ClassVar[type[Gains]]
    publishes: ClassVar[tuple[str, ...]] = ()  # published fields, m values each
    sync_to_one_leader: ClassVar[bool] = False  # needs one leader and Assumption 2.5
    formation: ClassVar[bool] = False  # takes formation offsets q_diL: G rows end with c_i (m)
    containment: ClassVar[bool] = False  # needs Assumption 3.5 (a leader reaches every follower)
    # reads its own history at its delay estimates: the inbox has 2E + P rows, the follower
    # edges' messages, then each follower edge's echo, then each pin's (mjsync.channels.echo)
    self_delay: ClassVar[bool] = False
    # reads intermittent measurements of its neighbours' true relative positions: E more inbox
    # rows after the channel rows (mjsync.sensing); the scenario must give `sensing`
    senses: ClassVar[bool] = False
    # per in-edge quantities of S the run records (`Result.edge_trace`, with the loop's a)
    edge_trace: ClassVar[tuple[str, ...]] = ()
    description: ClassVar[str] = ""
    publish_kernel: ClassVar[object | None] = None  # numba dispatchers with the LAW signature
    control_kernel: ClassVar[object]

    needs_wiring: ClassVar[bool] = False  # its arrays' sizes depend on the graph (`Wiring`)

    def __init__(self, m: int, wiring: Wiring | None = None) -> None:
        if self.needs_wiring and wiring is None:
            raise ValueError(f"the {self.name} law needs its network's wiring")
        self.m = m
        self.wiring = wiring

    # -- configuration as arrays -------------------------------------------------------
    def check_gains(self, gains: Sequence[Gains]) -> None:
        """ValueError where the followers' gains (one per follower, in order) contradict each
        other (none by default)."""

    def gain_row(self, g: Gains) -> list[float]:
        """One follower's gains as the G row (default: the model's fields in order)."""
        return [float(getattr(g, f)) for f in type(g).model_fields]

    def diagonal(self, name: str, v: float | list[float]) -> list[float]:
        """A diagonal gain as m numbers: one number for every coordinate, or one each."""
        vals = v if isinstance(v, list) else [v] * self.m
        if len(vals) != self.m:
            raise ValueError(
                f"{name}: needs one value or {self.m} (one per coordinate), got {len(vals)}"
            )
        return [float(x) for x in vals]

    def gain_array(self, gains: Sequence[Sequence[Gains]], bias: Array | None = None) -> Array:
        """(B, N, n_gains) from gains[b][i] (lane b, follower i); a formation law's rows end
        with its formation bias c_i (`formation_bias`, (N, m), zero when None)."""
        rows = [[self.gain_row(g) for g in lane] for lane in gains]
        G = np.asarray(rows, dtype=float).reshape(len(rows), len(rows[0]) if rows else 0, -1)
        if self.formation:
            c = np.zeros((G.shape[1], self.m)) if bias is None else np.asarray(bias, float)
            G = np.concatenate([G, np.broadcast_to(c, (*G.shape[:2], self.m))], axis=2)
        return np.ascontiguousarray(G)

    def n_state(self, gains: Sequence[Sequence[Gains]]) -> int:
        return 0

    def initial_state(
        self, gains: Sequence[Sequence[Gains]], rngs: Sequence[np.random.Generator]
    ) -> Array:
        """(B, N, n_state) at t = 0; rngs[i] is follower i's own seeded stream (use a fresh
        copy per lane, so that every lane draws what a single run draws)."""
        return np.zeros((len(gains), len(gains[0]), self.n_state(gains)))

    @property
    def n_published(self) -> int:
        return len(self.publishes) * self.m

    def edge_trace_columns(self, n_state: int) -> tuple[int, int]:
        """(S column of in-edge slot 0's first `edge_trace` field, columns per slot): follower
        i's d-th in-edge keeps them at offset + d * stride."""
        return 0, 0

    def env(self) -> Array:
        """(n,) int64: addresses of compiled helpers the kernels call (none by default)."""
        return np.zeros(0, dtype=np.int64)

    def compiled(self) -> tuple[Compiled, Compiled, bool]:
        """(publish, control, publishes?) as the loop takes them."""
        publish = self.publish_kernel if self.publish_kernel is not None else no_publish
        return Compiled(publish, LAW), Compiled(self.control_kernel, LAW), bool(self.publishes)

    # -- the readable form ---------------------------------------------------------------
    def reference_publish(self, *arrays: Array) -> tuple[Array, Array]:
        """(published (B, N, n_published), new S) from the LAW arrays (env and out
        excluded)."""
        X, S = arrays[2], arrays[-1]
        return np.zeros((*X.shape[:2], 0)), S.copy()

    def reference_control(self, *arrays: Array) -> tuple[Array, Array]:
        """(u (B, N, m), new S) from the LAW arrays (env and out excluded); a law that changes
        its edge weights writes them into the a it was given, as its kernel does."""
        raise NotImplementedError


def formation_bias(offsets: Array, a: Array, senders: Array, eoff: Array, b: Array, poff: Array
                   ) -> Array:  # fmt: skip
    """c_i = sum_j a_ij (q_diL - q_djL) + b_i q_diL, (N, m): the constant part of the formation
    error (2-38), from follower i's own offset, its neighbours' and its in-edge weights (what
    the seed encodes into agent i before control). offsets (N, m); a (E,), b (P,)."""
    d = np.asarray(offsets, dtype=float)
    r = receivers(eoff)
    c = np.zeros_like(d)
    np.add.at(c, r, a[:, None] * (d[r] - d[senders]))
    np.add.at(c, receivers(poff), b[:, None] * d[receivers(poff)])
    return c


@numba.njit(LAW, cache=True)
def no_publish(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """Round 1 of a law that publishes nothing."""


# ------------------------------------------------------------------ numpy: gather, segment sum
def receivers(off: Array) -> Array:
    """Receiver of every edge from CSR offsets (N + 1,)."""
    return np.repeat(np.arange(len(off) - 1), np.diff(off))


def segment_sum(values: Array, off: Array, into: Array | None = None) -> Array:
    """(B, N, k): per receiver, its edges' values (B, E, k) added in edge order, to 0 or
    to `into` (modified)."""
    out = np.zeros((values.shape[0], len(off) - 1, values.shape[2])) if into is None else into
    np.add.at(out, (slice(None), receivers(off)), values)
    return out


def consensus(
    x: Array, x_in: Array, a: Array, eoff: Array, x_lead: Array, b: Array, poff: Array
) -> Array:
    """sum_j a_ij (x_j - x_i) + sum_l b_il (x_l - x_i), (B, N, k): the seed's (2-5) for x = q
    (and its derivative for x = q'); x (B, N, k), x_in (B, E, k), x_lead (B, P, k)."""
    e = segment_sum(a[..., None] * (x_in - x[:, receivers(eoff)]), eoff)
    return segment_sum(b[..., None] * (x_lead - x[:, receivers(poff)]), poff, into=e)


def neighbour_sum(own: Array, y_in: Array, a: Array, eoff: Array) -> Array:
    """sum_j a_ij (y_i - y_j) of a published field y, (B, N, k) (as in the seed's (2-14))."""
    return segment_sum(a[..., None] * (own[:, receivers(eoff)] - y_in), eoff)


def weight_sum(w: Array, off: Array) -> Array:
    """sum of a follower's edge weights, (B, N, 1)."""
    return segment_sum(w[..., None], off)


# ------------------------------------------------------------------ numba: the same sums
# (indices unsigned where they are known >= 0: mjsync.loop.abi.U8)
@numba.njit(cache=True, inline="always")
def consensus_at(bb, i, c, x, xo, inbox, a, eoff, lead, lo, b, poff):
    """Entry c of consensus() for lane bb, follower i: own field at x[bb, i, xo + c], the
    messages' at inbox[bb, e, xo + c] and lead[bb, p, lo + c]."""
    ub, ui, ux, ul = U8(bb), U8(i), U8(xo + c), U8(lo + c)
    own = x[ub, ui, ux]
    s = 0.0
    for e in range(U8(eoff[ui]), U8(eoff[ui + U8(1)])):
        s += a[ub, e] * (inbox[ub, e, ux] - own)
    for p in range(U8(poff[ui]), U8(poff[ui + U8(1)])):
        s += b[ub, p] * (lead[ub, p, ul] - own)
    return s


@numba.njit(cache=True, inline="always")
def consensus_pair_at(bb, i, c, x, inbox, a, eoff, lead, b, poff, m):
    """(consensus_at of field c, of field m + c) in one pass over the edges: e1 and e1' of
    (2-5) for entry c; each sum adds the same terms in the same order as consensus_at."""
    ub, ui, uc, um = U8(bb), U8(i), U8(c), U8(m)
    own, own_d = x[ub, ui, uc], x[ub, ui, um + uc]
    s, sd = 0.0, 0.0
    for e in range(U8(eoff[ui]), U8(eoff[ui + U8(1)])):
        w = a[ub, e]
        s += w * (inbox[ub, e, uc] - own)
        sd += w * (inbox[ub, e, um + uc] - own_d)
    for p in range(U8(poff[ui]), U8(poff[ui + U8(1)])):
        w = b[ub, p]
        s += w * (lead[ub, p, uc] - own)
        sd += w * (lead[ub, p, um + uc] - own_d)
    return s, sd


@numba.njit(cache=True, inline="always")
def neighbour_sum_at(bb, i, own, fo, inbox, a, eoff):
    """neighbour_sum() entry for lane bb, follower i, published field index fo."""
    ub, ui, uf = U8(bb), U8(i), U8(fo)
    s = 0.0
    for e in range(U8(eoff[ui]), U8(eoff[ui + U8(1)])):
        s += a[ub, e] * (own - inbox[ub, e, uf])
    return s


@numba.njit(cache=True, inline="always")
def weight_sum_at(bb, i, w, off):
    ub, ui = U8(bb), U8(i)
    s = 0.0
    for e in range(U8(off[ui]), U8(off[ui + U8(1)])):
        s += w[ub, e]
    return s


@numba.njit(cache=True, inline="always")
def sign(x):
    """np.sign for a float: -1, 0 or 1 (NaN stays NaN)."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    if x == 0.0:
        return 0.0
    return x
