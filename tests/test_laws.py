"""Each control law three ways: its numba kernel (what the loop runs), its numpy reference on the
batched arrays (the readable form), and its equations written once more per agent as plain
vectors. Kernel and reference must agree bit for bit (the NN's robust-term norm to rounding: numpy
sums it pairwise); the per-agent equations agree bit for bit for RISE and sliding mode, to
rounding for the NN law (its inner products are library sums there).

The inputs are random: a 5-follower network with two pinned followers, 3 lanes with different
gains per lane and per follower, fresh random states and messages every step.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from types import SimpleNamespace

import numpy as np
import pytest

from mjsync.controllers import CONTROLLERS
from mjsync.controllers.base import Law, Wiring, formation_bias
from mjsync.graph import Graph
from mjsync.rng import stream
from mjsync.sensing import NEVER

STEPS = 6
DT = 1e-3
T0 = 0.1  # the time of the inputs
B = 3
FOLLOWERS = ["f0", "f1", "f2", "f3", "f4"]
EDGES = [("f0", "f1", 1.0), ("f1", "f2", 0.5), ("f2", "f3", 2.0), ("f3", "f4", 1.0),
         ("f0", "f3", 0.7)]  # fmt: skip
PINS = {"f0": {"L": 4.0}, "f2": {"L": 1.5}}
GRAPH = Graph.build(FOLLOWERS, ["L"], EDGES, PINS)

CASES = {
    "rise": {"k": 50.0, "alpha1": 6.0, "alpha2": 10.0, "chi": 200.0},
    "sliding_mode": {"alpha": 10.0, "beta": 12.0, "K": 100.0, "beta_s": 40.0},
    "nn_adaptive": {"lam": 15.0, "c": 50.0, "F": 50.0, "kappa": 0.01, "hidden": 8},
    "containment": {"k": 5.0, "chi": 2.0, "alpha1": 0.5, "alpha2": 0.3},
    "delayed_pd": {"k": 10.0, "lam": 2.0, "kappa1": 0.7},
    # kappa2 spread over the channels by their delay estimates (Sec. 4.6)
    "delayed_pd/per_channel": {"k": 8.0, "lam": 3.0, "kappa1": 0.4, "kappa_rule": "per_channel"},
    # agents' first updates fall on the steps (round robin from 0.098 s, 1 ms apart)
    "reputation": {"k": 6.0, "lam": 2.0, "s": 0.7, "t_bar": 0.01, "eta_zeta": 10.0,
                   "eta_sigma": 0.5, "dwell_time": 0.001, "first_update": 0.098},
    "reputation/unweighted+severing": {"k": 6.0, "lam": 2.0, "s": 1.0, "t_bar": 0.01,
                                       "eta_zeta": 5.0, "eta_sigma": 2.0,
                                       "reputation": "unweighted", "dwell_time": 0.001,
                                       "first_update": 0.098, "sever_below": 0.3,
                                       "rounds": 2},
    # the NN law's options: sigmoid units, the robust term, fewer hidden units in one lane
    "nn_adaptive/sigmoid+robust": {"lam": 8.0, "c": 30.0, "F": 20.0, "kappa": 0.05,
                                   "hidden": 6, "activation": "sigmoid", "k_z": 0.5,
                                   "W_B": 2.0},
}  # fmt: skip


def lane_gains(law: str, case: dict) -> list[list]:
    """gains[b][i]: every float scaled per lane and follower; NN lane 1 with fewer units."""
    model = CONTROLLERS[law].GainsModel
    out = []
    for b in range(B):
        lane = []
        for i in range(len(FOLLOWERS)):
            g = {k: v * (1 + 0.1 * b + 0.03 * i) if isinstance(v, float) else v
                 for k, v in case.items()}  # fmt: skip
            if "hidden" in g and b == 1:
                g["hidden"] = max(1, g["hidden"] - 3)
            lane.append(model.model_validate(g))
        out.append(lane)
    return out


class Case:
    """The LAW arrays of one law on GRAPH, advanced with random inputs."""

    def __init__(self, law_name: str, m: int, seed: int, gains: dict | None = None) -> None:
        name = law_name.split("/")[0]
        self.wiring = Wiring(GRAPH.eoff, GRAPH.senders, DT, 2 * DT)
        self.law: Law = CONTROLLERS[name](m, self.wiring)
        self.m = m
        self.t = T0  # the time of the inputs
        self.gains = lane_gains(name, {**CASES[law_name], **(gains or {})})
        self.G = self.law.gain_array(self.gains)
        self.env = self.law.env()
        rngs = [stream(7, "controller", i) for i in FOLLOWERS]
        self.S0 = self.law.initial_state(self.gains, rngs)
        self.rng = np.random.default_rng(seed)
        self.F = 2 * m + self.law.n_published
        E, P = len(GRAPH.senders), len(GRAPH.b)
        self.a = np.tile(GRAPH.a, (B, 1))
        self.b = np.tile(GRAPH.b, (B, 1))
        self.eoff, self.poff = GRAPH.eoff.copy(), GRAPH.poff.copy()
        # a self-delaying law's inbox: the messages, then each edge's and each pin's echo,
        # stamped t - tau_hat (one estimate 0: a channel without delay)
        self.rows = 2 * E + P if self.law.self_delay else E
        self.rows += E if self.law.senses else 0  # each edge's last measurement x_j - x_i
        self.inbox_t, self.lead_t = np.zeros((B, self.rows)), np.zeros((B, P))
        if self.law.self_delay:
            tau_hat = self.rng.uniform(0.005, 0.05, (1, E + P))
            tau_hat[0, 1] = 0.0
            self.inbox_t[:, :E] = T0 - 0.02
            self.inbox_t[:, E:] = T0 - tau_hat
        if self.law.senses:
            self.inbox_t[:, E:] = NEVER
        self.E, self.P = E, P

    def step_inputs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Random X (own [q | qd], published part 0), inbox, published part of the inbox, lead."""
        m, r = self.m, self.rng
        X = np.zeros((B, len(FOLLOWERS), self.F))
        X[..., : 2 * m] = r.uniform(-1, 1, (B, len(FOLLOWERS), 2 * m))
        inbox = np.zeros((B, self.rows, self.F))
        inbox[..., : 2 * m] = r.uniform(-1, 1, (B, self.rows, 2 * m))
        pub_in = r.uniform(-2, 2, (B, self.rows, self.F - 2 * m))
        lead = np.repeat(r.uniform(-1, 1, (1, self.P, 3 * m)), B, axis=0)
        if self.law.senses:  # at the sensors' ticks (the wiring's period) some edges sensed
            E = self.E
            tick = round(self.t / DT) % 2 == 0
            sensed = (r.uniform(size=(B, E)) < 0.5) & tick
            self.inbox_t[:, E:] = np.where(sensed, self.t, self.inbox_t[:, E:])
            inbox[:, E:, m:] = 0.0
        return X, inbox, pub_in, lead

    def args(self, X, inbox, lead, S, a=None):  # the LAW arrays, env and out excluded
        return (self.t, DT, X, inbox, self.inbox_t, self.a if a is None else a, self.eoff, lead,
                self.lead_t, self.b, self.poff, self.G, S)  # fmt: skip


def run_both(law_name: str, m: int, seed: int, steps: int = STEPS, gains: dict | None = None):
    """Yield, per step, (inputs, kernel published/u/S, reference published/u/S); `gains`
    overrides the case's."""
    c = Case(law_name, m, seed, gains)
    law, m = c.law, c.m
    S_k, S_r = c.S0.copy(), c.S0.copy()
    a_k, a_r = c.a.copy(), c.a.copy()  # a law may write its edge weights
    for step in range(steps):
        c.t = T0 + step * DT
        X, inbox, pub_in, lead = c.step_inputs()
        Xk = X.copy()
        pub_k_fn, ctl_k_fn = law.publish_kernel, law.control_kernel
        if pub_k_fn is not None:
            pub_k_fn(*c.args(Xk, inbox, lead, S_k, a_k), c.env, Xk)
        pub_r, S_r = law.reference_publish(*c.args(X, inbox, lead, S_r, a_r))
        Xr = X.copy()
        Xr[..., 2 * m :] = pub_r
        inbox1 = inbox.copy()
        inbox1[..., 2 * m :] = pub_in
        u_k = np.zeros((B, len(FOLLOWERS), m))
        ctl_k_fn(*c.args(Xk, inbox1, lead, S_k, a_k), c.env, u_k)
        u_r, S_r = law.reference_control(*c.args(Xr, inbox1, lead, S_r, a_r))
        assert np.array_equal(a_k, a_r)
        c.a_law = a_k
        yield c, (X, inbox1, lead), (Xk[..., 2 * m :], u_k, S_k.copy()), (pub_r, u_r, S_r)


def test_every_law_has_a_case() -> None:
    assert {c.split("/")[0] for c in CASES} == set(CONTROLLERS)


@pytest.mark.parametrize("m", [2, 3])
@pytest.mark.parametrize("law", sorted(CASES))
def test_kernel_equals_numpy_reference(law: str, m: int) -> None:
    robust = "robust" in law
    peak = 0.0
    for _, _, (pub_k, u_k, S_k), (pub_r, u_r, S_r) in run_both(law, m, seed=m):
        assert u_k.shape == (B, len(FOLLOWERS), m)
        assert np.array_equal(pub_k, pub_r)
        if robust:  # the Frobenius norm: a pairwise sum in numpy
            np.testing.assert_allclose(u_k, u_r, rtol=1e-13, atol=0)
            np.testing.assert_allclose(S_k, S_r, rtol=1e-13, atol=1e-15)
        else:
            assert np.array_equal(u_k, u_r), np.abs(u_k - u_r).max()
            assert np.array_equal(S_k, S_r)
        peak = max(peak, float(np.abs(u_k).max()))
    assert peak > 0


# ------------------------------------------------------------------ the equations per agent
def agent_view(c: Case, X, inbox, lead, b: int, i: int) -> SimpleNamespace:
    """Follower i of lane b: own q, q', published-in fields, and {neighbour: fields}."""
    m, E = c.m, c.E
    nb, a = {}, {}
    echo = c.law.self_delay  # the own state at each channel's estimate, and the estimate

    def own_at(row: int) -> dict:
        if not echo:
            return {}
        return {"echo_q": inbox[b, row, :m], "echo_qd": inbox[b, row, m : 2 * m],
                "tau_hat": c.t - c.inbox_t[b, row]}  # fmt: skip

    def sensed(e: int) -> dict:  # a sensing law's last measurement of x_j - x_i, and when
        if not c.law.senses:
            return {}
        return {"sensed": inbox[b, E + e, :m], "sensed_t": c.inbox_t[b, E + e]}

    for e in range(c.eoff[i], c.eoff[i + 1]):
        j = FOLLOWERS[GRAPH.senders[e]]
        nb[j] = {"q": inbox[b, e, :m], "qd": inbox[b, e, m : 2 * m], "pub": inbox[b, e, 2 * m :],
                 **own_at(E + e), **sensed(e)}  # fmt: skip
        a[j] = c.a[b, e]
    ld, bl = {}, {}
    for p in range(c.poff[i], c.poff[i + 1]):
        ld["L"] = {"q": lead[b, p, :m], "qd": lead[b, p, m : 2 * m], **own_at(2 * E + p)}
        bl["L"] = c.b[b, p]
    return SimpleNamespace(q=X[b, i, :m], qd=X[b, i, m : 2 * m], neighbours=nb, a=a,
                           leaders=ld, b=bl, dt=DT, t=c.t)  # fmt: skip


def consensus(ib, field: str) -> np.ndarray:
    own = ib.q if field == "q" else ib.qd
    e = np.zeros_like(own)
    for j, a in ib.a.items():
        e += a * (ib.neighbours[j][field] - own)
    for leader, b in ib.b.items():
        e += b * (ib.leaders[leader][field] - own)
    return e


def rise_equations(g, m: int) -> Callable:
    """(2-5), (2-6), (2-13), (2-14) as vectors."""
    nu, e2_0 = np.zeros(m), None

    def step(ib) -> tuple[np.ndarray, np.ndarray]:
        nonlocal nu, e2_0
        e2 = consensus(ib, "qd") + g.alpha1 * consensus(ib, "q")
        own = g.chi * np.sign(e2)
        if e2_0 is None:
            e2_0 = e2
        nb = np.zeros(m)
        for j, a in ib.a.items():
            nb += a * (own - ib.neighbours[j]["pub"])
        u = (g.k + 1) * (e2 - e2_0) + nu
        nu = nu + ib.dt * ((g.k + 1) * g.alpha2 * e2 + sum(ib.b.values()) * own + nb)
        return own, u

    return step


def containment_equations(g, m: int) -> Callable:
    """(3-3), (3-5), (3-8), (3-9) as vectors (k_s, chi one number each here)."""
    nu = np.zeros(m)

    def step(ib) -> tuple[np.ndarray, np.ndarray]:
        nonlocal nu
        e1, e1d = -consensus(ib, "q"), -consensus(ib, "qd")
        e2 = e1d + g.alpha1 * e1
        p = (g.k + 1) * e2
        own = np.concatenate([p, g.alpha2 * p, g.chi * np.sign(e2)])
        b_ii = sum(ib.b.values())
        sp, sa, sx = np.zeros(m), np.zeros(m), np.zeros(m)
        for j, a in ib.a.items():
            pub = ib.neighbours[j]["pub"]
            sp += a * (pub[:m] - own[:m])
            sa += a * (pub[m : 2 * m] - own[m : 2 * m])
            sx += a * (pub[2 * m :] - own[2 * m :])
        u = sp - b_ii * p + nu
        nu = nu + ib.dt * (sa + sx - b_ii * own[m : 2 * m] - b_ii * own[2 * m :])
        return own, u

    return step


def smc_equations(g, m: int) -> Callable:
    """The sliding-mode reconstruction (docs/baselines.md) as vectors."""
    v = np.zeros(m)

    def step(ib) -> tuple[np.ndarray, np.ndarray]:
        nonlocal v
        own = v.copy()
        mismatch = np.zeros(m)
        for j, a in ib.a.items():
            mismatch += a * (v - ib.neighbours[j]["pub"])
        for leader, b in ib.b.items():
            mismatch = mismatch + b * (v - ib.leaders[leader]["qd"])
        s = ib.qd - (v + g.alpha * consensus(ib, "q"))
        u = -g.K * s - g.beta_s * np.sign(s)
        v = v - ib.dt * g.beta * np.sign(mismatch)
        return own, u

    return step


def nn_equations(g, m: int, V: np.ndarray) -> Callable:
    """The NN-adaptive reconstruction (docs/baselines.md) as vectors."""
    W = np.zeros((V.shape[1], m))

    def step(ib) -> tuple[None, np.ndarray]:
        nonlocal W
        e, ed = consensus(ib, "q"), consensus(ib, "qd")
        r = ed + g.lam * e
        z = np.concatenate(([1.0], ib.q, ib.qd, e, ed)) @ V
        ph = 1.0 / (1.0 + np.exp(-z)) if g.activation == "sigmoid" else np.tanh(z)
        u = g.c * r + W.T @ ph + g.k_z * (np.linalg.norm(W) + g.W_B) * r
        weight = sum(ib.a.values()) + sum(ib.b.values())
        W = W + ib.dt * (g.F * np.outer(ph, r) * weight - g.kappa * g.F * W)
        return None, u

    return step


def delayed_pd_equations(g, m: int) -> Callable:
    """(4-2), (4-3), (4-4) as vectors; kappa per channel by the Sec. 4.6 rule when asked."""
    k1, k2 = g.kappas()

    def step(ib) -> tuple[None, np.ndarray]:
        channels = [*ib.neighbours.values(), *ib.leaders.values()]
        tau_min = min(ch["tau_hat"] for ch in channels)

        def kappas(ch: dict) -> tuple[float, float]:
            if g.kappa_rule == "uniform" or ch["tau_hat"] <= 0:
                return k1, k2
            return 1.0 - k2 * (tau_min / ch["tau_hat"]), k2 * (tau_min / ch["tau_hat"])

        def feedback(f: str) -> np.ndarray:
            own = ib.q if f == "q" else ib.qd
            s1, s2, p1, p2 = (np.zeros(m) for _ in range(4))
            for j, a in ib.a.items():
                ch = ib.neighbours[j]
                c1, c2 = kappas(ch)
                s1 += a * c1 * (ch[f] - own)
                s2 += a * c2 * (ch[f] - ch["echo_" + f])
            for leader, b in ib.b.items():
                ch = ib.leaders[leader]
                c1, c2 = kappas(ch)
                p1 += b * c1 * (ch[f] - own)
                p2 += b * c2 * (ch[f] - ch["echo_" + f])
            w = 1.0 / len(ib.a) if ib.a else 0.0
            return w * s1 + p1 + w * s2 + p2

        e_tau = feedback("q")
        return None, g.k * (feedback("qd") + g.lam * e_tau)

    return step


def reputation_equations(g, m: int, p: int, n: int) -> Callable:
    """(5-2)-(5-7) and (5-21) as vectors and dicts for follower p of n: every measurement kept
    in a list, the trust a mean over the window, the updates on p's round-robin turns."""
    zeta: dict[str, float] = {}
    sigma: dict[str, float] = {}
    seen: dict[str, list[tuple[float, float]]] = {}
    last: dict[str, float] = {}
    a: dict[str, float] = {}
    done = 0

    def step(ib) -> tuple[np.ndarray, np.ndarray]:
        nonlocal done
        for j in ib.neighbours:
            zeta.setdefault(j, 1.0), sigma.setdefault(j, 1.0), seen.setdefault(j, [])
            last.setdefault(j, NEVER)
        own = np.zeros(2 * n)  # round 1: zeta_p,. and whom p hears
        for j in ib.neighbours:
            own[FOLLOWERS.index(j)], own[n + FOLLOWERS.index(j)] = zeta[j], 1.0
        for j, nb in ib.neighbours.items():  # (5-5)
            if nb["sensed_t"] > last[j]:
                x_hat = nb["q"] - ib.q
                gap = np.linalg.norm(nb["sensed"] - x_hat)
                seen[j].append((nb["sensed_t"], math.exp(-g.s * gap)))
                last[j] = nb["sensed_t"]
            window = [v for tl, v in seen[j] if tl >= ib.t - g.t_bar]
            sigma[j] = sum(window) / len(window) if window else 1.0
        turn = g.first_update + p * g.dwell_time + (done - 1) * n * g.dwell_time
        left = g.rounds is None or done <= g.rounds
        if done == 0 or (left and ib.t >= turn - 0.5 * ib.dt):  # (5-7), Remark 5.1's severing
            cut = g.sever_below if done > 0 else 0.0  # a_ij(0) = 1/|N_i|
            kept = {j: z for j, z in zeta.items() if not sigma[j] < cut}
            total = sum(kept.values())
            for j in zeta:
                a[j] = kept[j] / total if j in kept and not total <= 0 else 0.0
            done += 1
        e, ed = np.zeros(m), np.zeros(m)  # (5-2), (5-3)
        for j, w in a.items():
            e += w * (ib.neighbours[j]["q"] - ib.q)
            ed += w * (ib.neighbours[j]["qd"] - ib.qd)
        for leader, bl in ib.b.items():
            e += bl * (ib.leaders[leader]["q"] - ib.q)
            ed += bl * (ib.leaders[leader]["qd"] - ib.qd)
        dz = {}
        for j in zeta:  # (5-6) or (5-21)
            rec = 0.0
            for k_, nb in ib.neighbours.items():
                if k_ != j and nb["pub"][n + FOLLOWERS.index(j)] > 0.5:
                    w = zeta[k_] if g.reputation == "weighted" else 1.0
                    rec += g.eta_zeta * w * (nb["pub"][FOLLOWERS.index(j)] - zeta[j])
            dz[j] = rec + g.eta_sigma * (sigma[j] - zeta[j])
        for j in zeta:
            zeta[j] += ib.dt * dz[j]
        return own, g.k * (ed + g.lam * e)  # (5-4)

    return step


@pytest.mark.parametrize("m", [2, 3])
@pytest.mark.parametrize("law", sorted(CASES))
def test_law_matches_its_equations_per_agent(law: str, m: int) -> None:
    name = law.split("/")[0]
    refs: dict[tuple[int, int], Callable] = {}
    for c, (X, inbox1, lead), (pub_k, u_k, _), _ in run_both(law, m, seed=10 + m):
        for b in range(B):
            for i in range(len(FOLLOWERS)):
                g = c.gains[b][i]
                if (b, i) not in refs:
                    if name == "rise":
                        refs[b, i] = rise_equations(g, m)
                    elif name == "containment":
                        refs[b, i] = containment_equations(g, m)
                    elif name == "sliding_mode":
                        refs[b, i] = smc_equations(g, m)
                    elif name == "delayed_pd":
                        refs[b, i] = delayed_pd_equations(g, m)
                    elif name == "reputation":
                        refs[b, i] = reputation_equations(g, m, i, len(FOLLOWERS))
                    else:
                        hmax = c.S0.shape[2] // (m + 1 + 4 * m)
                        V = c.S0[b, i, hmax * m :].reshape(1 + 4 * m, hmax)[:, : g.hidden]
                        refs[b, i] = nn_equations(g, m, V)
                own, u = refs[b, i](agent_view(c, X, inbox1, lead, b, i))
                if own is not None:
                    assert np.array_equal(pub_k[b, i], own)
                if name in ("nn_adaptive", "reputation"):  # library sums (norms, means)
                    np.testing.assert_allclose(u_k[b, i], u, rtol=1e-12, atol=1e-12)
                else:
                    assert np.array_equal(u_k[b, i], u), (b, i, u_k[b, i] - u)


@pytest.mark.parametrize("law", sorted(CASES))
def test_each_lane_is_computed_as_if_alone(law: str) -> None:
    """The kernels on B lanes give, lane by lane, what they give on that lane alone."""
    k = CONTROLLERS[law.split("/")[0]]
    c = Case(law, 2, seed=3)
    S = c.S0.copy()
    alone = [c.S0[b : b + 1].copy() for b in range(B)]
    differ = False
    for _ in range(3):
        X, inbox, pub_in, lead = c.step_inputs()
        U = np.zeros((B, len(FOLLOWERS), 2))
        args = c.args(X, inbox, lead, S)
        if k.publish_kernel is not None:
            k.publish_kernel(*args, c.env, X)
        inbox[..., 4:] = pub_in
        k.control_kernel(*args, c.env, U)
        for b in range(B):
            one = [x[b : b + 1].copy() if isinstance(x, np.ndarray) and x.ndim >= 2 else x
                   for x in c.args(X, inbox, lead, alone[b])]  # fmt: skip
            one[-1] = alone[b]
            u1 = np.zeros((1, len(FOLLOWERS), 2))
            if k.publish_kernel is not None:
                k.publish_kernel(*one, c.env, one[2])
                assert np.array_equal(one[2][0], X[b])
            one[3][..., 4:] = pub_in[b : b + 1]
            k.control_kernel(*one, c.env, u1)
            assert np.array_equal(u1[0], U[b])
        differ |= not np.array_equal(U[0], U[2])
    assert differ  # the lanes did differ


def test_nn_first_layer_is_seeded_and_the_same_in_every_lane() -> None:
    law = CONTROLLERS["nn_adaptive"](2)
    g = CONTROLLERS["nn_adaptive"].GainsModel.model_validate(CASES["nn_adaptive"])
    rngs = [stream(7, "controller", "i")]
    S = law.initial_state([[g], [g]], rngs)
    assert np.array_equal(S[0], S[1]) and np.abs(S[0]).max() > 0
    again = law.initial_state([[g]], [stream(7, "controller", "i")])
    assert np.array_equal(again[0], S[0])
    other = law.initial_state([[g]], [stream(8, "controller", "i")])
    assert not np.array_equal(other[0], S[0])


# ------------------------------------------------------------------ formation (2-38)
@pytest.mark.parametrize("m", [2, 3])
def test_rise_formation_is_2_38_per_agent(m: int) -> None:
    """With offsets q_diL and a diagonal k, RISE's e2 and u are the seed's (2-38), (2-6),
    (2-13), (2-14) written per agent with the neighbours' offsets."""
    rng = np.random.default_rng(38 + m)
    law = CONTROLLERS["rise"](m)
    model = CONTROLLERS["rise"].GainsModel
    gains = [[model(k=list(rng.uniform(20, 60, m)), alpha1=3.0, alpha2=5.0, chi=50.0)
              for _ in FOLLOWERS] for _ in range(B)]  # fmt: skip
    d = rng.uniform(-3, 3, (len(FOLLOWERS), m))
    bias = formation_bias(d, GRAPH.a, GRAPH.senders, GRAPH.eoff, GRAPH.b, GRAPH.poff)
    c = Case("rise", m, seed=m)
    c.gains, c.G = gains, law.gain_array(gains, bias)
    S = law.initial_state(gains, [])
    nu = np.zeros((B, len(FOLLOWERS), m))
    e2_0 = None
    for _ in range(STEPS):
        X, inbox, pub_in, lead = c.step_inputs()
        law.publish_kernel(*c.args(X, inbox, lead, S), c.env, X)
        e2_k = S[..., 2 * m : 3 * m].copy()
        inbox[..., 2 * m :] = pub_in
        u = np.zeros((B, len(FOLLOWERS), m))
        law.control_kernel(*c.args(X, inbox, lead, S), c.env, u)
        e2 = np.zeros((B, len(FOLLOWERS), m))
        for b in range(B):
            for i in range(len(FOLLOWERS)):
                ib = agent_view(c, X, inbox, lead, b, i)
                eF1 = np.zeros(m)
                eF1d = np.zeros(m)
                for j, a in ib.a.items():
                    dj = d[FOLLOWERS.index(j)]
                    eF1 += a * ((ib.neighbours[j]["q"] - dj) - (ib.q - d[i]))
                    eF1d += a * (ib.neighbours[j]["qd"] - ib.qd)
                for leader, bl in ib.b.items():
                    eF1 += bl * (ib.leaders[leader]["q"] - (ib.q - d[i]))
                    eF1d += bl * (ib.leaders[leader]["qd"] - ib.qd)
                e2[b, i] = eF1d + 3.0 * eF1
        np.testing.assert_allclose(e2_k, e2, rtol=1e-12, atol=1e-12)
        e2_0 = e2 if e2_0 is None else e2_0
        k = np.array([[g.k for g in lane] for lane in gains])
        np.testing.assert_allclose(u, (k + 1) * (e2 - e2_0) + nu, rtol=1e-12, atol=1e-12)
        nu = S[..., :m].copy()
    assert np.abs(bias).max() > 0


def test_zero_offsets_are_synchronization_bit_for_bit() -> None:
    """RISE with the formation bias of zero offsets runs the synchronization equations
    (2-5), (2-6), (2-13), (2-14) per agent (rise_equations, no offsets), bit for bit."""
    m = 3
    law = CONTROLLERS["rise"](m)
    c = Case("rise", m, seed=99)
    z = np.zeros((len(FOLLOWERS), m))
    bias = formation_bias(z, GRAPH.a, GRAPH.senders, GRAPH.eoff, GRAPH.b, GRAPH.poff)
    assert np.array_equal(bias, z)
    c.G = law.gain_array(c.gains, bias)
    S = c.S0.copy()
    refs = {(b, i): rise_equations(c.gains[b][i], m) for b in range(B)
            for i in range(len(FOLLOWERS))}  # fmt: skip
    for _ in range(STEPS):
        X, inbox, pub_in, lead = c.step_inputs()
        law.publish_kernel(*c.args(X, inbox, lead, S), c.env, X)
        inbox[..., 2 * m :] = pub_in
        u = np.zeros((B, len(FOLLOWERS), m))
        law.control_kernel(*c.args(X, inbox, lead, S), c.env, u)
        for (b, i), ref in refs.items():
            own, u_ref = ref(agent_view(c, X, inbox, lead, b, i))
            assert np.array_equal(X[b, i, 2 * m :], own)
            assert np.array_equal(u[b, i], u_ref)
