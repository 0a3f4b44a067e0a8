"""Each control law against its equations written in vector form.

The controllers evaluate their laws in plain float arithmetic for speed (`controllers.base`). Here
the equations of each module's docstring are written once more, directly as numpy vectors, and
fed the same random inboxes (neighbours, a pinned leader, round-1 fields) for several control
steps: RISE and sliding mode must agree bit for bit (same operations, same order), the NN law to
rounding (its inner products are exactly rounded sums, numpy's are not).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from mjsync.controllers import CONTROLLERS
from mjsync.controllers.base import make_inbox
from mjsync.rng import stream

STEPS = 6
DT = 1e-3
A = {"j1": 1.0, "j2": 0.5}  # two neighbours
B = {"L": 4.0}  # one pinned leader


def inboxes(m: int, seed: int, extra: str | None = None):
    """Random inbox pairs (round 0, round 1) for STEPS steps; round 1 adds neighbours' `extra`."""
    rng = np.random.default_rng(seed)
    for k in range(STEPS):
        q, qd = rng.uniform(-1, 1, m), rng.uniform(-1, 1, m)
        nb = {j: {"q": rng.uniform(-1, 1, m), "qd": rng.uniform(-1, 1, m)} for j in A}
        ld = {"L": {f: rng.uniform(-1, 1, m) for f in ("q", "qd", "qdd")}}
        ib0 = make_inbox(k * DT, DT, q, qd, nb, A, ld, B)
        nb1 = {j: {**f, extra: rng.uniform(-2, 2, m)} for j, f in nb.items()} if extra else nb
        yield ib0, make_inbox(k * DT, DT, q, qd, nb1, A, ld, B)


def consensus(ib, field: str) -> np.ndarray:
    e = np.zeros_like(ib.q)
    for j, a in ib.a.items():
        e += a * (ib.neighbours[j][field] - (ib.q if field == "q" else ib.qd))
    for leader, b in ib.b.items():
        e += b * (ib.leaders[leader][field] - (ib.q if field == "q" else ib.qd))
    return e


def rise_reference(gains: dict, m: int) -> Callable:
    """(2-5), (2-6), (2-13), (2-14) as vectors."""
    k, a1, a2, chi = gains["k"], gains["alpha1"], gains["alpha2"], gains["chi"]
    nu, e2_0 = np.zeros(m), None

    def step(ib0, ib1) -> tuple[np.ndarray, np.ndarray]:
        nonlocal nu, e2_0
        e2 = consensus(ib0, "qd") + a1 * consensus(ib0, "q")
        own = chi * np.sign(e2)
        if e2_0 is None:
            e2_0 = e2
        nb = np.zeros(m)
        for j, a in ib1.a.items():
            nb += a * (own - ib1.neighbours[j]["chi_sgn_e2"])
        u = (k + 1) * (e2 - e2_0) + nu
        nu = nu + ib1.dt * ((k + 1) * a2 * e2 + sum(ib1.b.values()) * own + nb)
        return own, u

    return step


def smc_reference(gains: dict, m: int) -> Callable:
    """The sliding-mode reconstruction of shared/facts/baselines.md as vectors."""
    alpha, beta, K, beta_s = gains["alpha"], gains["beta"], gains["K"], gains["beta_s"]
    v = np.zeros(m)

    def step(ib0, ib1) -> tuple[np.ndarray, np.ndarray]:
        nonlocal v
        own = v.copy()
        mismatch = np.zeros(m)
        for j, a in ib1.a.items():
            mismatch += a * (v - ib1.neighbours[j]["v"])
        for leader, b in ib1.b.items():
            mismatch = mismatch + b * (v - ib1.leaders[leader]["qd"])
        s = ib1.qd - (v + alpha * consensus(ib1, "q"))
        u = -K * s - beta_s * np.sign(s)
        v = v - ib1.dt * beta * np.sign(mismatch)
        return own, u

    return step


def nn_reference(gains: dict, m: int, V: np.ndarray) -> Callable:
    """The NN-adaptive reconstruction of shared/facts/baselines.md as vectors."""
    W = np.zeros((V.shape[1], m))
    sigmoid = gains.get("activation") == "sigmoid"
    k_z, W_B = gains.get("k_z", 0.0), gains.get("W_B", 0.0)

    def step(ib0, ib1) -> tuple[None, np.ndarray]:
        nonlocal W
        e, ed = consensus(ib1, "q"), consensus(ib1, "qd")
        r = ed + gains["lam"] * e
        z = np.concatenate(([1.0], ib1.q, ib1.qd, e, ed)) @ V
        ph = 1.0 / (1.0 + np.exp(-z)) if sigmoid else np.tanh(z)
        u = gains["c"] * r + W.T @ ph + k_z * (np.linalg.norm(W) + W_B) * r
        weight = sum(ib1.a.values()) + sum(ib1.b.values())
        W = W + ib1.dt * (gains["F"] * np.outer(ph, r) * weight - gains["kappa"] * gains["F"] * W)
        return None, u

    return step


CASES = {
    "rise": ({"k": 50.0, "alpha1": 6.0, "alpha2": 10.0, "chi": 200.0}, "chi_sgn_e2"),
    "sliding_mode": ({"alpha": 10.0, "beta": 12.0, "K": 100.0, "beta_s": 40.0}, "v"),
    "nn_adaptive": ({"lam": 15.0, "c": 50.0, "F": 50.0, "kappa": 0.01, "hidden": 8}, None),
    # the NN law's options: sigmoid units and the robust term
    "nn_adaptive/sigmoid+robust": (
        {"lam": 8.0, "c": 30.0, "F": 20.0, "kappa": 0.05, "hidden": 6, "activation": "sigmoid",
         "k_z": 0.5, "W_B": 2.0},
        None,
    ),
}  # fmt: skip


def test_every_law_has_a_reference() -> None:
    assert {c.split("/")[0] for c in CASES} == set(CONTROLLERS)


@pytest.mark.parametrize("m", [2, 3])
@pytest.mark.parametrize("law", sorted(CASES))
def test_law_matches_its_vector_equations(law: str, m: int) -> None:
    gains, extra = CASES[law]
    law = law.split("/")[0]
    cls = CONTROLLERS[law]
    ctrl = cls("i", cls.GainsModel.model_validate(gains), m, stream(7, "controller", "i"))
    if law == "rise":
        ref = rise_reference(gains, m)
    elif law == "sliding_mode":
        ref = smc_reference(gains, m)
    else:
        ref = nn_reference(gains, m, ctrl.V)  # V is the controller's own seeded draw
    for ib0, ib1 in inboxes(m, seed=m, extra=extra):
        published = ctrl.publish(ib0)
        want_pub, want_u = ref(ib0, ib1)
        if extra is not None:
            assert np.array_equal(np.asarray(published[extra]), want_pub)
        u = ctrl.control(ib1)
        assert u.shape == (m,)
        if law == "nn_adaptive":
            np.testing.assert_allclose(u, want_u, rtol=1e-12, atol=1e-12)
        else:
            assert np.array_equal(u, want_u), (u, want_u)


def test_nn_weights_adapt_and_stay_read_only_v() -> None:
    """W moves away from 0 under a nonzero error; the random first layer V is fixed."""
    gains, _ = CASES["nn_adaptive"]
    cls = CONTROLLERS["nn_adaptive"]
    ctrl = cls("i", cls.GainsModel.model_validate(gains), 2, stream(7, "controller", "i"))
    V0 = ctrl.V.copy()
    for _, ib1 in inboxes(2, seed=5):
        ctrl.control(ib1)
    assert np.abs(ctrl.W).max() > 0
    assert np.array_equal(ctrl.V, V0) and not ctrl.V.flags.writeable


LANE_GAINS = {  # three lanes per law: the swept floats differ, the rest is shared
    "rise": [{"k": 50.0, "alpha1": 6.0, "alpha2": 10.0, "chi": 200.0},
             {"k": 20.0, "alpha1": 1.5, "alpha2": 60.0, "chi": 0.0},
             {"k": 51.5, "alpha1": 4.0, "alpha2": 14.3, "chi": 392.0}],
    "sliding_mode": [{"alpha": 10.0, "beta": 12.0, "K": 100.0, "beta_s": 40.0},
                     {"alpha": 170.0, "beta": 9.7, "K": 0.3, "beta_s": 80.0},
                     {"alpha": 1.0, "beta": 30.0, "K": 5.0, "beta_s": 0.0}],
    "nn_adaptive": [{"lam": 15.0, "c": 50.0, "F": 50.0, "kappa": 0.01, "hidden": 8},
                    {"lam": 90.0, "c": 37.0, "F": 12.5, "kappa": 0.06, "hidden": 8},
                    {"lam": 2.0, "c": 10.0, "F": 200.0, "kappa": 0.001, "hidden": 8}],
}  # fmt: skip


def _stack(inboxes: list) -> object:
    """One lane inbox from B single ones (same links, same leader)."""
    first = inboxes[0]
    nb = {
        j: {f: np.stack([ib.neighbours[j][f] for ib in inboxes]) for f in first.neighbours[j]}
        for j in first.neighbours
    }
    q = np.stack([ib.q for ib in inboxes])
    qd = np.stack([ib.qd for ib in inboxes])
    return make_inbox(first.t, first.dt, q, qd, nb, first.a, first.leaders, first.b)


@pytest.mark.parametrize("law", sorted(LANE_GAINS))
def test_lanes_are_bit_for_bit_single_runs(law: str) -> None:
    """B lanes with LaneGains give, row by row, exactly what B single controllers give."""
    from mjsync.controllers.base import LaneGains

    cls = CONTROLLERS[law]
    assert cls.lanes
    models = [cls.GainsModel.model_validate(g) for g in LANE_GAINS[law]]
    singles = [cls("i", g, 2, stream(7, "controller", "i")) for g in models]
    lanes = cls("i", LaneGains(models), 2, stream(7, "controller", "i"))
    extra = CASES[law][1]
    streams = [list(inboxes(2, seed=20 + b, extra=extra)) for b in range(len(models))]
    for k in range(STEPS):
        pairs = [s[k] for s in streams]
        # the leader is the same in every lane
        pairs = [
            (
                make_inbox(*_fields(p0, pairs[0][0].leaders)),
                make_inbox(*_fields(p1, pairs[0][1].leaders)),
            )
            for p0, p1 in pairs
        ]
        pub = [c.publish(p0) for c, (p0, _) in zip(singles, pairs, strict=True)]
        pub_lanes = lanes.publish(_stack([p0 for p0, _ in pairs]))
        if extra is not None:
            assert np.array_equal(np.asarray(pub_lanes[extra]), np.stack([p[extra] for p in pub]))
        u = np.stack([c.control(p1) for c, (_, p1) in zip(singles, pairs, strict=True)])
        u_lanes = lanes.control(_stack([p1 for _, p1 in pairs]))
        assert u_lanes.shape == (len(models), 2)
        assert np.array_equal(u_lanes, u), (law, k, u_lanes - u)


def _fields(ib, leaders) -> tuple:
    return (ib.t, ib.dt, ib.q, ib.qd, ib.neighbours, ib.a, leaders, ib.b)


def test_lane_gains_share_what_is_equal_and_refuse_differing_non_floats() -> None:
    from mjsync.controllers.base import LaneGains, discrete_key

    cls = CONTROLLERS["nn_adaptive"]
    a, b = (cls.GainsModel.model_validate(g) for g in LANE_GAINS["nn_adaptive"][:2])
    lg = LaneGains([a, b])
    assert lg.hidden == 8 and lg.activation == "tanh" and lg.kappa.shape == (2, 1)
    assert lg.F[1, 0] == 12.5 and not lg.F.flags.writeable
    assert discrete_key(a) == discrete_key(b)
    c = cls.GainsModel.model_validate({**LANE_GAINS["nn_adaptive"][0], "hidden": 6})
    assert discrete_key(c) != discrete_key(a)
    with pytest.raises(ValueError, match="hidden"):
        LaneGains([a, c])
