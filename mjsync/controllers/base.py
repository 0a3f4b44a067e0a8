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

Lanes. A gain sweep runs many copies of one scenario that differ only in their gains side by
side, in lock step (`mjsync.runner.Runner(..., lanes=...)`): lane b is one whole, independent
network. A controller class that declares `lanes = True` then serves its follower in every lane
at once: the inbox's own and followers' fields have shape (B, m) (row b: lane b), the leaders'
(m,) (a leader is the same in every lane), and each gain that differs between lanes is a (B, 1)
array (`LaneGains`; a gain equal in every lane stays a number). Written with numpy broadcasting
(index coordinates as `x[..., j]`), one law serves a single run (arrays (m,), number gains) and
lanes alike, with the same floating-point operations per element, so lane b's numbers are bit
for bit those of a single run with lane b's gains. Controllers without `lanes` are run one
sample at a time.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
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
    lanes: ClassVar[bool] = False  # serves lanes (see the module docstring)

    def __init__(
        self, agent: str, gains: Gains | LaneGains, m: int, rng: np.random.Generator
    ) -> None:
        """`gains`: the follower's gain model, or with lanes their `LaneGains`. `rng`: this
        agent's own stream of the scenario's seeded generator (`mjsync.rng`), the only
        randomness a controller may use; with lanes it is the stream of every lane (they are
        the same scenario), so draws made once (e.g. fixed random weights) are every lane's."""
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


class LaneGains:
    """The gains of B lanes of one controller: each field equal in every lane is that value;
    each float field that differs is a (B, 1) array (row b: lane b), so that it broadcasts
    against (B, m) states. Any other field that differs between lanes is an error (a sweep
    runs such samples in separate batches). `lanes` is B, `models` the lanes' own models."""

    def __init__(self, models: Sequence[Gains]) -> None:
        if not models:
            raise ValueError("LaneGains needs at least one lane")
        kinds = {type(m) for m in models}
        if len(kinds) != 1:
            raise ValueError(f"lanes of different gain models: {sorted(k.__name__ for k in kinds)}")
        self.models = tuple(models)
        self.lanes = len(models)
        first = models[0]
        for name in type(first).model_fields:
            values = [getattr(m, name) for m in models]
            if all(v == values[0] for v in values):
                setattr(self, name, values[0])
            elif all(type(v) is float for v in values):
                col = np.array(values, dtype=float)[:, None]
                col.setflags(write=False)
                setattr(self, name, col)
            else:
                raise ValueError(
                    f"gain {name!r} differs between lanes but is not a float: {values[:4]}"
                )

    def __repr__(self) -> str:
        return f"LaneGains({type(self.models[0]).__name__}, lanes={self.lanes})"


def discrete_key(gains: Gains) -> tuple[tuple[str, object], ...]:
    """The fields of a gain model that lanes must share (all but its floats), as a sortable
    key: samples with equal keys can run as lanes of one batch."""
    return tuple(
        (name, getattr(gains, name))
        for name in type(gains).model_fields
        if type(getattr(gains, name)) is not float
    )


def consensus_error(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (x_j - x_i) + sum_l b_il (x_l - x_i) of one state field: the seed's (2-5)
    for field "q" and its time derivative for field "qd" (terms added in this order)."""
    e = np.zeros_like(own)
    nb, ld = inbox.neighbours, inbox.leaders
    for j, a in inbox.a.items():
        e += a * (nb[j][field] - own)
    for leader, b in inbox.b.items():
        e += b * (ld[leader][field] - own)
    return e


def neighbour_sum(inbox: Inbox, field: str, own: np.ndarray) -> np.ndarray:
    """sum_j a_ij (own - y_j) of a published field y (as in the seed's (2-14))."""
    s = np.zeros_like(own)
    nb = inbox.neighbours
    for j, a in inbox.a.items():
        s += a * (own - nb[j][field])
    return s
