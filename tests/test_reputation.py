"""The trust and reputation law (mjsync.controllers.reputation) over time: its trust window
(expiry, a full ring), its round-robin weight updates, Remark 5.1's severing and the graph
checks at each update, and the Chapter 5 claims on the seed's 180 s runs."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import yaml

from mjsync.job import run
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.test_laws import FOLLOWERS, agent_view, reputation_equations, run_both

CH5 = scenarios_dir() / "ch5_reputation.yaml"


@pytest.mark.parametrize("law", ["reputation", "reputation/unweighted+severing"])
def test_kernel_reference_and_equations_agree_over_many_windows(law: str) -> None:
    """300 steps with t_bar = 10 ms and a tick every 2 ms: measurements leave the window and
    the ring (6 slots) wraps; kernel = reference bit for bit, = the per-agent equations (which
    keep every measurement) to rounding; the weights are updated on the agents' turns."""
    refs: dict = {}
    updates = 0
    prev = None
    for c, (X, inbox, lead), (pub_k, u_k, S_k), (pub_r, u_r, S_r) in run_both(
        law,
        2,
        seed=8,
        steps=300,
        gains={"first_update": 0.11, "dwell_time": 0.004, "rounds": None},
    ):
        assert np.array_equal(u_k, u_r) and np.array_equal(S_k, S_r)
        assert np.array_equal(pub_k, pub_r)
        for b in range(len(c.gains)):
            for i in range(len(FOLLOWERS)):
                if (b, i) not in refs:
                    refs[b, i] = reputation_equations(c.gains[b][i], 2, i, len(FOLLOWERS))
                own, u = refs[b, i](agent_view(c, X, inbox, lead, b, i))
                np.testing.assert_allclose(pub_k[b, i], own, rtol=1e-12, atol=1e-14)
                np.testing.assert_allclose(u_k[b, i], u, rtol=1e-10, atol=1e-10)
        if prev is not None and not np.array_equal(prev, c.a_law):
            updates += 1
        prev = c.a_law.copy()
    assert updates >= 10
    if "severing" in law:
        assert (prev == 0).any()


def _variant(tmp_path, name: str, **over) -> object:
    raw = yaml.safe_load(CH5.read_text())
    raw["metrics"], raw["checks"] = {}, [{"metric": "J", "max": 1e9}]
    for key, value in over.items():
        node = raw
        *path, last = key.split(".")
        for k in path:
            node = node[k]
        node[last] = value
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return load(p)


@pytest.mark.parametrize("rounds", [None, 1, 2])
def test_weights_change_on_each_agents_turn_only(tmp_path, rounds: int | None) -> None:
    """a_ij(0) = 1/|N_i|; agent p's weights change at first_update + (p + l F) tau_d for the
    rounds l asked for and are constant in between (the network switches at most every
    tau_d)."""
    loaded = _variant(tmp_path, "turns", **{
        "time.duration": 4.0, "controller.gains.first_update": 1.0,
        "controller.gains.dwell_time": 0.25, "controller.gains.rounds": rounds,
        "record": {"every": 1}, "localization.f4.error": ["-0.5 + 3*step(t - 0.5)", "-0.5"],
    })  # fmt: skip
    res = Runner(loaded).run()[0]
    a, t = res.edge_trace["a"], res.edge_trace_t
    g = loaded.graph
    n_in = np.diff(g.eoff)[g.receivers]
    np.testing.assert_array_equal(a[0], 1.0 / n_in)
    for p in range(g.n):
        cols = np.flatnonzero(g.receivers == p)
        rows = np.flatnonzero(np.any(a[1:, cols] != a[:-1, cols], axis=1)) + 1
        turns = 1.0 + 0.25 * p + 0.25 * g.n * np.arange(rounds or 4)
        turns = turns[turns < 4.0]
        np.testing.assert_allclose(t[rows], turns, atol=1.5e-3)
        np.testing.assert_allclose(a[rows[-1], cols].sum(), 1.0, rtol=1e-12)
    assert not res.graph_checks


def test_no_severing_at_t_0(tmp_path) -> None:
    """(5-7) at t = 0 gives a_ij(0) = 1/|N_i| even where a first measurement is below sigma_T
    (severing acts at the update times only)."""
    loaded = _variant(tmp_path, "t0", **{
        "time.duration": 0.5, "controller.gains.sever_below": 0.3,
        "controller.gains.first_update": 2.4, "record": {"every": 1},
    })  # fmt: skip
    res = Runner(loaded).run()[0]
    g = loaded.graph
    assert (res.edge_trace["sigma"][0] < 0.3).any()  # a trust below sigma_T at t = 0
    np.testing.assert_array_equal(res.edge_trace["a"], np.broadcast_to(
        1.0 / np.diff(g.eoff)[g.receivers], res.edge_trace["a"].shape))  # fmt: skip
    assert not res.graph_checks


def test_severing_cuts_the_faulty_agent_and_the_run_reports_assumption_5_1(tmp_path) -> None:
    loaded = _variant(tmp_path, "sever", **{
        "time.duration": 24.0, "controller.gains.first_update": 16.0,
        "controller.gains.sever_below": 0.01,
        "localization.f4.error": ["-0.5 + step(t - 5)*(90.5 + 30*sin(7*t))",
                                  "-0.5 + step(t - 5)*(90.5 + 30*sin(7*t))"],
    })  # fmt: skip
    res = Runner(loaded).run()[0]
    g = loaded.graph
    a = res.edge_trace["a"][-1]
    # f4's own estimate is off: it distrusts everyone it hears as well, and is cut off both ways
    f4 = (g.senders == g.index("f4")) | (g.receivers == g.index("f4"))
    assert np.all(a[f4] == 0.0) and np.all(a[~f4] > 0)
    assert res.graph_checks, "severing f4 leaves it heard by no one"
    assert "not strongly connected" in res.graph_checks[0]
    assert "no leader reaches f4" in res.graph_checks[-1]


# ------------------------------------------------------------------ the seed's claims (180 s)
@cache
def _full(name: str):
    return run(load(scenarios_dir() / f"{name}.yaml"), out=None, record=False)


def test_the_fault_hurts_and_the_reputation_weighted_consensus_recovers() -> None:
    v = _full("ch5_reputation").values
    assert v["J_100_120"] >= 1.5 * v["J_40_60"]
    assert v["J_160_180"] <= 1.2 * v["J_40_60"]


def test_the_alternative_reputation_recovers_less() -> None:
    """Fig. 5-6: with (5-21), zeta_21, zeta_32 and zeta_13 are lower than with (5-6) and more
    weight is left on the faulty agent: J(160, 180) is larger (the seed: 10.7 %). Updated on
    every turn to the end instead of once (ch5_reputation_repeated), the weights on agent 4 go
    on falling and J(160, 180) is lower (docs/reputation.md)."""
    w, u = _full("ch5_reputation"), _full("ch5_reputation_alt")
    g = w.loaded.graph

    def at(rep, name: str, t: float, j: str, i: str) -> float:
        e = int(np.flatnonzero((g.senders == g.index(j)) & (g.receivers == g.index(i)))[0])
        k = int(np.searchsorted(rep.result.edge_trace_t, t))
        return float(rep.result.edge_trace[name][k, e])

    for j, i in (("f1", "f2"), ("f2", "f3"), ("f3", "f1")):
        assert at(u, "zeta", 170.0, j, i) < 0.8 * at(w, "zeta", 170.0, j, i)
        assert at(u, "a", 170.0, "f4", i) > at(w, "a", 170.0, "f4", i)
    assert u.values["J_160_180"] > 1.05 * w.values["J_160_180"]
    repeated = _full("ch5_reputation_repeated")
    assert repeated.values["J_160_180"] < w.values["J_160_180"]
    assert at(repeated, "a", 179.0, "f4", "f2") < 0.1 * at(w, "a", 179.0, "f4", "f2")
