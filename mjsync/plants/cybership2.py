"""CyberShip II in the plane: the seed's Sec. 2.5.2 surface ship, (2-39) and (2-40).

Body frame (2-39), nu = (u, v, r) surge, sway, yaw rate (`mjsync.plants.hydro`):

    M nu' + C(nu) nu + D(nu) nu + d = u_nu,
    M = [[m11, 0, 0], [0, m22, m23], [0, m23, m33]]
    C(nu) = [[0, 0, -m22 v - m23 r], [0, 0, m11 u], [m22 v + m23 r, -m11 u, 0]]
    D(nu) = [[Xu + Xuu |u| + Xuuu u^2, 0, 0],
             [0, Yv + Yvv |v| + Yrv |r|, Yr + Yvr |v| + Yrr |r|],
             [0, Nv + Nvv |v| + Nrv |r|, Nr + Nvr |v| + Nrr |r|]]

Earth-fixed (2-40), q = (x, y, psi), q' = J(psi) nu with J the rotation about z:
M' q'' + C' q' + D' q' + d' = u', M' = J^-T M J^-1 (the seed prints J^-T M J^-T, a typo),
C' = J^-T (C - M J^-1 J') J^-1, D' = J^-T D J^-1, d' = J^-T d, u' = J^-T u_nu.

How MuJoCo carries it. MuJoCo's translational mass is one number per body, so sway's 8 kg more
added mass than surge's (and the centre-of-gravity coupling m23) cannot be a body's inertia.
The body holds the rigid-body part only, with its centre of mass on the yaw axis, so MuJoCo's
mass matrix is Mj = diag(m, m, Iz) and its bias forces are zero. Before every physics step
the hook `Hydrodynamics` reads q, q', the hull's orientation J(psi) (MuJoCo's xmat of this
state: the kernel runs it between mj_step1 and mj_step2), the control u' and the generalized
force f already applied (the disturbance, -d'), computes the model's acceleration

    q'' = J nu' + J' nu,   nu' = M^-1 (J^T (u' + f) - C(nu) nu - D(nu) nu),   nu = J^T q'

and sets qfrc_applied = Mj q'' - u'. MuJoCo then computes Mj^-1 (u' + qfrc_applied) = q'':
its acceleration is the model's (tests/test_plant_cybership2.py: within 1e-12 relative of an
independent implementation of (2-40) at random states). C(nu) nu is Kirchhoff's form of
`mjsync.plants.hydro` (in the plane), D(nu) nu is evaluated in closed form from the named
coefficients (`damping_times`: fifteen numbers a ship, read at every physics step). Contacts
(plant.contacts: true) add their forces on top, acting on the rigid body only.

Parameters (SI; Skjetne, Smogeli and Fossen 2004, as the seed prints them): m11 = m - X_udot
= 25.8 kg, m22 = m - Y_vdot = 33.8 kg, m23 = m x_g - Y_rdot = 1.01 kg m (x_g = 0.0425 m of an
earlier report; the 2004 paper's 0.046 m would give 1.09), m33 = Iz - N_rdot = 2.76 kg m^2;
rigid body m = 23.8 kg, Iz = 1.76 kg m^2. Damping coefficients are D's entries as printed:
Xu 0.72 N s/m, Xuu 1.33 N s^2/m^2, Xuuu 5.87 N s^3/m^3; Yv 0.890 N s/m, Yvv 36.5 N s^2/m^2,
Yrv 0.805 N s^2, Yr 7.25 N s, Yvr 0.845 N s^2, Yrr 3.45 N s^2 m; Nv 0.0313 N s, Nvv 3.96 N s^2,
Nrv -0.130 N s^2 m, Nr 1.90 N m s, Nvr 0.080 N s^2 m, Nrr 0.75 N m s^2.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

import numba
import numpy as np
from pydantic import Field

from mjsync.loop.abi import HOOK, U8
from mjsync.loop.hooks import Hook, Stage
from mjsync.plants.base import AgentElements, Plant, PlantParams
from mjsync.plants.hydro import Craft, DampingTerm, planar_acceleration

if TYPE_CHECKING:
    from mjsync.world import World


class ShipParams(PlantParams):
    """M, D of (2-39) and the rigid body MuJoCo carries; defaults: the seed's Sec. 2.5.2."""

    m11: float = Field(25.8, gt=0, description="kg, m - X_udot")
    m22: float = Field(33.8, gt=0, description="kg, m - Y_vdot")
    m23: float = Field(1.01, description="kg m, m x_g - Y_rdot")
    m33: float = Field(2.76, gt=0, description="kg m^2, Iz - N_rdot")
    mass: float = Field(23.8, gt=0, description="kg, rigid body (MuJoCo's body mass)")
    Iz: float = Field(1.76, gt=0, description="kg m^2, rigid body yaw inertia (MuJoCo's)")
    Xu: float = 0.72
    Xuu: float = 1.33
    Xuuu: float = 5.87
    Yv: float = 0.890
    Yvv: float = 36.5
    Yrv: float = 0.805
    Yr: float = 7.25
    Yvr: float = 0.845
    Yrr: float = 3.45
    Nv: float = 0.0313
    Nvv: float = 3.96
    Nrv: float = -0.130
    Nr: float = 1.90
    Nvr: float = 0.080
    Nrr: float = 0.75


U, V, R = 0, 1, 2  # indices into nu = (u, v, r)


def craft(p: ShipParams) -> Craft:
    """The body-frame model of one ship (dofs u, v, r of the six)."""
    M = np.array([[p.m11, 0.0, 0.0], [0.0, p.m22, p.m23], [0.0, p.m23, p.m33]])
    t = DampingTerm
    damping = (
        t(U, U, U, 0, p.Xu), t(U, U, U, 1, p.Xuu), t(U, U, U, 2, p.Xuuu),
        t(V, V, V, 0, p.Yv), t(V, V, V, 1, p.Yvv), t(V, V, R, 1, p.Yrv),
        t(V, R, V, 0, p.Yr), t(V, R, V, 1, p.Yvr), t(V, R, R, 1, p.Yrr),
        t(R, V, V, 0, p.Nv), t(R, V, V, 1, p.Nvv), t(R, V, R, 1, p.Nrv),
        t(R, R, V, 0, p.Nr), t(R, R, V, 1, p.Nvr), t(R, R, R, 1, p.Nrr),
    )  # fmt: skip
    return Craft(M, damping, (0, 1, 5))


DAMPING = ("Xu", "Xuu", "Xuuu", "Yv", "Yvv", "Yrv", "Yr", "Yvr", "Yrr",
           "Nv", "Nvv", "Nrv", "Nr", "Nvr", "Nrr")  # fmt: skip
# fdata row of a ship: [Mj diag (3) | the DAMPING coefficients | Craft.inertia_row]
DAMP, CRAFT = 3, 3 + len(DAMPING)


@numba.njit(cache=True, inline="always")
def damping_times(f, i, u, v, r):
    """D(nu) nu of (2-39), the coefficients at f[i, DAMP:] in `DAMPING` order."""
    o = DAMP
    au, av, ar = abs(u), abs(v), abs(r)
    d11 = f[i, o] + f[i, o + 1] * au + f[i, o + 2] * u * u
    d22 = f[i, o + 3] + f[i, o + 4] * av + f[i, o + 5] * ar
    d23 = f[i, o + 6] + f[i, o + 7] * av + f[i, o + 8] * ar
    d32 = f[i, o + 9] + f[i, o + 10] * av + f[i, o + 11] * ar
    d33 = f[i, o + 12] + f[i, o + 13] * av + f[i, o + 14] * ar
    return d11 * u, d22 * v + d23 * r, d32 * v + d33 * r


@numba.njit(HOOK, cache=True)
def _planar_hydrodynamics(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """qfrc = Mj q''_model - u' for every ship (module docstring). fdata: one row per ship
    (DAMP, CRAFT); idata = [dadr (N*3) | hull body id (N)]; J(psi) from the hull's xmat."""
    n_ag = u.shape[0]
    for i in range(n_ag):
        # unsigned: no wraparound test at each access (mjsync.loop.abi.U8)
        d0, d1, d2 = U8(idata[3 * i]), U8(idata[3 * i + 1]), U8(idata[3 * i + 2])
        r9 = U8(9 * idata[3 * n_ag + i])
        c, s = xmat[r9], xmat[r9 + 3]  # cos psi, sin psi
        xd, yd, r = qvel[d0], qvel[d1], qvel[d2]
        fx, fy, fn = u[i, 0] + qfrc[d0], u[i, 1] + qfrc[d1], u[i, 2] + qfrc[d2]
        nu_u, nu_v = c * xd + s * yd, c * yd - s * xd  # nu = J^T q'
        du, dv, dr = damping_times(fdata, i, nu_u, nu_v, r)
        ud, vd, rd = planar_acceleration(
            fdata, i, CRAFT, nu_u, nu_v, r, c * fx + s * fy - du, c * fy - s * fx - dv, fn - dr
        )
        xdd = c * ud - s * vd - r * (s * nu_u + c * nu_v)  # q'' = J nu' + J' nu
        ydd = s * ud + c * vd + r * (c * nu_u - s * nu_v)
        qfrc[d0] = fdata[i, 0] * xdd - u[i, 0]
        qfrc[d1] = fdata[i, 1] * ydd - u[i, 1]
        qfrc[d2] = fdata[i, 2] * rd - u[i, 2]
    return 0


class Hydrodynamics(Hook):
    """The seed's ship model imposed on MuJoCo's rigid bodies (module docstring)."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_planar_hydrodynamics)

    def __init__(self, params: list[ShipParams], dadr: np.ndarray, hull: np.ndarray) -> None:
        """dadr (N, 3) the ships' dofs, hull (N,) their hull body ids."""
        self.fdata = np.array(
            [[p.mass, p.mass, p.Iz, *(getattr(p, k) for k in DAMPING), *craft(p).inertia_row()]
             for p in params]
        )  # fmt: skip
        self.idata = np.concatenate([dadr.reshape(-1), hull.reshape(-1)]).astype(np.int64)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata


class CyberShip2(Plant):
    kind: ClassVar[str] = "cybership2"
    coords: ClassVar[tuple[str, ...]] = ("x", "y", "psi")
    units: ClassVar[tuple[str, ...]] = ("m", "m", "rad")
    effort_units: ClassVar[tuple[str, ...]] = ("N", "N", "N m")
    joints: ClassVar[tuple[str, ...]] = ("x", "y", "psi")
    actuators: ClassVar[tuple[str, ...]] = ("Fx", "Fy", "Mz")
    Params: ClassVar[type[PlantParams]] = ShipParams
    model_file: ClassVar[str] = "cybership2.xml"
    spacing: ClassVar[float] = 2.0
    shared_frame: ClassVar[bool] = True
    rk4: ClassVar[bool] = False  # the hydrodynamics are applied once per physics step
    motors: ClassVar[bool] = False  # the hydrodynamics read u as the applied force
    hull_geoms: ClassVar[tuple[str, ...]] = ("hull_aft", "hull_bow")
    position_coords: ClassVar[tuple[int, ...]] = (0, 1)
    angle_coords: ClassVar[tuple[int, ...]] = (2,)

    def default_params(self) -> ShipParams:
        return ShipParams()

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """The rigid body's mass and yaw inertia; M must be positive definite."""
        assert isinstance(params, ShipParams)
        craft(params).check(rigid=(params.mass, params.Iz))
        hull = agent.body("hull")
        hull.mass = params.mass
        hull.inertia = [params.Iz / 10, params.Iz, params.Iz]  # only Iz acts (no roll, pitch)
        hull.explicitinertial = True

    def hooks(self, world: World) -> list[Hook]:
        params = list(world.params)
        assert all(isinstance(p, ShipParams) for p in params)
        hull = world.model.dof_bodyid[world.dadr[:, 2]]
        return [Hydrodynamics(params, world.dadr, hull)]  # type: ignore[arg-type]
