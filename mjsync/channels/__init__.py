"""Channel models: one module per model, registered by name."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.channels.delay import (
    Constant,
    ConstantSpec,
    ExprDelay,
    ExprDelaySpec,
    Jitter,
    JitterSpec,
)
from mjsync.channels.ideal import Ideal, IdealSpec
from mjsync.channels.loss import Loss, LossSpec

CHANNELS: dict[str, type[ChannelModel]] = {
    c.name: c for c in (Ideal, Constant, Jitter, ExprDelay, Loss)
}
# the schema's union of channel specs (discriminated by `model`)
AnyChannelSpec = Annotated[
    IdealSpec | ConstantSpec | JitterSpec | ExprDelaySpec | LossSpec,
    Field(discriminator="model"),
]

__all__ = ["CHANNELS", "AnyChannelSpec", "ChannelModel", "ChannelSpec", "IdealSpec"]
