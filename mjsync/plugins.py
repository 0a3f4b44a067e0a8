"""What a user brings without forking: a registry looks a name up among the built-ins, then the
installed entry points of its group (`[project.entry-points."mjsync.controllers"]`), then reads
it as `package.module:Class` and imports it. The class must be the registry's base class (a
user law is a `mjsync.controllers.Law`, held to the same rules as the built-in ones). A registry
of instances (the plant kinds) makes one of the class, once.

    controller       mjsync.controllers   mjsync.controllers.Law
    plant kind       mjsync.plants        mjsync.plants.Plant (an instance)
    channel model    mjsync.channels      mjsync.channels.ChannelModel
    disturbance      mjsync.disturbances  mjsync.disturbances.DisturbanceModel
    metric           mjsync.metrics       mjsync.metrics.Metric
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import metadata
from typing import Any

from mjsync.names import unknown


class PluginError(Exception):
    """A name that does not load: `str(err)` says which and why, in one line."""


@dataclass(frozen=True)
class Entry:
    name: str
    obj: Any
    source: str  # "built-in", "entry point (<distribution>)" or "module:attribute"


class Registry:
    """Named classes of one kind (`kind`, e.g. "controller") deriving from `base`; with
    `instances`, one instance of each (the built-ins are given as instances)."""

    def __init__(
        self,
        kind: str,
        group: str,
        base: type,
        builtins: Callable[[], Mapping[str, Any]],
        instances: bool = False,
        required: tuple[str, ...] = (),
        check: Callable[[type], str | None] | None = None,
    ) -> None:
        self.kind, self.group, self.base = kind, group, base
        self._builtins = builtins
        self.instances = instances
        self.required = required  # class attributes a user's class must define
        self.check = check  # what else is wrong with a user's class (None: nothing)

    def is_plugin(self, name: str) -> bool:
        """Whether `name` is not a built-in but an import path or an installed entry point."""
        return name not in self._builtins() and (":" in name or name in self._entry_points())

    def _entry_points(self) -> dict[str, metadata.EntryPoint]:
        return {ep.name: ep for ep in metadata.entry_points(group=self.group)}

    def names(self) -> list[str]:
        """Built-ins, then installed entry points (sorted each)."""
        built = sorted(self._builtins())
        return built + sorted(n for n in self._entry_points() if n not in built)

    def get(self, name: str) -> Any:
        """The class `name` stands for; PluginError (one line) when it cannot be loaded. The
        built-ins are looked up each time, imports and entry points loaded once."""
        built = self._builtins()
        return built[name] if name in built else _load(self, name)

    def entries(self) -> list[Entry]:
        """Every built-in and installed one, with where it comes from (an entry point that
        fails to load is listed with its error as the source)."""
        out = [Entry(n, c, "built-in") for n, c in sorted(self._builtins().items())]
        for n, ep in sorted(self._entry_points().items()):
            if n in self._builtins():
                continue
            dist = ep.dist.name if ep.dist is not None else "?"
            try:
                out.append(Entry(n, self.get(n), f"entry point ({dist})"))
            except PluginError as e:
                out.append(Entry(n, None, f"entry point ({dist}): {e}"))
        return out

    def _check(self, obj: Any, what: str) -> Any:
        if not (isinstance(obj, type) and issubclass(obj, self.base)):
            base = f"{self.base.__module__}.{self.base.__qualname__}"
            raise PluginError(f"{what} is not a {self.kind} (a subclass of {base})")
        missing = [a for a in self.required if not hasattr(obj, a)]
        if missing:
            raise PluginError(f"{what}: {obj.__qualname__} does not define {', '.join(missing)}")
        wrong = self.check(obj) if self.check is not None else None
        if wrong:
            raise PluginError(f"{what}: {wrong}")
        if self.instances:
            try:
                return obj()
            except Exception as e:
                raise PluginError(f"{what}: {obj.__qualname__}() fails ({e})") from None
        return obj


@cache
def _load(reg: Registry, name: str) -> Any:
    if ":" in name:
        module, _, attr = name.partition(":")
        try:
            mod = importlib.import_module(module)
        except Exception as e:  # an ImportError, or whatever the module raises on import
            raise PluginError(f"{reg.kind} {name!r}: cannot import {module!r} ({e})") from None
        obj = mod
        for part in attr.split("."):
            if not hasattr(obj, part):
                raise PluginError(f"{reg.kind} {name!r}: {module!r} has no {attr!r}") from None
            obj = getattr(obj, part)
        return reg._check(obj, f"{reg.kind} {name!r}")
    ep = reg._entry_points().get(name)
    if ep is None:
        listed = unknown(reg.kind, name, reg.names()).removesuffix(")")
        raise PluginError(f"{listed}; or package.module:Class)")
    try:
        obj = ep.load()
    except Exception as e:
        raise PluginError(
            f"{reg.kind} {name!r}: its entry point {ep.value!r} fails ({e})"
        ) from None
    return reg._check(obj, f"{reg.kind} {name!r} (entry point {ep.value!r})")
