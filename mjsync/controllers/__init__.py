"""Decentralized control laws, one module per equation set of the seed."""

from __future__ import annotations

from mjsync.controllers.base import Gains, Law
from mjsync.controllers.containment import Containment
from mjsync.controllers.delayed_pd import DelayedPD
from mjsync.controllers.nn_adaptive import NNAdaptive
from mjsync.controllers.reputation import Reputation
from mjsync.controllers.rise import Rise
from mjsync.controllers.sliding_mode import SlidingMode

CONTROLLERS: dict[str, type[Law]] = {
    c.name: c for c in (Rise, NNAdaptive, SlidingMode, Containment, DelayedPD, Reputation)
}

__all__ = ["CONTROLLERS", "Gains", "Law"]
