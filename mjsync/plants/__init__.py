"""Plant kinds: one module per kind, each naming the MJCF file of one agent.

A plant declares its generalized coordinates (the seed's q), the MuJoCo joint and actuator that
realize each coordinate, a strict parameter model, its MJCF file in models/, and how to write
one agent's parameters into its elements (`configure`). The world composes many agents into
one model from that file (see `mjsync.world`).
"""

from __future__ import annotations

from mjsync.names import unknown
from mjsync.plants.base import Plant
from mjsync.plants.cybership2 import CyberShip2
from mjsync.plants.point_mass import PointMass
from mjsync.plants.remus100 import Remus100
from mjsync.plants.two_link_arm import TwoLinkArm
from mjsync.plants.unit_coriolis import UnitCoriolis

PLANTS: dict[str, Plant] = {
    p.kind: p for p in (TwoLinkArm(), CyberShip2(), Remus100(), PointMass(), UnitCoriolis())
}


def get_plant(kind: str) -> Plant:
    try:
        return PLANTS[kind]
    except KeyError:
        raise KeyError(unknown("plant kind", kind, sorted(PLANTS))) from None


__all__ = ["PLANTS", "Plant", "get_plant"]
