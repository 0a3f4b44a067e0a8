"""The agent of the seed's Chapter 5 simulation (Klotz 2015, Sec. 5.6): an instance of (5-1),
x'' = f(x, x') + u with unit inertia, in MuJoCo (models/unit_coriolis.xml).

    x1'' =  kappa sin(x2) (2 x1' x2' + x2'^2) - v1 x1' + u1
    x2'' = -kappa sin(x2) x1'^2                - v2 x2' + u2

(the Coriolis matrix of a two-link arm scaled by kappa, times x', minus viscous damping;
Table 5-1 gives kappa, v1, v2 per agent; the seed gives no units). A unit mass on two orthogonal
slides makes MuJoCo's mass matrix the identity; v1, v2 are the slides' joint damping (MuJoCo's
passive force -v x'); the kappa terms are added to qfrc_applied before every physics step by
the hook `KappaTerms`, after the disturbance has been written there. So MuJoCo's generalized
acceleration is the right-hand side above exactly (tests/test_plant_unit_coriolis.py).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

import numba
import numpy as np
from pydantic import Field

from mjsync.loop.abi import HOOK
from mjsync.loop.hooks import Hook, Stage
from mjsync.plants.base import AgentElements, Plant, PlantParams

if TYPE_CHECKING:
    from mjsync.world import World


class UnitCoriolisParams(PlantParams):
    kappa: float = Field(description="Coriolis scale of (5-1)'s instance, Table 5-1")
    v1: float = Field(ge=0, description="damping of x1, Table 5-1")
    v2: float = Field(ge=0, description="damping of x2, Table 5-1")


def drift(x: np.ndarray, xd: np.ndarray, p: UnitCoriolisParams) -> np.ndarray:
    """f(x, x') of the module docstring (2,), the damping included: the seed's equation."""
    s = p.kappa * math.sin(x[1])
    return np.array([
        s * (2 * xd[0] * xd[1] + xd[1] ** 2) - p.v1 * xd[0],
        -s * xd[0] ** 2 - p.v2 * xd[1],
    ])  # fmt: skip


@numba.njit(HOOK, cache=True)
def _kappa_terms(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """qfrc += the kappa terms of every agent: fdata[i, 0] = kappa_i; idata = [qadr (N*2) |
    dadr (N*2)]."""
    n_ag = u.shape[0]
    for i in range(n_ag):
        d0, d1 = idata[2 * n_ag + 2 * i], idata[2 * n_ag + 2 * i + 1]
        s = fdata[i, 0] * math.sin(qpos[idata[2 * i + 1]])
        v1, v2 = qvel[d0], qvel[d1]
        qfrc[d0] += s * (2.0 * v1 * v2 + v2 * v2)
        qfrc[d1] -= s * v1 * v1
    return 0


class KappaTerms(Hook):
    """The kappa terms of (5-1)'s instance as generalized forces (module docstring)."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_kappa_terms)

    def __init__(self, kappa: np.ndarray, qadr: np.ndarray, dadr: np.ndarray) -> None:
        self.fdata = np.asarray(kappa, float).reshape(-1, 1)
        self.idata = np.concatenate([qadr.reshape(-1), dadr.reshape(-1)]).astype(np.int64)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata


class UnitCoriolis(Plant):
    kind: ClassVar[str] = "unit_coriolis"
    coords: ClassVar[tuple[str, ...]] = ("x1", "x2")
    units: ClassVar[tuple[str, ...]] = ("", "")  # the seed gives none
    effort_units: ClassVar[tuple[str, ...]] = ("", "")
    joints: ClassVar[tuple[str, ...]] = ("x1", "x2")
    actuators: ClassVar[tuple[str, ...]] = ("u1", "u2")
    Params: ClassVar[type[PlantParams]] = UnitCoriolisParams
    model_file: ClassVar[str] = "unit_coriolis.xml"
    spacing: ClassVar[float] = 1.0
    rk4: ClassVar[bool] = False  # the kappa terms are applied once per physics step

    def default_params(self) -> UnitCoriolisParams:
        return UnitCoriolisParams(kappa=0.3, v1=5.0, v2=1.0)  # Table 5-1, agent 1

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """v1, v2 into the slides' damping (kappa goes to the hook)."""
        assert isinstance(params, UnitCoriolisParams)
        agent.joint("x1").damping = [params.v1, 0.0, 0.0]  # linear coefficient only
        agent.joint("x2").damping = [params.v2, 0.0, 0.0]

    def hooks(self, world: World) -> list[Hook]:
        kappa = [p.kappa for p in world.params]  # type: ignore[attr-defined]
        return [KappaTerms(np.array(kappa), world.qadr, world.dadr)]
