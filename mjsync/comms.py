"""Channels: every piece of information an agent gets from another agent or a leader.

A *message* is a mapping of named fields (`"q"`, `"qd"`, or whatever a controller publishes,
e.g. RISE's `"chi_sgn_e2"`) to arrays. Each directed link sender -> receiver of the graph is one
`Channel`; a receiver's inbox is assembled from its incoming channels only, so a controller can
see nothing its neighbours did not send it.

Channel models are a small registry (`CHANNEL_MODELS`). This module has the ideal channel
(no delay, no loss, no corruption); delayed, corrupted and intermittent channels implement the
same two methods and plug in without touching controllers. Random channels draw from the
generator handed to their factory (see `mjsync.rng`), never from global state.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from mjsync.graph import Graph

Fields = Mapping[str, np.ndarray]


def freeze(fields: Mapping[str, ArrayLike]) -> dict[str, np.ndarray]:
    """Copies of the fields as read-only float arrays: nobody downstream can alter a message."""
    out = {}
    for k, v in fields.items():
        a = _array(v, dtype=float)
        a.setflags(write=False)
        out[k] = a
    return out


_array = np.array


def freeze_rows(block: ArrayLike, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """One message from the rows of a block (e.g. a leader's q, qd, qdd): ONE read-only copy of
    the whole block, each field a row of it (a read-only view). `block` is 2-D with one row per
    name, or 1-D with the rows concatenated (of equal length)."""
    a = _array(block, dtype=float)
    n = len(names)
    rows_given = a.ndim == 2 and a.shape[0] == n
    if not (rows_given or (a.ndim == 1 and n > 0 and a.shape[0] % n == 0)):
        raise ValueError(f"cannot split an array of shape {a.shape} into {n} rows")
    a.setflags(write=False)
    rows = a.reshape(n, -1)
    return {name: rows[k] for k, name in enumerate(names)}


class Channel(ABC):
    """One directed link."""

    @abstractmethod
    def send(self, t: float, fields: Fields) -> None:
        """The sender puts `fields` on the link at time t (fields already frozen)."""

    @abstractmethod
    def receive(self, t: float) -> Fields:
        """What the receiver holds from this link at time t (latest value of each field)."""


class IdealChannel(Channel):
    """Instant, lossless, exact."""

    def __init__(self) -> None:
        self._latest: dict[str, np.ndarray] = {}
        self._view = MappingProxyType(self._latest)

    def send(self, t: float, fields: Fields) -> None:
        self._latest.update(fields)

    def receive(self, t: float) -> Fields:
        return self._view


ChannelFactory = Callable[[str, str], Channel]
CHANNEL_MODELS: dict[str, Callable[..., Channel]] = {"ideal": IdealChannel}


class Network:
    """All channels of a graph: leaders -> pinned followers, followers -> their listeners."""

    def __init__(self, graph: Graph, factory: ChannelFactory) -> None:
        self.graph = graph
        self._out: dict[str, list[Channel]] = {}
        self._sends: dict[str, tuple[Callable[[float, Fields], None], ...]] = {}
        self._in: dict[str, dict[str, Channel]] = {f: {} for f in graph.followers}
        for sender in (*graph.leaders, *graph.followers):
            chans = []
            for receiver in graph.listeners(sender):
                ch = factory(sender, receiver)
                chans.append(ch)
                self._in[receiver][sender] = ch
            self._out[sender] = chans
            self._sends[sender] = tuple(ch.send for ch in chans)

    def broadcast(self, sender: str, t: float, fields: Mapping[str, ArrayLike]) -> None:
        msg = freeze(fields)
        for send in self._sends[sender]:
            send(t, msg)

    def broadcast_frozen(self, sender: str, t: float, msg: Fields) -> None:
        """`broadcast` of a message that is already frozen: read-only arrays that no one holds
        a writeable reference to (e.g. from `freeze_rows`, or rows of a fresh copy the caller
        made read-only). Saves the per-field copy."""
        for send in self._sends[sender]:
            send(t, msg)

    def collect(self, receiver: str, t: float) -> dict[str, Fields]:
        """{sender: fields} over the receiver's incoming channels."""
        return {s: ch.receive(t) for s, ch in self._in[receiver].items()}

    def incoming(self, receiver: str) -> Mapping[str, Channel]:
        """{sender: channel} of the receiver's incoming links (read-only)."""
        return MappingProxyType(self._in[receiver])
