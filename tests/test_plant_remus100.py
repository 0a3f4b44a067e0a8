"""REMUS 100: MuJoCo's generalized acceleration is the body-frame model of Sec. 3.4 mapped to
(x, y, z, phi, theta, psi). The reference is written again here: Newton-Euler for the rigid
body, Fossen's C_A for the added mass, the drag and restoring forces term by term, and the
Euler-angle kinematics differentiated by hand."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from mjsync.plants.remus100 import AuvParams, Hydrodynamics6, Remus100, craft, restoring


def rot(phi: float, theta: float, psi: float) -> np.ndarray:
    cf, sf, ct, st, cs, ss = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))  # fmt: skip
    Rz = np.array([[cs, -ss, 0], [ss, cs, 0], [0, 0, 1]])
    Ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    Rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
    return Rz @ Ry @ Rx


def t_inv(phi: float, theta: float) -> np.ndarray:
    """omega = T^-1 (phi', theta', psi')."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return np.array([[1, 0, -st], [0, cf, ct * sf], [0, -sf, ct * cf]])


def reference_nu_dot(p: AuvParams, eta: np.ndarray, nu: np.ndarray, tau: np.ndarray):
    """nu' of M nu' + C nu + D nu + g = tau, every term written out."""
    m, rg = p.m, np.array([0.0, 0.0, p.zg])
    Io = np.diag([p.Ixx, p.Iyy, p.Izz])
    v, w = nu[:3], nu[3:]
    # rigid body about the origin (Newton-Euler), its Coriolis-centripetal part
    c_rb = np.concatenate([m * (np.cross(w, v) + np.cross(w, np.cross(w, rg))),
                           m * np.cross(rg, np.cross(w, v)) + np.cross(w, Io @ w)])  # fmt: skip
    M_rb = np.block([[m * np.eye(3), -m * np.array([[0, -rg[2], 0], [rg[2], 0, 0], [0, 0, 0]])],
                     [m * np.array([[0, -rg[2], 0], [rg[2], 0, 0], [0, 0, 0]]), Io]])  # fmt: skip
    # added mass: C_A written out for this M_A (the hydrodynamic derivatives' signs)
    Xu, Yv, Zw, Kp, Mq, Nr = p.X_udot, p.Y_vdot, p.Z_wdot, p.K_pdot, p.M_qdot, p.N_rdot
    u, vv, ww, pp, q, r = nu
    a_u, a_v, a_w = Xu * u, Yv * vv + p.Y_rdot * r, Zw * ww + p.Z_qdot * q
    b_p, b_q, b_r = Kp * pp, p.M_wdot * ww + Mq * q, p.N_vdot * vv + Nr * r
    C_a = np.array([
        [0, 0, 0, 0, -a_w, a_v],
        [0, 0, 0, a_w, 0, -a_u],
        [0, 0, 0, -a_v, a_u, 0],
        [0, -a_w, a_v, 0, -b_r, b_q],
        [a_w, 0, -a_u, b_r, 0, -b_p],
        [-a_v, a_u, 0, -b_q, b_p, 0],
    ])  # fmt: skip
    c_a = C_a @ nu
    M_a = -np.array([[Xu, 0, 0, 0, 0, 0], [0, Yv, 0, 0, 0, p.Y_rdot], [0, 0, Zw, 0, p.Z_qdot, 0],
                     [0, 0, 0, Kp, 0, 0], [0, 0, p.M_wdot, 0, Mq, 0],
                     [0, p.N_vdot, 0, 0, 0, Nr]])  # fmt: skip
    drag = -np.array([p.X_uu * u * abs(u), p.Y_vv * vv * abs(vv) + p.Y_rr * r * abs(r),
                      p.Z_ww * ww * abs(ww) + p.Z_qq * q * abs(q), p.K_pp * pp * abs(pp),
                      p.M_ww * ww * abs(ww) + p.M_qq * q * abs(q),
                      p.N_vv * vv * abs(vv) + p.N_rr * r * abs(r)])  # fmt: skip
    g = restoring(p, eta[3], eta[4])
    return np.linalg.solve(M_rb + M_a, tau - c_rb - c_a - drag - g)


def eta_dd(eta, eta_d, nu_dot):
    """q'' from nu': v' = R^T p'' - omega x v, omega' = T^-1 e2'' + (T^-1)' e2'."""
    phi, theta, psi = eta[3:]
    fd, td, _ = eta_d[3:]
    R, Ti = rot(phi, theta, psi), t_inv(phi, theta)
    v, w = R.T @ eta_d[:3], Ti @ eta_d[3:]
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    dTi = np.array([[0, 0, -ct * td], [0, -sf * fd, -st * td * sf + ct * cf * fd],
                    [0, -cf * fd, -st * td * cf - ct * sf * fd]])  # fmt: skip
    p_dd = R @ (nu_dot[:3] + np.cross(w, v))
    e2_dd = np.linalg.solve(Ti, nu_dot[3:] - dTi @ eta_d[3:])
    return np.concatenate([p_dd, e2_dd])


def random_params(rng) -> AuvParams:
    """Every parameter scaled by U(0.8, 1.2); Iyy and Izz by the same factor (a slender body)."""
    vals = {k: v * rng.uniform(0.8, 1.2) for k, v in AuvParams().model_dump().items()}
    vals["Izz"] = vals["Iyy"]
    return AuvParams(**vals)


def test_mujoco_acceleration_is_the_model() -> None:
    """>= 100 random poses (|theta| < 1.3 rad), velocities, inputs and disturbances."""
    rng = np.random.default_rng(34)
    plant = Remus100()
    worst, n = 0.0, 0
    for _ in range(40):
        p = random_params(rng)
        spec = plant.spec(p)
        spec.option.gravity = [0.0, 0.0, 0.0]
        model = spec.compile()
        data = mujoco.MjData(model)
        qadr = np.array([[model.jnt_qposadr[model.joint(j).id] for j in plant.joints]])
        dadr = np.array([[model.jnt_dofadr[model.joint(j).id] for j in plant.joints]])
        hook = Hydrodynamics6([p], qadr, dadr)
        fdata, idata = hook.data(0, 1)
        for _ in range(3):
            eta = np.concatenate([rng.uniform(-20, 20, 3), rng.uniform(-3, 3, 1),
                                  rng.uniform(-1.3, 1.3, 1), rng.uniform(-4, 4, 1)])  # fmt: skip
            eta_d = rng.uniform(-1.5, 1.5, 6) * rng.choice([0.01, 1.0, 3.0])
            u = rng.uniform(-200, 200, 6)
            d = rng.uniform(-10, 10, 6)
            data.qpos[qadr[0]], data.qvel[dadr[0]] = eta, eta_d
            data.ctrl[[model.actuator(a).id for a in plant.actuators]] = u
            data.qfrc_applied[:] = 0.0
            data.qfrc_applied[dadr[0]] = -d
            assert hook.kernel(0, 0, 0.0, 0, data.qpos, data.qvel, data.qfrc_applied,
                               data.xmat.ravel(), 0, u[None].copy(), fdata, idata) == 0  # fmt: skip
            mujoco.mj_forward(model, data)
            R, Ti = rot(*eta[3:]), t_inv(eta[3], eta[4])
            nu = np.concatenate([R.T @ eta_d[:3], Ti @ eta_d[3:]])
            Q = u - d
            tau = np.concatenate([R.T @ Q[:3], np.linalg.inv(Ti).T @ Q[3:]])
            ref = eta_dd(eta, eta_d, reference_nu_dot(p, eta, nu, tau))
            err = np.linalg.norm(data.qacc[dadr[0]] - ref) / np.linalg.norm(ref)
            worst = max(worst, err)
            n += 1
    assert n >= 100
    assert worst <= 1e-8, worst


def test_body_frame_model_is_the_reference() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        p = random_params(rng)
        eta = rng.uniform(-1, 1, 6)
        nu, tau = rng.uniform(-2, 2, 6), rng.uniform(-100, 100, 6)
        ours = craft(p).acceleration(nu, tau - restoring(p, eta[3], eta[4]))
        np.testing.assert_allclose(ours, reference_nu_dot(p, eta, nu, tau), rtol=1e-10, atol=1e-12)


def test_world_position_is_where_mujoco_puts_the_body() -> None:
    plant = Remus100()
    model = plant.spec(AuvParams()).compile()
    data = mujoco.MjData(model)
    q = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    data.qpos[[model.jnt_qposadr[model.joint(j).id] for j in plant.joints]] = q
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.xpos[model.body("hull").id], plant.world_position(q))
    R = data.xmat[model.body("hull").id].reshape(3, 3)
    flip = np.diag([1.0, -1.0, -1.0])  # the NED frame in MuJoCo's z-up world
    np.testing.assert_allclose(R, flip @ rot(0.1, 0.2, 0.3), atol=1e-12)


@pytest.mark.parametrize(
    ("params", "reason"),
    [({"Ixx": 0.01, "zg": 0.05}, "not positive"), ({"Izz": 9.0}, "triangle inequality"),
     ({"Y_vdot": 100.0}, "not positive definite")],
)  # fmt: skip
def test_unphysical_parameters_are_errors(params: dict, reason: str) -> None:
    with pytest.raises(ValueError, match=reason):
        Remus100().spec(AuvParams(**params))
