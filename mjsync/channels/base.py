"""What a channel model is: per directed link, how a receiver's message is made from the
sender's broadcast history.

A model is a pydantic spec (`ChannelSpec` subclass, discriminated by `model`) plus a compiled
read kernel with the CHANNEL signature of `mjsync.loop.abi`. The loop keeps every sender's
broadcasts in a ring buffer of `history_steps()` control steps; a model reads its edges' messages
from it (the ideal channel: the newest slot; a delay: an older one). Per-edge parameters, random
draws from each link's own seeded stream, and per-edge state are arrays with a row per edge.
"""

from __future__ import annotations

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
    def history_steps(cls, specs: Sequence[ChannelSpec], dt_control: float) -> int:
        """Ring-buffer slots the links of these specs need (1: the newest message only)."""
        return 1

    @classmethod
    def params(cls, specs: Sequence[ChannelSpec]) -> np.ndarray:
        """(len(specs), n_params) per-edge parameters."""
        return np.zeros((len(specs), cls.n_params))

    @classmethod
    def draws(
        cls, specs: Sequence[ChannelSpec], rngs: Sequence[np.random.Generator], steps: int
    ) -> np.ndarray:
        """(steps, len(specs), n_draws) random numbers for the next `steps` control steps, each
        link's from its own stream."""
        return np.zeros((steps, len(specs), cls.n_draws))
