"""A point mass on a rail: the double integrator m q'' = u of the seed's Sec. 4.2.2
(Klotz 2015), in MuJoCo (models/point_mass.xml).

One coordinate x (m), a slide joint along the world x axis with no damping, armature or
friction, driven by a motor of gear 1 (u in N). The seed does not give m_1, m_2; its claims
hold with m = 3 kg (docs/delays.md), the default here.
"""

from __future__ import annotations

from typing import ClassVar

from pydantic import Field

from mjsync.plants.base import AgentElements, Plant, PlantParams


class PointMassParams(PlantParams):
    mass: float = Field(3.0, gt=0, allow_inf_nan=False, description="m (kg)")


class PointMass(Plant):
    kind: ClassVar[str] = "point_mass"
    coords: ClassVar[tuple[str, ...]] = ("x",)
    units: ClassVar[tuple[str, ...]] = ("m",)
    effort_units: ClassVar[tuple[str, ...]] = ("N",)
    joints: ClassVar[tuple[str, ...]] = ("x",)
    actuators: ClassVar[tuple[str, ...]] = ("u",)
    Params: ClassVar[type[PlantParams]] = PointMassParams
    model_file: ClassVar[str] = "point_mass.xml"
    spacing: ClassVar[float] = 1.0
    position_coords: ClassVar[tuple[int, ...]] = (0,)

    def default_params(self) -> PointMassParams:
        return PointMassParams()

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """The mass m into the body (its inertia does not matter: the body only slides)."""
        assert isinstance(params, PointMassParams)
        agent.body("mass").mass = params.mass
