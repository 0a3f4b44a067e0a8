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

from mjsync.graph import Graph

Fields = Mapping[str, np.ndarray]


def freeze(fields: Mapping[str, np.ndarray | float]) -> dict[str, np.ndarray]:
    """Copies of the fields as read-only float arrays: nobody downstream can alter a message."""
    out = {}
    for k, v in fields.items():
        a = np.array(v, dtype=float)
        a.setflags(write=False)
        out[k] = a
    return out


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
        self._in: dict[str, dict[str, Channel]] = {f: {} for f in graph.followers}
        for sender in (*graph.leaders, *graph.followers):
            chans = []
            for receiver in graph.listeners(sender):
                ch = factory(sender, receiver)
                chans.append(ch)
                self._in[receiver][sender] = ch
            self._out[sender] = chans

    def broadcast(self, sender: str, t: float, fields: Mapping[str, np.ndarray | float]) -> None:
        msg = freeze(fields)
        for ch in self._out[sender]:
            ch.send(t, msg)

    def collect(self, receiver: str, t: float) -> dict[str, Fields]:
        """{sender: fields} over the receiver's incoming channels."""
        return {s: ch.receive(t) for s, ch in self._in[receiver].items()}
