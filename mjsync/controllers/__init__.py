"""Decentralized control laws, one module per equation set of the seed."""

from __future__ import annotations

from mjsync.controllers.base import Controller, Gains, Inbox
from mjsync.controllers.rise import Rise

CONTROLLERS: dict[str, type[Controller]] = {c.name: c for c in (Rise,)}

__all__ = ["CONTROLLERS", "Controller", "Gains", "Inbox"]
