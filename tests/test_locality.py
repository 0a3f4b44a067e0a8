"""Decentralized by test: a controller sees only its inbox.

Three levels, over every law and every channel model:
- law: u_i and i's published fields are a function of i's own row, gains and state and of the
  messages on i's incoming edges only (everything else perturbed: bit for bit unchanged);
- channel: the message on edge e depends only on the history of e's sender;
- loop: on a ring of 8 arms with frozen physics, perturbing an agent's state (held for longer
  than any link's delay) changes u_i if and only if it is i itself or within reach of i's
  messages (a neighbour; for a law that publishes, also a neighbour's neighbour, whose state the
  neighbour's round-1 fields carry).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync.channels import CHANNELS
from mjsync.controllers import CONTROLLERS
from mjsync.graph import Graph
from mjsync.locality import controls
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.test_laws import CASES, Case

# One Chapter 2 scenario per control law: every law is held to the same rule.
LAWS = {
    "rise": scenarios_dir() / "ch2_sync_rise.yaml",
    "nn_adaptive": scenarios_dir() / "ch2_sync_nn.yaml",
    "sliding_mode": scenarios_dir() / "ch2_sync_smc.yaml",
    "containment": Path(__file__).parent / "data" / "containment_arms.yaml",  # until Ch. 3's
    "delayed_pd": scenarios_dir() / "ch4_delay_arms_a.yaml",
    "reputation": scenarios_dir() / "ch5_reputation.yaml",
}


def test_every_law_is_covered() -> None:
    assert set(LAWS) == set(CONTROLLERS)
    for law, path in LAWS.items():
        assert load(path).spec.controller.type == law


# ---------------------------------------------------------------------------- law level
@pytest.mark.parametrize("law", sorted(CASES))
@pytest.mark.parametrize("i", range(5))
def test_law_reads_only_own_row_and_incoming_edges(law: str, i: int) -> None:
    k = CONTROLLERS[law.split("/")[0]]
    c = Case(law, 2, seed=40 + i)
    X, inbox, pub_in, lead = c.step_inputs()
    inbox[..., 4:] = pub_in

    def step(X, inbox, lead, S) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        X, S, U = X.copy(), S.copy(), np.zeros((X.shape[0], X.shape[1], 2))
        if k.publish_kernel is not None:
            k.publish_kernel(*c.args(X, inbox, lead, S), c.env, X)
        k.control_kernel(*c.args(X, inbox, lead, S), c.env, U)
        return U[:, i], X[:, i, 4:], S

    def u_and_pub(X, inbox, lead, S) -> tuple[np.ndarray, np.ndarray]:
        return step(X, inbox, lead, S)[:2]

    S1 = step(*c.step_inputs()[:2], c.step_inputs()[3], c.S0)[2]  # a state past t = 0
    base = u_and_pub(X, inbox, lead, S1)
    mine = np.zeros(X.shape[1], bool)
    mine[i] = True
    in_edges = np.zeros(inbox.shape[1], bool)
    in_edges[c.eoff[i] : c.eoff[i + 1]] = True
    if k.self_delay:  # i's own history at its estimates: the echoes of its edges and pins
        in_edges[c.E + c.eoff[i] : c.E + c.eoff[i + 1]] = True
        in_edges[2 * c.E + c.poff[i] : 2 * c.E + c.poff[i + 1]] = True
    if k.senses:  # i's own measurements of its in-neighbours
        in_edges[c.E + c.eoff[i] : c.E + c.eoff[i + 1]] = True
    in_pins = np.zeros(lead.shape[1], bool)
    in_pins[c.poff[i] : c.poff[i + 1]] = True
    rng = np.random.default_rng(i)
    X2, inbox2, lead2, S2 = X.copy(), inbox.copy(), lead.copy(), S1.copy()
    X2[:, ~mine] += rng.uniform(0.5, 1.0, X2[:, ~mine].shape)
    inbox2[:, ~in_edges] -= rng.uniform(0.5, 1.0, inbox2[:, ~in_edges].shape)
    lead2[:, ~in_pins] += 0.7
    S2[:, ~mine] += rng.uniform(0.5, 1.0, S2[:, ~mine].shape)
    other = u_and_pub(X2, inbox2, lead2, S2)
    assert np.array_equal(base[0], other[0]) and np.array_equal(base[1], other[1])
    # and the incoming messages do matter
    inbox3 = inbox.copy()
    inbox3[:, in_edges] += 0.3
    lead3 = lead.copy()
    lead3[:, in_pins] += 0.3
    assert not np.array_equal(base[0], u_and_pub(X, inbox3, lead3, S1)[0])


# ---------------------------------------------------------------------------- channel level
@pytest.mark.parametrize("name", sorted(CHANNELS))
def test_channel_message_depends_only_on_its_sender(name: str) -> None:
    model = CHANNELS[name]
    spec = model.example()
    g = Graph.build(["a", "b", "c", "d"], [], [("a", "b", 1.0), ("b", "c", 1.0),
                    ("c", "d", 1.0), ("a", "d", 1.0)], {})  # fmt: skip
    t_run = np.arange(100) * 0.001
    H = max(model.history_steps([spec] * 8, 0.001, t_run), 4)
    E, S, F, B, K = len(g.senders), 4, 4, 2, 20
    edges = np.arange(E, dtype=np.int64)
    senders = g.senders.astype(np.int64).copy()
    rng = np.random.default_rng(0)
    hist = rng.uniform(-1, 1, (B, S, H, F))
    t = (H - 1) * 0.001
    hist_t = np.arange(H) * 0.001
    params = model.params([spec] * E, 0.001)
    steps = t + np.arange(K) * 0.001
    draws = model.draws([spec] * E, [np.random.default_rng(e) for e in range(E)], steps)

    def read(hist: np.ndarray) -> list[np.ndarray]:
        """The messages of K steps from the same history (a lossy link may drop some)."""
        out, out_t = np.zeros((B, E, F)), np.zeros((B, E))
        state = np.zeros((B, E, model.n_state))
        msgs = []
        for k in range(K):
            model.kernel(steps[k], k, 0, F, hist, hist_t, H - 1, H, edges, senders, params,
                         draws, state, out, out_t)  # fmt: skip
            msgs.append(out.copy())
        return msgs

    base = read(hist)
    for e in range(E):
        others = hist.copy()
        mask = np.arange(S) != senders[e]
        others[:, mask] += 1.0
        assert all(np.array_equal(a[:, e], b[:, e]) for a, b in zip(read(others), base,
                                                                      strict=True))  # fmt: skip
        own = hist.copy()
        own[:, senders[e]] += 1.0
        assert any(not np.array_equal(a[:, e], b[:, e]) for a, b in zip(read(own), base,
                                                                          strict=True))  # fmt: skip


# ---------------------------------------------------------------------------- loop level
RING = 8


def ring_scenario(tmp_path, law: str, channel: str):
    raw = yaml.safe_load(LAWS[law].read_text())
    if "extends" in raw:
        base = yaml.safe_load((LAWS[law].parent / raw.pop("extends")).read_text())
        raw = {**base, **raw}
    params = raw["agents"][0]["params"]
    spread = {"p1": 0.1, "fd1": 0.2} if raw["plant"]["kind"] == "two_link_arm" else {}
    raw["agents"] = {"count": RING, "params": params, "spread": spread}
    raw["network"] = {"generator": {"kind": "ring"}, "pins": {"f1": {"L": 4.0}}}
    raw["disturbance"] = {}
    raw["comms"] = {"default": CHANNELS[channel].example().model_dump()}
    raw["checks"] = []
    p = tmp_path / f"{law}_{channel}.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return load(p)


def ring_distance(i: int, j: int) -> int:
    return min((i - j) % RING, (j - i) % RING)


@pytest.mark.parametrize("channel", sorted(CHANNELS))
@pytest.mark.parametrize("law", sorted(LAWS))
def test_only_agents_within_reach_affect_u(tmp_path, law: str, channel: str) -> None:
    loaded = ring_scenario(tmp_path, law, channel)
    base = controls(loaded, None)
    reach = 2 if CONTROLLERS[law].publishes else 1
    for k in (0, 3, 5):
        pert = controls(loaded, k)
        for i in range(RING):
            changed = not np.array_equal(base[i], pert[i])
            if ring_distance(i, k) > reach:
                assert not changed, f"u_f{i + 1} changed by f{k + 1} ({law}, {channel})"
            if ring_distance(i, k) <= 1:
                assert changed, f"u_f{i + 1} not changed by f{k + 1} ({law}, {channel})"
    shifted = controls(loaded, None, leader_shift=0.1)
    changed = [not np.array_equal(base[i], shifted[i]) for i in range(RING)]
    assert changed[0] and not any(changed[i] for i in range(RING) if ring_distance(i, 0) > reach)


def test_inbox_edges_are_exactly_the_neighbours() -> None:
    loaded = load(LAWS["rise"])
    g = loaded.graph
    want = {"f1": {"f2", "f3"}, "f2": {"f1", "f3"}, "f3": {"f1", "f2", "f4"}, "f4": {"f3"}}
    for k, i in enumerate(g.followers):
        got = {g.followers[s] for s in g.senders[g.eoff[k] : g.eoff[k + 1]]}
        assert got == want[i]
        pins = {g.leaders[p] for p in g.pin_leaders[g.poff[k] : g.poff[k + 1]]}
        assert pins == ({"L"} if i == "f1" else set())
    runner = Runner(loaded)
    runner.control_step(0.0)
    X, inbox = runner._net.X, runner._net.inbox
    for e, s in enumerate(g.senders):  # each message is its sender's broadcast
        assert np.array_equal(inbox[0, e], X[0, s])
