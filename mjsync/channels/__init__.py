"""Channel models: one module per model, registered by name."""

from __future__ import annotations

from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.channels.ideal import Ideal, IdealSpec

CHANNELS: dict[str, type[ChannelModel]] = {c.name: c for c in (Ideal,)}
# the schema's union of channel specs (discriminated by `model`)
AnyChannelSpec = IdealSpec

__all__ = ["CHANNELS", "AnyChannelSpec", "ChannelModel", "ChannelSpec"]
