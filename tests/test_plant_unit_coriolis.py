"""The Chapter 5 agent in MuJoCo: its generalized acceleration is the seed's instance of (5-1)
(Sec. 5.6) at random states and inputs, for every agent of Table 5-1, and the world composes
four of them with the right parameters."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjsync.plants import get_plant
from mjsync.plants.unit_coriolis import UnitCoriolisParams, _kappa_terms, drift

TABLE_5_1 = [(0.3, 5.0, 1.0), (0.7, 5.5, 0.5), (0.5, 4.5, 0.7), (0.9, 4.0, 1.2)]  # kappa, v1, v2


def seed_equation(x, xd, u, kappa, v1, v2):
    """Sec. 5.6 as printed: [[k s xd2, k s (xd1 + xd2)], [-k s xd1, 0]] xd - diag(v1, v2) xd + u."""
    s = np.sin(x[1])
    C = np.array([[kappa * s * xd[1], kappa * s * (xd[0] + xd[1])], [-kappa * s * xd[0], 0.0]])
    return C @ xd - np.diag([v1, v2]) @ xd + u


@pytest.mark.parametrize("row", TABLE_5_1)
def test_mujoco_acceleration_is_the_seeds_equation(row) -> None:
    kappa, v1, v2 = row
    params = UnitCoriolisParams(kappa=kappa, v1=v1, v2=v2)
    model = get_plant("unit_coriolis").spec(params).compile()
    data = mujoco.MjData(model)
    M = np.zeros((2, 2))
    rng = np.random.default_rng(51)
    fdata = np.array([[kappa]])
    idata = np.array([0, 1, 0, 1], dtype=np.int64)
    for _ in range(200):
        x, xd, u = rng.uniform(-3, 3, 2), rng.uniform(-20, 20, 2), rng.uniform(-500, 500, 2)
        data.qpos[:], data.qvel[:], data.ctrl[:] = x, xd, u
        data.qfrc_applied[:] = 0.0
        mj = (data.qpos, data.qvel, data.qfrc_applied, data.xmat.ravel())
        _kappa_terms(0, 0, 0.0, 0, *mj, 0, u[None], fdata, idata)
        mujoco.mj_forward(model, data)
        want = seed_equation(x, xd, u, kappa, v1, v2)
        np.testing.assert_allclose(data.qacc, want, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(drift(x, xd, params) + u, want, rtol=1e-12, atol=1e-9)
    mujoco.mj_fullM(model, data, M)
    assert np.array_equal(M, np.eye(2))  # unit inertia, no armature


def test_the_loop_integrates_the_closed_loop_of_sec_5_6() -> None:
    """The four agents under (5-2)-(5-4) with accurate broadcasts, stepped by mjsync (0.2 ms
    physics, 1 ms zero-order-hold control), against the same closed loop written here and
    integrated by RK4 at 0.2 ms: the same trajectories to the integrators' difference."""
    from mjsync.runner import Runner
    from mjsync.scenario import load

    loaded = load(Path(__file__).parent / "data" / "unit_coriolis_pd.yaml")
    res = Runner(loaded).run()[0]
    g, k, lam = loaded.graph, 60.0, 20.0
    N = g.n
    A = np.zeros((N, N))
    for i, name in enumerate(g.followers):
        nb = g.neighbours(name)
        for j_name, a in nb.items():
            A[i, g.index(j_name)] = a / len(nb)
    b = np.zeros(N)
    b[g.pin_receivers] = g.b
    kappa, v1, v2 = (np.array([getattr(loaded.params[n], a) for n in g.followers])
                     for a in ("kappa", "v1", "v2"))  # fmt: skip

    def leader(t: float) -> tuple[np.ndarray, np.ndarray]:
        return np.array([np.sin(t), 0.5 * np.cos(t)]), np.array([np.cos(t), -0.5 * np.sin(t)])

    def control(t: float, x: np.ndarray, xd: np.ndarray) -> np.ndarray:
        xl, xld = leader(t)
        e = A @ x - A.sum(1)[:, None] * x + b[:, None] * (xl - x)
        ed = A @ xd - A.sum(1)[:, None] * xd + b[:, None] * (xld - xd)
        return k * (ed + lam * e)

    def rhs(x: np.ndarray, xd: np.ndarray, u: np.ndarray) -> np.ndarray:
        s = kappa * np.sin(x[:, 1])
        f1 = s * (2 * xd[:, 0] * xd[:, 1] + xd[:, 1] ** 2) - v1 * xd[:, 0]
        return np.stack([f1, -s * xd[:, 0] ** 2 - v2 * xd[:, 1]], axis=1) + u

    h, x, xd = 2e-4, np.zeros((N, 2)), np.zeros((N, 2))
    steps = len(res.t) * 5
    out = np.zeros((len(res.t), N, 2))
    for n in range(steps):
        if n % 5 == 0:
            out[n // 5] = x
            u = control(n * h, x, xd)
        k1x, k1v = xd, rhs(x, xd, u)
        k2x, k2v = xd + h / 2 * k1v, rhs(x + h / 2 * k1x, xd + h / 2 * k1v, u)
        k3x, k3v = xd + h / 2 * k2v, rhs(x + h / 2 * k2x, xd + h / 2 * k2v, u)
        k4x, k4v = xd + h * k3v, rhs(x + h * k3x, xd + h * k3v, u)
        x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        xd = xd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    err = np.abs(res.q - out).max()
    assert err < 2e-3


def test_agents_act_on_their_own_estimates(tmp_path) -> None:
    """Sec. 5.6's offsets before the fault: each agent believes it is at x_i + Delta x_i, drives
    that belief to the leader, and so ends near x_L - Delta x_i; the true states are
    recorded. An agent without an error (the key "*" for the others) tracks the leader."""
    import yaml

    from mjsync.runner import Runner
    from mjsync.scenario import load

    raw = yaml.safe_load((Path(__file__).parent / "data" / "unit_coriolis_pd.yaml").read_text())
    raw["localization"] = {
        "f1": {"error": [1, 1]},
        "f2": {"error": [-1, -1]},
        "f3": {"error": [0.5, "sin(t)"]},
        "*": {"error": [0, 0]},
    }
    p = tmp_path / "loc.yaml"
    p.write_text(yaml.safe_dump(raw))
    loaded = load(p)
    assert set(loaded.localization) == {"f1", "f2", "f3", "f4"}
    res = Runner(loaded).run()[0]
    t = res.t[-1]
    delta = np.array([[1, 1], [-1, -1], [0.5, np.sin(t)], [0, 0]])
    xl = np.array([np.sin(t), 0.5 * np.cos(t)])
    np.testing.assert_allclose(res.q[-1], xl - delta, atol=0.06)
    assert np.abs(res.q[-1] - xl).max() > 0.9  # the offsets are real: the true states are off
