"""REMUS 100 AUV in six degrees of freedom: the seed's Sec. 3.4 follower (Prestero 2001, fully
actuated: three forces and three moments, fins and propeller not modelled).

Body frame, nu = (u, v, w, p, q, r), eta = (x, y, z, phi, theta, psi) north-east-down with zyx
Euler angles (Fossen 2011, Ch. 2 and 7; `mjsync.plants.hydro`):

    M nu' + C(nu) nu + D(nu) nu + g(eta) + d = tau,    M = M_RB + M_A,
    M_RB = [[m I, -m S(r_g)], [m S(r_g), I_o]],  r_g = (0, 0, z_g), I_o about the origin (CB),
    M_A = -[[X_udot, 0, 0, 0, 0, 0], [0, Y_vdot, 0, 0, 0, Y_rdot], [0, 0, Z_wdot, 0, Z_qdot, 0],
            [0, 0, 0, K_pdot, 0, 0], [0, 0, M_wdot, 0, M_qdot, 0], [0, N_vdot, 0, 0, 0, N_rdot]],
    C(nu) nu = Kirchhoff's form of M (C_RB + C_A),
    D(nu) nu = -(X_uu u|u|, Y_vv v|v| + Y_rr r|r|, Z_ww w|w| + Z_qq q|q|, K_pp p|p|,
                 M_ww w|w| + M_qq q|q|, N_vv v|v| + N_rr r|r|),
    g(eta) = ((W - B) s_theta, -(W - B) c_theta s_phi, -(W - B) c_theta c_phi,
              z_g W c_theta s_phi, z_g W s_theta, 0).

Kinematics: p' = R nu_1 with R = Rz(psi) Ry(theta) Rx(phi), eta_2' = T(phi, theta) nu_2; the
Jacobian J = diag(R^T, T^-1) maps q' to nu (nu = J q'), a generalized force Q of q is the body
wrench J^-T Q (forces R^T Q_lin, moments T^T Q_ang). Singular at theta = +-pi/2.

How MuJoCo carries it. The hull hangs in a frame turned by pi about x (MuJoCo's world is z-up),
slides x, y, z and hinges psi, theta, phi give q, and the body holds the rigid body only (mass at
the centre of gravity, inertia about it), with MuJoCo's gravity off. MuJoCo's own dynamics in
these coordinates are J^T (M_RB nu' + C_RB(nu) nu) = Q for its body acceleration nu'. Before
every physics step the hook `Hydrodynamics6` computes the model's nu' from the control u and the
force f already applied (the disturbance), and applies

    qfrc_applied = J^T (M_RB nu' + C_RB(nu) nu) - u,

so that MuJoCo's acceleration is the model's (tests/test_plant_remus100.py: within 1e-8 relative
of an independent implementation at random states). No mass matrix or bias force of MuJoCo's is
needed: only J, and C_RB of the rigid body by Kirchhoff's form of M_RB.

Parameters (SI), Prestero's tables as transcribed for this benchmark: m = 30.51 kg, W = 299 N,
B = 306 N, z_g = 0.0196 m, I_o = diag(0.177, 3.45, 3.45) kg m^2 (taken about the origin);
added mass X_udot = -0.93 kg, Y_vdot = Z_wdot = -35.5 kg, Y_rdot = N_vdot = 1.93 kg m,
Z_qdot = M_wdot = -1.93 kg m, M_qdot = N_rdot = -4.88 kg m^2, K_pdot = -0.0141 kg m^2; drag
X_uu = -1.62 kg/m, Y_vv = Z_ww = -131 kg/m, Y_rr = 0.632 kg m, Z_qq = -0.632 kg m,
M_ww = 3.18 kg, N_vv = -3.18 kg, M_qq = N_rr = -9.40 kg m^2, K_pp = -1.30e-3 kg m^2. The
tabulated added-mass cross terms (X_wq, X_vr, ...) are C_A written out and are not added again.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

import numba
import numpy as np
import sympy
from pydantic import Field

from mjsync.expr.core import RAND, T
from mjsync.loop.abi import HOOK
from mjsync.loop.hooks import Hook, Stage
from mjsync.plants.base import AgentElements, Plant, PlantParams
from mjsync.plants.hydro import (
    A6,
    RHS,
    SCRATCH,
    Craft,
    DampingTerm,
    kirchhoff,
    spatial_acceleration,
)
from mjsync.rng import stream

if TYPE_CHECKING:
    from mjsync.world import World


class AuvParams(PlantParams):
    """The rigid body, added mass, drag and restoring forces of (Sec. 3.4); defaults: REMUS 100."""

    m: float = Field(30.51, gt=0, description="kg")
    W: float = Field(299.0, ge=0, description="N, weight")
    B: float = Field(306.0, ge=0, description="N, buoyancy")
    zg: float = Field(0.0196, description="m, centre of gravity below the centre of buoyancy")
    Ixx: float = Field(0.177, gt=0, description="kg m^2, about the origin")
    Iyy: float = Field(3.45, gt=0, description="kg m^2")
    Izz: float = Field(3.45, gt=0, description="kg m^2")
    X_udot: float = -0.93
    Y_vdot: float = -35.5
    Z_wdot: float = -35.5
    Y_rdot: float = 1.93
    N_vdot: float = 1.93
    Z_qdot: float = -1.93
    M_wdot: float = -1.93
    M_qdot: float = -4.88
    N_rdot: float = -4.88
    K_pdot: float = -0.0141
    X_uu: float = -1.62
    Y_vv: float = -131.0
    Z_ww: float = -131.0
    Y_rr: float = 0.632
    Z_qq: float = -0.632
    M_ww: float = 3.18
    N_vv: float = -3.18
    M_qq: float = -9.40
    N_rr: float = -9.40
    K_pp: float = -1.30e-3


def skew(r: np.ndarray) -> np.ndarray:
    """S(r) with S(r) v = r x v."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def rigid_body(p: AuvParams) -> np.ndarray:
    """M_RB (6, 6) about the origin."""
    S = skew(np.array([0.0, 0.0, p.zg]))
    M = np.zeros((6, 6))
    M[:3, :3] = p.m * np.eye(3)
    M[:3, 3:], M[3:, :3] = -p.m * S, p.m * S
    M[3:, 3:] = np.diag([p.Ixx, p.Iyy, p.Izz])
    return M


def added_mass(p: AuvParams) -> np.ndarray:
    """M_A (6, 6)."""
    A = np.zeros((6, 6))
    A[0, 0], A[1, 1], A[2, 2], A[3, 3] = p.X_udot, p.Y_vdot, p.Z_wdot, p.K_pdot
    A[4, 4], A[5, 5] = p.M_qdot, p.N_rdot
    A[1, 5], A[5, 1], A[2, 4], A[4, 2] = p.Y_rdot, p.N_vdot, p.Z_qdot, p.M_wdot
    return -A


U, V, W_, P, Q, R = range(6)


def craft(p: AuvParams) -> Craft:
    """The body-frame model (drag as D(nu) terms: D_ij += -coef |nu_k|)."""
    t = DampingTerm
    damping = (
        t(U, U, U, 1, -p.X_uu),
        t(V, V, V, 1, -p.Y_vv), t(V, R, R, 1, -p.Y_rr),
        t(W_, W_, W_, 1, -p.Z_ww), t(W_, Q, Q, 1, -p.Z_qq),
        t(P, P, P, 1, -p.K_pp),
        t(Q, W_, W_, 1, -p.M_ww), t(Q, Q, Q, 1, -p.M_qq),
        t(R, V, V, 1, -p.N_vv), t(R, R, R, 1, -p.N_rr),
    )  # fmt: skip
    return Craft(rigid_body(p) + added_mass(p), damping, (0, 1, 2, 3, 4, 5))


def restoring(p: AuvParams, phi: float, theta: float) -> np.ndarray:
    """g(eta) (6,)."""
    sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    wb = p.W - p.B
    return np.array([wb * st, -wb * ct * sp, -wb * ct * cp, p.zg * p.W * ct * sp,
                     p.zg * p.W * st, 0.0])  # fmt: skip


DRAG = ("X_uu", "Y_vv", "Y_rr", "Z_ww", "Z_qq", "K_pp", "M_ww", "M_qq", "N_vv", "N_rr")
# fdata row of a vehicle: [W - B | z_g W | M_RB (36) | the DRAG derivatives | Craft.inertia_row]
RB, DR = 2, 38
CRAFT = DR + len(DRAG)


@numba.njit(cache=True, inline="always")
def drag_times(f, i, nu):
    """D(nu) nu of the quadratic drag, the derivatives at f[i, DR:] in `DRAG` order."""
    o = DR
    u, v, w, p, q, r = nu
    au, av, aw, ap, aq, ar = abs(u) * u, abs(v) * v, abs(w) * w, abs(p) * p, abs(q) * q, abs(r) * r
    return (
        -f[i, o] * au,
        -(f[i, o + 1] * av + f[i, o + 2] * ar),
        -(f[i, o + 3] * aw + f[i, o + 4] * aq),
        -f[i, o + 5] * ap,
        -(f[i, o + 6] * aw + f[i, o + 7] * aq),
        -(f[i, o + 8] * av + f[i, o + 9] * ar),
    )


@numba.njit(cache=True, inline="always")
def _rotation(phi, theta, psi):
    """R = Rz(psi) Ry(theta) Rx(phi), row-major 9-tuple."""
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    ss, cs = math.sin(psi), math.cos(psi)
    return (
        cs * ct, -ss * cf + cs * st * sf, ss * sf + cs * cf * st,
        ss * ct, cs * cf + sf * st * ss, -cs * sf + st * ss * cf,
        -st, ct * sf, ct * cf,
    )  # fmt: skip


@numba.njit(cache=True, inline="always")
def _pose_and_nu(qpos, qvel, idata, qa, da):
    """(R, sin phi, cos phi, sin theta, cos theta, nu) of the vehicle whose coordinates' qpos
    and dof addresses start at idata[qa], idata[da]: nu = J q' (v = R^T p', omega =
    T^-1 eta_2')."""
    phi, theta, psi = qpos[idata[qa + 3]], qpos[idata[qa + 4]], qpos[idata[qa + 5]]
    Rm = _rotation(phi, theta, psi)
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    pd0, pd1, pd2 = qvel[idata[da]], qvel[idata[da + 1]], qvel[idata[da + 2]]
    fd, td, sd = qvel[idata[da + 3]], qvel[idata[da + 4]], qvel[idata[da + 5]]
    nu = (Rm[0] * pd0 + Rm[3] * pd1 + Rm[6] * pd2, Rm[1] * pd0 + Rm[4] * pd1 + Rm[7] * pd2,
          Rm[2] * pd0 + Rm[5] * pd1 + Rm[8] * pd2, fd - sd * st,
          td * cf + sd * ct * sf, -td * sf + sd * ct * cf)  # fmt: skip
    return Rm, sf, cf, st, ct, nu


@numba.njit(HOOK, cache=True)
def _hydrodynamics_6dof(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """qfrc = J^T (M_RB nu' + C_RB nu) - u for every vehicle (module docstring); fdata: one row
    per vehicle (RB, CRAFT), then the scratch row; idata = [qadr (N*6) | dadr (N*6)]."""
    n_ag = u.shape[0]
    w = fdata.shape[0] - 1
    for i in range(n_ag):
        qa, da = 6 * i, 6 * n_ag + 6 * i
        Rm, sf, cf, st, ct, v = _pose_and_nu(qpos, qvel, idata, qa, da)
        # body wrench of u + f: R^T Q_lin, T^T Q_ang; minus drag and restoring forces g(eta)
        Q0, Q1, Q2 = (
            u[i, 0] + qfrc[idata[da]],
            u[i, 1] + qfrc[idata[da + 1]],
            u[i, 2] + qfrc[idata[da + 2]],
        )
        Q3, Q4, Q5 = (
            u[i, 3] + qfrc[idata[da + 3]],
            u[i, 4] + qfrc[idata[da + 4]],
            u[i, 5] + qfrc[idata[da + 5]],
        )
        wb, zw = fdata[i, 0], fdata[i, 1]
        tt = st / ct
        dv = drag_times(fdata, i, v)
        h = (
            Rm[0] * Q0 + Rm[3] * Q1 + Rm[6] * Q2 - wb * st - dv[0],
            Rm[1] * Q0 + Rm[4] * Q1 + Rm[7] * Q2 + wb * ct * sf - dv[1],
            Rm[2] * Q0 + Rm[5] * Q1 + Rm[8] * Q2 + wb * ct * cf - dv[2],
            Q3 - zw * ct * sf - dv[3],
            sf * tt * Q3 + cf * Q4 + sf / ct * Q5 - zw * st - dv[4],
            cf * tt * Q3 - sf * Q4 + cf / ct * Q5 - dv[5],
        )
        nd = spatial_acceleration(fdata, i, CRAFT, v, h)
        # body wrench MuJoCo's rigid body needs: M_RB nu' + C_RB(nu) nu (Kirchhoff)
        for r in range(6):  # a = M_RB nu at RHS, f = M_RB nu' at A6 (scratch)
            s_nu, s_acc = 0.0, 0.0
            for c in range(6):
                mrc = fdata[i, RB + 6 * r + c]
                s_nu += mrc * v[c]
                s_acc += mrc * nd[c]
            fdata[w, RHS + r] = s_nu
            fdata[w, A6 + r] = s_acc
        a = (fdata[w, RHS], fdata[w, RHS + 1], fdata[w, RHS + 2],
             fdata[w, RHS + 3], fdata[w, RHS + 4], fdata[w, RHS + 5])  # fmt: skip
        c6 = kirchhoff(v, a)
        f0, f1, f2 = fdata[w, A6] + c6[0], fdata[w, A6 + 1] + c6[1], fdata[w, A6 + 2] + c6[2]
        f3, f4, f5 = fdata[w, A6 + 3] + c6[3], fdata[w, A6 + 4] + c6[4], fdata[w, A6 + 5] + c6[5]
        # generalized: J^T f = (R f_lin, T^-T f_ang), T^-1 = [[1, 0, -st], [0, cf, ct sf],
        # [0, -sf, ct cf]] (it maps eta_2' to omega)
        for c in range(3):
            qfrc[idata[da + c]] = Rm[3 * c] * f0 + Rm[3 * c + 1] * f1 + Rm[3 * c + 2] * f2
        qfrc[idata[da + 3]] = f3
        qfrc[idata[da + 4]] = cf * f4 - sf * f5
        qfrc[idata[da + 5]] = -st * f3 + ct * sf * f4 + ct * cf * f5
        for c in range(6):
            qfrc[idata[da + c]] -= u[i, c]
    return 0


class Hydrodynamics6(Hook):
    """The AUV model imposed on MuJoCo's rigid bodies (module docstring)."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_hydrodynamics_6dof)

    def __init__(self, params: list[AuvParams], qadr: np.ndarray, dadr: np.ndarray) -> None:
        rows = [[p.W - p.B, p.zg * p.W, *rigid_body(p).ravel(), *(getattr(p, k) for k in DRAG),
                 *craft(p).inertia_row()] for p in params]  # fmt: skip
        self.fdata = np.zeros((len(rows) + 1, max(len(rows[0]), SCRATCH)))
        self.fdata[:-1, : len(rows[0])] = rows
        self.idata = np.concatenate([qadr.reshape(-1), dadr.reshape(-1)]).astype(np.int64)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata


@numba.njit(HOOK, cache=True)
def _body_disturbance_6dof(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """qfrc -= J^T d_b with d_b = sum of the terms coef(t, rand) * (1 or nu_var) per entry;
    fdata: this chunk's coefficient table (physics steps, terms); idata = [qadr (N*6) |
    dadr (N*6) | n_terms | (agent, entry, var) per term, grouped by agent]."""
    n_ag = u.shape[0]
    base = 12 * n_ag
    n_terms = idata[base]
    term = 0
    while term < n_terms:
        i = idata[base + 1 + 3 * term]
        qa, da = 6 * i, 6 * n_ag + 6 * i
        Rm, sf, cf, st, ct, nu = _pose_and_nu(qpos, qvel, idata, qa, da)
        d0 = d1 = d2 = d3 = d4 = d5 = 0.0
        while term < n_terms and idata[base + 1 + 3 * term] == i:
            e, var = idata[base + 2 + 3 * term], idata[base + 3 + 3 * term]
            v = fdata[j, term] * (1.0 if var < 0 else nu[var])
            if e == 0:
                d0 += v
            elif e == 1:
                d1 += v
            elif e == 2:
                d2 += v
            elif e == 3:
                d3 += v
            elif e == 4:
                d4 += v
            else:
                d5 += v
            term += 1
        # the disturbance enters the left side (M nu' + ... + d = tau): apply -J^T d_b
        for c in range(3):
            qfrc[idata[da + c]] -= Rm[3 * c] * d0 + Rm[3 * c + 1] * d1 + Rm[3 * c + 2] * d2
        qfrc[idata[da + 3]] -= d3
        qfrc[idata[da + 4]] -= cf * d4 - sf * d5
        qfrc[idata[da + 5]] -= -st * d3 + ct * sf * d4 + ct * cf * d5
    return 0


class BodyDisturbance6(Hook):
    """Body-frame disturbances d_b(t, nu, rand) of the seed's Sec. 3.4, before every physics
    step, ahead of the hydrodynamics (which then read them as applied forces). rand() is drawn
    per physics step from the scenario's stream ("disturbance", agent, entry); the draws of a
    step are kept, so a chunk asked again after an early return gets the same numbers."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_body_disturbance_6dof)

    def __init__(self, world: World, forces: dict, seed: int, dt: float, n_sub: int) -> None:
        self.dt, self.n_sub = dt, n_sub
        terms, fns, rand_of = [], [], []
        self.streams: list[np.random.Generator] = []
        for i, slot in enumerate(world.agents):
            force = forces.get(slot.name)
            if force is None:
                continue
            for e in range(6):
                parts = [(-1, force.c0[e]), *enumerate(force.coefs[e])]
                rand_col = -1
                for var, c in parts:
                    if c == 0:
                        continue
                    if c.has(RAND) and rand_col < 0:
                        rand_col = len(self.streams)
                        self.streams.append(stream(seed, "disturbance", slot.name, str(e)))
                    terms.append((i, e, var))
                    fns.append(sympy.lambdify((T, RAND), c, modules="numpy"))
                    rand_of.append(rand_col)
        self.terms, self.fns, self.rand_of = terms, fns, rand_of
        self.draws = np.zeros((0, len(self.streams)))
        qd = np.concatenate([world.qadr.reshape(-1), world.dadr.reshape(-1)])
        flat = [v for tr in terms for v in tr]
        self.idata = np.concatenate([qd, [len(terms)], flat]).astype(np.int64)

    def _rand(self, s0: int, s1: int) -> np.ndarray:
        if len(self.draws) < s1:
            new = [g.uniform(-1.0, 1.0, s1 - len(self.draws)) for g in self.streams]
            self.draws = np.concatenate([self.draws, np.array(new).reshape(len(new), -1).T])
        return self.draws[s0:s1]

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        s0, s1 = k0 * self.n_sub, k1 * self.n_sub
        t = np.arange(s0, s1) * self.dt
        R = self._rand(s0, s1)
        table = np.zeros((max(s1 - s0, 1), max(len(self.terms), 1)))
        for c, (fn, rc) in enumerate(zip(self.fns, self.rand_of, strict=True)):
            table[: s1 - s0, c] = fn(t, R[:, rc] if rc >= 0 else 0.0)
        return table, self.idata


class Remus100(Plant):
    kind: ClassVar[str] = "remus100"
    coords: ClassVar[tuple[str, ...]] = ("x", "y", "z", "phi", "theta", "psi")
    units: ClassVar[tuple[str, ...]] = ("m", "m", "m", "rad", "rad", "rad")
    effort_units: ClassVar[tuple[str, ...]] = ("N", "N", "N", "N m", "N m", "N m")
    joints: ClassVar[tuple[str, ...]] = ("x", "y", "z", "phi", "theta", "psi")
    actuators: ClassVar[tuple[str, ...]] = ("Fx", "Fy", "Fz", "Mphi", "Mtheta", "Mpsi")
    Params: ClassVar[type[PlantParams]] = AuvParams
    model_file: ClassVar[str] = "remus100.xml"
    spacing: ClassVar[float] = 2.0
    shared_frame: ClassVar[bool] = True
    rk4: ClassVar[bool] = False  # the hydrodynamics are applied once per physics step
    motors: ClassVar[bool] = False  # the hydrodynamics read u as the applied force
    gravity: ClassVar[bool] = False  # weight and buoyancy are the hook's g(eta)
    hull_geoms: ClassVar[tuple[str, ...]] = ("hull", "nose", "tail")
    body_velocities: ClassVar[tuple[str, ...]] = ("u", "v", "w", "p", "q", "r")
    position_coords: ClassVar[tuple[int, ...]] = (0, 1, 2)
    angle_coords: ClassVar[tuple[int, ...]] = (3, 4, 5)

    def default_params(self) -> AuvParams:
        return AuvParams()

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        """The rigid body: mass at the centre of gravity, inertia about it; M positive definite."""
        assert isinstance(params, AuvParams)
        craft(params).check()
        hull = agent.body("hull")
        mz2 = params.m * params.zg**2
        inertia = [params.Ixx - mz2, params.Iyy - mz2, params.Izz]
        if min(inertia) <= 0:
            raise ValueError("the inertia about the centre of gravity is not positive")
        craft(params).check(rigid=(params.m, *inertia))
        a, b, c = inertia
        if a + b < c or b + c < a or a + c < b:
            raise ValueError(
                f"the inertia about the centre of gravity {[round(x, 6) for x in inertia]} "
                "breaks the triangle inequality (no rigid body has it)"
            )
        hull.mass, hull.ipos, hull.inertia = params.m, [0.0, 0.0, params.zg], inertia
        hull.explicitinertial = True

    def body_disturbance(
        self, world: World, forces: dict, seed: int, dt: float, n_sub: int
    ) -> Hook:
        return BodyDisturbance6(world, forces, seed, dt, n_sub)

    def world_position(self, q: np.ndarray) -> np.ndarray:
        """North-east-down (x, y, z) is MuJoCo's (x, -y, -z) (the frame turned by pi about x)."""
        q = np.asarray(q, dtype=float)
        return np.stack([q[..., 0], -q[..., 1], -q[..., 2]], axis=-1)

    def hooks(self, world: World) -> list[Hook]:
        params = list(world.params)
        assert all(isinstance(p, AuvParams) for p in params)
        return [Hydrodynamics6(params, world.qadr, world.dadr)]  # type: ignore[arg-type]
