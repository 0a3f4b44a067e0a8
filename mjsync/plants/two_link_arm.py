"""Planar two-link arm of the seed's Sec. 2.4 (Klotz 2015, Table 2-1), in MuJoCo.

The seed writes each follower as (2-2) with G = 0:

    u = M(q) q'' + C(q, q') q' + F_d q' + d(t),
    M(q) = [[p1 + 2 p3 c2, p2 + p3 c2],
            [p2 + p3 c2,   p2        ]],
    C(q, q') = [[-p3 s2 q2', -p3 s2 (q1' + q2')],
                [ p3 s2 q1',  0                ]],
    F_d = diag(fd1, fd2)

with c2 = cos q2, s2 = sin q2. A rigid planar arm with link-1 length l1, link masses m1, m2,
centre-of-mass offsets lc1, lc2 and inertias I1, I2 about the joint axis (through the COM) has
exactly this form with

    p3 = m2 l1 lc2,   p2 = m2 lc2^2 + I2,   p1 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2) + I2.

Given (p1, p2, p3) the mapping is not unique; `inertials` fixes l1 = 0.5 m and lc1 = l1 / 2,
puts the COM of link 2 at a fraction f = 0.8 of the largest offset that keeps I2 > 0
(lc2 < p2 l1 / p3), and splits what is left of p1 equally between m1 lc1^2 and I1:

    lc2 = f p2 l1 / p3,  m2 = p3 / (l1 lc2),  I2 = p2 - m2 lc2^2 = (1 - f) p2,
    m1 lc1^2 = I1 = (p1 - m2 (l1^2 + lc2^2) - I2) / 2   (must be > 0: checked).

Joint axes are vertical, so gravity exerts no torque (G = 0); joint damping realizes F_d q'.
Link 2 is drawn 2 lc2 long so that its COM sits at its middle. Units: SI (kg, m, kg m^2,
N m s / rad for damping, N m for torques).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import Field

from mjsync.plants.base import AgentElements, Plant, PlantParams

L1 = 0.5  # m, link-1 length (a modelling choice; the seed gives only p1..p3)
LC2_FRACTION = 0.8  # lc2 as a fraction of its upper bound p2 l1 / p3


class ArmParams(PlantParams):
    """The seed's Table 2-1 parameters of one arm."""

    p1: float = Field(gt=0, description="kg m^2")
    p2: float = Field(gt=0, description="kg m^2")
    p3: float = Field(gt=0, description="kg m^2")
    fd1: float = Field(ge=0, description="N m s / rad, joint-1 viscous friction")
    fd2: float = Field(ge=0, description="N m s / rad, joint-2 viscous friction")


@dataclass(frozen=True)
class Inertials:
    m1: float
    lc1: float
    I1: float
    m2: float
    lc2: float
    I2: float


def inertials(p: ArmParams) -> Inertials:
    """Link masses, COM offsets and inertias that realize (p1, p2, p3); see module docstring."""
    lc2 = LC2_FRACTION * p.p2 * L1 / p.p3
    m2 = p.p3 / (L1 * lc2)
    i2 = p.p2 - m2 * lc2**2
    rest = p.p1 - m2 * (L1**2 + lc2**2) - i2
    if rest <= 0:
        raise ValueError(
            f"p1={p.p1} is too small for p2={p.p2}, p3={p.p3}: a rigid arm needs "
            f"p1 > p3^2/(f p2) + p2 = {p.p1 - rest:.4g}"
        )
    lc1 = L1 / 2
    out = Inertials(m1=rest / 2 / lc1**2, lc1=lc1, I1=rest / 2, m2=m2, lc2=lc2, I2=i2)
    if not all(math.isfinite(v) and v > 0 for v in vars(out).values()):
        raise ValueError(
            f"p1={p.p1}, p2={p.p2}, p3={p.p3} give no finite positive masses and inertias"
        )
    return out


def mass_matrix(q: np.ndarray, p: ArmParams) -> np.ndarray:
    """The seed's M(q) (Sec. 2.4)."""
    c2 = np.cos(q[1])
    m12 = p.p2 + p.p3 * c2
    return np.array([[p.p1 + 2 * p.p3 * c2, m12], [m12, p.p2]])


def coriolis(q: np.ndarray, qd: np.ndarray, p: ArmParams) -> np.ndarray:
    """The seed's C(q, q') (Sec. 2.4)."""
    s2 = np.sin(q[1])
    return np.array([[-p.p3 * s2 * qd[1], -p.p3 * s2 * (qd[0] + qd[1])], [p.p3 * s2 * qd[0], 0.0]])


def friction(qd: np.ndarray, p: ArmParams) -> np.ndarray:
    """F = F_d q' (Sec. 2.4)."""
    return np.array([p.fd1 * qd[0], p.fd2 * qd[1]])


class TwoLinkArm(Plant):
    kind: ClassVar[str] = "two_link_arm"
    coords: ClassVar[tuple[str, ...]] = ("q1", "q2")
    units: ClassVar[tuple[str, ...]] = ("rad", "rad")
    effort_units: ClassVar[tuple[str, ...]] = ("N m", "N m")
    joints: ClassVar[tuple[str, ...]] = ("q1", "q2")
    actuators: ClassVar[tuple[str, ...]] = ("u1", "u2")
    Params: ClassVar[type[PlantParams]] = ArmParams
    model_file: ClassVar[str] = "two_link_arm.xml"
    spacing: ClassVar[float] = 3.0

    def default_params(self) -> ArmParams:
        return ArmParams(p1=3.7, p2=0.22, p3=0.19, fd1=5.3, fd2=1.1)

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """Inertials of `inertials(params)` and joint damping (fd1, fd2) into one arm."""
        assert isinstance(params, ArmParams)
        ine = inertials(params)
        link1, link2 = agent.body("link1"), agent.body("link2")
        link1.mass, link1.ipos, link1.inertia = ine.m1, [ine.lc1, 0, 0], [ine.I1] * 3
        link2.mass, link2.ipos, link2.inertia = ine.m2, [ine.lc2, 0, 0], [ine.I2] * 3
        link1.explicitinertial = link2.explicitinertial = True
        link2.pos = [L1, 0, 0]
        agent.geom("link1_geom").fromto = [0, 0, 0, L1, 0, 0]
        agent.geom("link2_geom").fromto = [0, 0, 0, 2 * ine.lc2, 0, 0]
        agent.site("tip").pos = [2 * ine.lc2, 0, 0]
        agent.joint("q1").damping = [params.fd1] + [0.0] * 2
        agent.joint("q2").damping = [params.fd2] + [0.0] * 2
