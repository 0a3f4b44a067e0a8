"""What every decentralized controller gets and returns.

A controller object serves ONE follower. Each control step it is handed an `Inbox`: its own
sensed state, what its neighbours sent through the channels, what its pinned leaders sent, and
its own edge weights (configuration, not information). It never holds the world, the MjData or
the graph.

Each control step has two communication rounds:
  round 0: every follower broadcasts its state {"q", "qd"}; every leader {"q", "qd", "qdd"};
  round 1: `publish(inbox)` returns the extra fields this controller shares (declared in
           `publishes`, e.g. RISE's chi_i sgn(e2_i)); they pass through the same channels.
Then `control(inbox)` (inbox now also holding the round-1 fields) returns u_i and advances the
controller's own integrators by one control period `inbox.dt`.

The consensus sums come as arrays (`consensus_error`, `neighbour_sum`) and as lists of floats
(`consensus_terms`, `consensus_terms_pair`, `neighbour_terms`, for laws written in float
arithmetic: a plant has a handful of coordinates, where each numpy call costs more than the
arithmetic). All of them do the same operations in the same order, so they agree bit for bit.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from dataclasses import fields as dataclass_fields
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike
from pydantic import BaseModel, ConfigDict

Fields = Mapping[str, np.ndarray]


class Gains(BaseModel):
    """Base of every controller's gain model: strict, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True, slots=True)
class Inbox:
    t: float  # s, time of this control step
    dt: float  # s, control period
    q: np.ndarray  # own generalized coordinates (sensed)
    qd: np.ndarray  # own generalized velocities (sensed)
    neighbours: Mapping[str, Fields]  # j -> fields received from follower j in N_i
    a: Mapping[str, float]  # j -> a_ij
    leaders: Mapping[str, Fields]  # l -> fields received from pinned leader l
    b: Mapping[str, float]  # l -> b_il


class Controller(ABC):
    """One follower's control law."""

    name: ClassVar[str]
    GainsModel: ClassVar[type[Gains]]
    publishes: ClassVar[tuple[str, ...]] = ()
    sync_to_one_leader: ClassVar[bool] = False  # needs one leader and Assumption 2.5

    def __init__(self, agent: str, gains: Gains, m: int, rng: np.random.Generator) -> None:
        """`rng`: this agent's own stream of the scenario's seeded generator (`mjsync.rng`),
        the only randomness a controller may use."""
        self.agent = agent
        self.gains = gains
        self.m = m
        self.rng = rng

    def publish(self, inbox: Inbox) -> Mapping[str, ArrayLike]:
        """Round-1 fields for the neighbours (keys: `publishes`): arrays, or sequences of
        floats; the network sends read-only copies (`mjsync.comms.freeze`), so a controller may
        hand out its own state arrays, and receivers always get read-only float arrays."""
        return {}

    @abstractmethod
    def control(self, inbox: Inbox) -> np.ndarray:
        """u_i for this step; advance internal states by inbox.dt."""


# The slots' own setters: a frozen dataclass forbids setattr, not its member descriptors.
_INBOX_FIELDS = ("t", "dt", "q", "qd", "neighbours", "a", "leaders", "b")
if tuple(f.name for f in dataclass_fields(Inbox)) != _INBOX_FIELDS:  # pragma: no cover
    raise AssertionError("Inbox's fields changed: update make_inbox")
_new = object.__new__
(_set_t, _set_dt, _set_q, _set_qd, _set_neighbours, _set_a, _set_leaders, _set_b) = (
    Inbox.__dict__[f].__set__ for f in _INBOX_FIELDS
)


def make_inbox(
    t: float,
    dt: float,
    q: np.ndarray,
    qd: np.ndarray,
    neighbours: Mapping[str, Fields],
    a: Mapping[str, float],
    leaders: Mapping[str, Fields],
    b: Mapping[str, float],
) -> Inbox:
    """`Inbox(t, dt, q, qd, neighbours, a, leaders, b)`, built without the frozen dataclass's
    per-field `object.__setattr__` (the runner builds two inboxes per agent per control step).
    The result is an ordinary, equally frozen `Inbox`."""
    ib = _new(Inbox)
    _set_t(ib, t)
    _set_dt(ib, dt)
    _set_q(ib, q)
    _set_qd(ib, qd)
    _set_neighbours(ib, neighbours)
    _set_a(ib, a)
    _set_leaders(ib, leaders)
    _set_b(ib, b)
    return ib


def sign(x: float) -> float:
    """np.sign of one float: 1, -1, 0 for either zero, nan for nan."""
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else (0.0 if x == 0.0 else x))


def _is_vector(x: object) -> bool:
    return type(x) is np.ndarray and x.ndim == 1 and x.dtype == np.float64  # type: ignore[union-attr]


def consensus_terms(inbox: Inbox, field: str, own: list[float]) -> list[float]:
    """`consensus_error` as a list of floats, for a 1-D field given as `own = x_i.tolist()`.

    Same operations in the same order as the array version (so bit-identical), in plain float
    arithmetic, which for the few coordinates of a plant is much cheaper than numpy calls."""
    n = len(own)
    if n == 2:
        o0, o1 = own
        e0 = e1 = 0.0
        nb, ld = inbox.neighbours, inbox.leaders
        for j, w in inbox.a.items():
            x0, x1 = nb[j][field].tolist()
            e0 += w * (x0 - o0)
            e1 += w * (x1 - o1)
        for leader, w in inbox.b.items():
            x0, x1 = ld[leader][field].tolist()
            e0 += w * (x0 - o0)
            e1 += w * (x1 - o1)
        return [e0, e1]
    e = [0.0] * n
    for j, w in inbox.a.items():
        x = inbox.neighbours[j][field].tolist()
        e = [ec + w * (xc - oc) for ec, xc, oc in zip(e, x, own, strict=True)]
    for leader, w in inbox.b.items():
        x = inbox.leaders[leader][field].tolist()
        e = [ec + w * (xc - oc) for ec, xc, oc in zip(e, x, own, strict=True)]
    return e


def consensus_terms_pair(
    inbox: Inbox, field: str, own: list[float], field2: str, own2: list[float]
) -> tuple[list[float], list[float]]:
    """`consensus_terms` of two fields in one pass over the links (e.g. "q" and "qd" for the
    seed's e_i and e_i'); each result bit-identical to its own `consensus_terms`."""
    if len(own) != 2 or len(own2) != 2:
        return consensus_terms(inbox, field, own), consensus_terms(inbox, field2, own2)
    o0, o1 = own
    p0, p1 = own2
    e0 = e1 = f0 = f1 = 0.0
    nb = inbox.neighbours
    for j, w in inbox.a.items():
        msg = nb[j]
        x0, x1 = msg[field].tolist()
        y0, y1 = msg[field2].tolist()
        e0 += w * (x0 - o0)
        e1 += w * (x1 - o1)
        f0 += w * (y0 - p0)
        f1 += w * (y1 - p1)
    ld = inbox.leaders
    for leader, w in inbox.b.items():
        msg = ld[leader]
        x0, x1 = msg[field].tolist()
        y0, y1 = msg[field2].tolist()
        e0 += w * (x0 - o0)
        e1 += w * (x1 - o1)
        f0 += w * (y0 - p0)
        f1 += w * (y1 - p1)
    return [e0, e1], [f0, f1]


def neighbour_terms(inbox: Inbox, field: str, own: list[float]) -> list[float]:
    """`neighbour_sum` as a list of floats, for `own = y_i.tolist()` (bit-identical)."""
    n = len(own)
    if n == 2:
        o0, o1 = own
        s0 = s1 = 0.0
        nb = inbox.neighbours
        for j, w in inbox.a.items():
            y0, y1 = nb[j][field].tolist()
            s0 += w * (o0 - y0)
            s1 += w * (o1 - y1)
        return [s0, s1]
    s = [0.0] * n
    for j, w in inbox.a.items():
        y = inbox.neighbours[j][field].tolist()
        s = [sc + w * (oc - yc) for sc, oc, yc in zip(s, own, y, strict=True)]
    return s


def _fields_are_vectors(inbox: Inbox, field: str, own: np.ndarray, leaders: bool) -> bool:
    if not _is_vector(own):
        return False
    n = own.shape[0]
    for j in inbox.a:
        x = inbox.neighbours[j][field]
        if not (_is_vector(x) and x.shape[0] == n):
            return False
    if leaders:
        for leader in inbox.b:
            x = inbox.leaders[leader][field]
            if not (_is_vector(x) and x.shape[0] == n):
                return False
    return True


def consensus_error(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (x_j - x_i) + sum_l b_il (x_l - x_i) of one state field: the seed's (2-5)
    for field "q" and its time derivative for field "qd"."""
    if _fields_are_vectors(inbox, field, own, leaders=True):
        return np.array(consensus_terms(inbox, field, own.tolist()))
    e = np.zeros_like(own)
    for j, a in inbox.a.items():
        e += a * (inbox.neighbours[j][field] - own)
    for leader, b in inbox.b.items():
        e += b * (inbox.leaders[leader][field] - own)
    return e


def neighbour_sum(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (own - y_j) of a published field y (as in the seed's (2-14))."""
    if _fields_are_vectors(inbox, field, own, leaders=False):
        return np.array(neighbour_terms(inbox, field, own.tolist()))
    s = np.zeros_like(own)
    for j, a in inbox.a.items():
        s += a * (own - inbox.neighbours[j][field])
    return s
