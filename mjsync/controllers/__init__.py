"""Decentralized control laws, one module per equation set of the seed."""

from __future__ import annotations

from mjsync.controllers.base import Gains, Law
from mjsync.controllers.containment import Containment
from mjsync.controllers.delayed_pd import DelayedPD
from mjsync.controllers.nn_adaptive import NNAdaptive
from mjsync.controllers.reputation import Reputation
from mjsync.controllers.rise import Rise
from mjsync.controllers.sliding_mode import SlidingMode
from mjsync.plugins import PluginError, Registry

CONTROLLERS: dict[str, type[Law]] = {
    c.name: c for c in (Rise, NNAdaptive, SlidingMode, Containment, DelayedPD, Reputation)
}
# the built-ins, installed entry points of "mjsync.controllers", or package.module:Class
LAWS = Registry("controller", "mjsync.controllers", Law, lambda: CONTROLLERS,
                required=("name", "GainsModel", "control_kernel"))  # fmt: skip


def get_law(name: str) -> type[Law]:
    """The law a scenario's `controller.type` names (PluginError when it does not load)."""
    return LAWS.get(name)


__all__ = ["CONTROLLERS", "LAWS", "Gains", "Law", "PluginError", "get_law"]
