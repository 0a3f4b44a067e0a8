"""The echo of a link: its receiver's own broadcast history read at the receiver's delay
estimate tau_hat_ji(t) of that link, the q_i(t - tau_hat_ji) of the seed's self-delayed
feedback (4-2). Not a link model: the loop adds one echo row per in-link of a law that asks
for it (`Law.self_delay`), reading the receiver's own history with the delayed read of
`mjsync.channels.delay`. Draws: (K, edges, 1) each link's estimate at each step.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.channels.delay import DelayModel
from mjsync.channels.ideal import IdealSpec


def model_of(spec: ChannelSpec) -> type[ChannelModel]:
    from mjsync.channels import get_channel

    return get_channel(spec.model)


class Echo(DelayModel):
    name: ClassVar[str] = "echo"
    Spec: ClassVar[type[ChannelSpec]] = IdealSpec  # echoes the links' own specs
    description: ClassVar[str] = "the receiver's own history at its delay estimate"

    @classmethod
    def max_delay(cls, spec: ChannelSpec, t: np.ndarray) -> float:
        return float(model_of(spec).estimate_at(spec, t).max(initial=0.0))

    @classmethod
    def draws(
        cls, specs: Sequence[ChannelSpec], rngs: Sequence[np.random.Generator], t: np.ndarray
    ) -> np.ndarray:
        out = np.zeros((len(t), len(specs), 1))
        for g, spec in enumerate(specs):
            out[:, g, 0] = model_of(spec).estimate_at(spec, t)
        return out
