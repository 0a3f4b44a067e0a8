"""Channel models: one module per model, registered by name. A user's model (a
`ChannelModel` subclass with its `Spec`) is named in `model:` by `package.module:Class` or by
an entry point of the group "mjsync.channels"; its spec is validated by its own `Spec`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, SerializationInfo, ValidationError, WrapSerializer, WrapValidator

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
from mjsync.plugins import PluginError, Registry

CHANNELS: dict[str, type[ChannelModel]] = {
    c.name: c for c in (Ideal, Constant, Jitter, ExprDelay, Loss)
}


def _spec_of(cls: type) -> str | None:
    spec = getattr(cls, "Spec", None)
    if not (isinstance(spec, type) and issubclass(spec, ChannelSpec)):
        return f"{cls.__qualname__}.Spec is not a mjsync.channels.ChannelSpec subclass"
    return None


CHANNEL_MODELS = Registry("channel model", "mjsync.channels", ChannelModel, lambda: CHANNELS,
                          required=("name", "kernel"), check=_spec_of)  # fmt: skip


def get_channel(name: str) -> type[ChannelModel]:
    """The model a spec's `model` names (PluginError when it does not load)."""
    return CHANNEL_MODELS.get(name)


def _plugin_spec(v: Any, handler: Any) -> Any:
    """A user's model's spec validated by its own `Spec`; the built-ins by the union."""
    name = v.get("model") if isinstance(v, dict) else None
    if not (isinstance(name, str) and CHANNEL_MODELS.is_plugin(name)):
        return handler(v)
    try:
        model = get_channel(name)
        return model.Spec.model_validate(v)  # its `model` stays the name the file gives
    except PluginError as e:
        raise ValueError(str(e)) from None
    except ValidationError as e:  # said as a built-in's spec error is (key path and reason)
        from mjsync.scenario import first_error

        err = first_error(Path(name), e)
        raise ValueError(f"channel model {name!r}: {err.path}: {err.reason}") from None


def _dump_spec(v: Any, handler: Any, info: SerializationInfo) -> Any:
    if isinstance(v, ChannelSpec) and not isinstance(v, BUILTIN_SPECS):
        return v.model_dump(mode=info.mode, by_alias=info.by_alias)
    return handler(v)


BUILTIN_SPECS = (IdealSpec, ConstantSpec, JitterSpec, ExprDelaySpec, LossSpec)
# the schema's union of channel specs (discriminated by `model`), or a user's model's spec
AnyChannelSpec = Annotated[
    IdealSpec | ConstantSpec | JitterSpec | ExprDelaySpec | LossSpec,
    Field(discriminator="model"),
    WrapValidator(_plugin_spec),
    WrapSerializer(_dump_spec),
]

__all__ = [
    "CHANNELS", "CHANNEL_MODELS", "AnyChannelSpec", "ChannelModel", "ChannelSpec", "IdealSpec",
    "get_channel",
]  # fmt: skip
