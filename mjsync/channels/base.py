"""What a channel model is: per directed link, how a receiver's message is made from the
sender's broadcast history.

A model is a pydantic spec (`ChannelSpec` subclass, discriminated by `model`) plus a compiled
read kernel with the CHANNEL signature of `mjsync.loop.abi`. The loop keeps every sender's
broadcasts in a ring buffer of `history_steps()` control steps; a model reads its edges' messages
from it (the ideal channel: the newest slot; a delay: an older one, interpolated). Per-edge
parameters, random draws from each link's own seeded stream, and per-edge state are arrays with
a row per edge. Every model also states its delay estimate tau_hat_ji(t) (`estimate_at`), which
a self-delaying law reads its own history with (docs/delays.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mjsync.loop.abi import CHANNEL, Compiled


class ChannelSpec(BaseModel):
    """Base of every channel model's parameters: strict; `model` names the kind."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    model: str


class ChannelModel:
    """One kind of channel. Subclasses set `Spec`, `kernel`, and the array sizes."""

    name: ClassVar[str]
    Spec: ClassVar[type[ChannelSpec]]
    kernel: ClassVar[object]  # numba dispatcher with the CHANNEL signature
    n_params: ClassVar[int] = 0
    n_draws: ClassVar[int] = 0
    n_state: ClassVar[int] = 0
    description: ClassVar[str] = ""

    @classmethod
    def example(cls) -> ChannelSpec:
        """A spec with typical parameters (tests run every model with it)."""
        return cls.Spec(model=cls.name)

    @classmethod
    def compiled(cls) -> Compiled:
        return Compiled(cls.kernel, CHANNEL)

    @classmethod
    def max_delay(cls, spec: ChannelSpec, t: np.ndarray) -> float:
        """The largest delay (s) of a link over the control steps at times t (n,)."""
        return 0.0

    @classmethod
    def estimate_at(cls, spec: ChannelSpec, t: np.ndarray) -> np.ndarray:
        """(n,) the receiver's delay estimate tau_hat_ji (s) at times t (none: 0)."""
        return np.zeros(len(t))

    @classmethod
    def check(cls, spec: ChannelSpec, t: np.ndarray) -> None:
        """Raise ValueError (the reason) if the link cannot run over the times t (n,)."""

    @classmethod
    def history_steps(cls, specs: Sequence[ChannelSpec], dt_control: float, t: np.ndarray
                      ) -> int:  # fmt: skip
        """Ring-buffer slots the links of these specs need over the times t: 1 (the newest
        message only) without delay, else the slots a read at the largest delay interpolates
        between."""
        tau = max((cls.max_delay(s, t) for s in specs), default=0.0)
        return slots_for(tau, dt_control)

    @classmethod
    def params(cls, specs: Sequence[ChannelSpec], dt_control: float) -> np.ndarray:
        """(len(specs), n_params) per-edge parameters."""
        return np.zeros((len(specs), cls.n_params))

    @classmethod
    def draws(
        cls, specs: Sequence[ChannelSpec], rngs: Sequence[np.random.Generator], t: np.ndarray
    ) -> np.ndarray:
        """(len(t), len(specs), n_draws) per-step numbers for the control steps at times t:
        random ones each link's from its own stream, in step order."""
        return np.zeros((len(t), len(specs), cls.n_draws))

    @classmethod
    def delays(cls, draws: np.ndarray) -> np.ndarray:
        """(K, edges) the delay (s) of each edge at each step of `draws` (as `draws` made)."""
        return np.zeros(draws.shape[:2])


def slots_for(tau: float, dt_control: float) -> int:
    """Ring slots for reads up to tau seconds back: the newest, and the two a read at tau
    interpolates between."""
    if tau <= 0.0:
        return 1
    return math.ceil(tau / dt_control - 1e-9) + 2
