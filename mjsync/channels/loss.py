"""A lossy channel (beyond the seed): each control step's message is lost with a probability
set by a two-state Gilbert-Elliott chain (good / bad), per link, from the link's seeded stream;
Bernoulli loss is the chain that stays good. A lost message leaves the receiver's last one in
place, with its stamp, so the receiver knows its age (t - stamp). The first broadcast (t = 0) is
always delivered. Delivered messages travel with a constant delay, read as in
`mjsync.channels.delay`.

    state_k = bad with probability p_gb from good, good with probability p_bg from bad
    lost_k  with probability loss_good (good) or loss_bad (bad)

Params (edges, 5): [dt, p_gb, p_bg, loss_good, loss_bad]; draws (K, edges, 3): [tau, switch,
loss] uniform in [0, 1) for the last two; state (B, edges, 3): [bad, delivered this step,
started].
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar, Literal

import numba
import numpy as np
from pydantic import Field, model_validator

from mjsync.channels.base import ChannelSpec
from mjsync.channels.delay import DelayModel, DelaySpecBase, read_delayed_edge
from mjsync.loop.abi import CHANNEL


class LossSpec(DelaySpecBase):
    model: Literal["loss"] = "loss"
    delay: float = Field(0.0, ge=0, allow_inf_nan=False, description="delay (s) of a message")
    p: float | None = Field(None, ge=0, le=1, description="Bernoulli: loss probability")
    p_gb: float | None = Field(None, ge=0, le=1, description="Gilbert-Elliott: good -> bad")
    p_bg: float | None = Field(None, ge=0, le=1, description="Gilbert-Elliott: bad -> good")
    loss_good: float = Field(0.0, ge=0, le=1, description="loss probability when good")
    loss_bad: float = Field(1.0, ge=0, le=1, description="loss probability when bad")

    @model_validator(mode="after")
    def _one_process(self) -> LossSpec:
        ge = self.p_gb is not None or self.p_bg is not None
        if self.p is not None and ge:
            raise ValueError("give p (Bernoulli) or p_gb and p_bg (Gilbert-Elliott), not both")
        if self.p is None and (self.p_gb is None or self.p_bg is None):
            raise ValueError("give p (Bernoulli) or both p_gb and p_bg (Gilbert-Elliott)")
        if self.p is not None and {"loss_good", "loss_bad"} & self.model_fields_set:
            raise ValueError("loss_good and loss_bad belong to Gilbert-Elliott, not to p")
        return self

    def chain(self) -> tuple[float, float, float, float]:
        """(p_gb, p_bg, loss_good, loss_bad)."""
        if self.p is not None:
            return 0.0, 1.0, self.p, 1.0
        assert self.p_gb is not None and self.p_bg is not None
        return self.p_gb, self.p_bg, self.loss_good, self.loss_bad


@numba.njit(CHANNEL, cache=True)
def read_lossy(t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
               out, out_t):  # fmt: skip
    """Round 0 (lo == 0) advances each link's chain and decides delivery; round 1 follows it."""
    for b in range(out.shape[0]):
        for g in range(edges.shape[0]):
            if lo == 0:
                if state[b, g, 2] == 0.0:  # the first broadcast: delivered, the chain good
                    state[b, g, 0] = 0.0
                    state[b, g, 1] = 1.0
                    state[b, g, 2] = 1.0
                else:
                    bad = state[b, g, 0] != 0.0
                    if bad:
                        bad = not (draws[k, g, 1] < params[g, 2])
                    else:
                        bad = draws[k, g, 1] < params[g, 1]
                    p = params[g, 4] if bad else params[g, 3]
                    state[b, g, 0] = 1.0 if bad else 0.0
                    state[b, g, 1] = 0.0 if draws[k, g, 2] < p else 1.0
            if state[b, g, 1] != 0.0:
                e = edges[g]
                read_delayed_edge(b, e, senders[e], t, draws[k, g, 0], params[g, 0], lo, hi,
                                  hist, head, count, out, out_t)  # fmt: skip


class Loss(DelayModel):
    name: ClassVar[str] = "loss"
    Spec: ClassVar[type[ChannelSpec]] = LossSpec
    kernel: ClassVar[object] = staticmethod(read_lossy)
    n_params: ClassVar[int] = 5
    n_draws: ClassVar[int] = 3
    n_state: ClassVar[int] = 3
    description: ClassVar[str] = "Bernoulli or Gilbert-Elliott packet loss, a constant delay"

    @classmethod
    def example(cls) -> ChannelSpec:
        return LossSpec(p_gb=0.1, p_bg=0.4, loss_good=0.05, delay=0.002)

    @classmethod
    def nominal(cls, spec: Any) -> float | str:
        return spec.delay

    @classmethod
    def params(cls, specs: Sequence[ChannelSpec], dt_control: float) -> np.ndarray:
        return np.array([[dt_control, *s.chain()] for s in specs]).reshape(len(specs), 5)  # type: ignore[attr-defined]

    @classmethod
    def draws(
        cls, specs: Sequence[ChannelSpec], rngs: Sequence[np.random.Generator], t: np.ndarray
    ) -> np.ndarray:
        out = np.zeros((len(t), len(specs), 3))
        out[..., :1] = super().draws(specs, rngs, t)  # the delay (draws nothing)
        for g, rng in enumerate(rngs):
            out[:, g, 1:] = rng.random((len(t), 2))
        return out
