"""Plant kinds: one module per kind, each naming the MJCF file of one agent.

A plant declares its generalized coordinates (the seed's q), the MuJoCo joint and actuator that
realize each coordinate, a strict parameter model, its MJCF file in models/, and how to write
one agent's parameters into its elements (`configure`). The world composes many agents into
one model from that file (see `mjsync.world`).
"""

from __future__ import annotations

from mjsync.plants.base import Plant
from mjsync.plants.cybership2 import CyberShip2
from mjsync.plants.point_mass import PointMass
from mjsync.plants.remus100 import Remus100
from mjsync.plants.two_link_arm import TwoLinkArm
from mjsync.plants.unit_coriolis import UnitCoriolis
from mjsync.plugins import Registry

PLANTS: dict[str, Plant] = {
    p.kind: p for p in (TwoLinkArm(), CyberShip2(), Remus100(), PointMass(), UnitCoriolis())
}


# the built-ins, installed entry points of "mjsync.plants", or package.module:Class (a Plant
# subclass whose `model_file` is an absolute path to its MJCF)
PLANT_KINDS = Registry(
    "plant kind", "mjsync.plants", Plant, lambda: PLANTS, instances=True,
    required=("kind", "coords", "joints", "actuators", "Params", "model_file"),
)  # fmt: skip


def get_plant(kind: str) -> Plant:
    """The plant `plant.kind` names (PluginError when it does not load)."""
    return PLANT_KINDS.get(kind)


__all__ = ["PLANTS", "PLANT_KINDS", "Plant", "get_plant"]
