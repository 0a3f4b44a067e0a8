"""Delayed, jittered and lossy channels (Chapter 4 and beyond): reads interpolate exactly on
linear signals, never reach the future, hold the initial state before t = 0; a zero delay is the
ideal channel bit for bit; the seeded jitter and loss reproduce; the echo rows of a
self-delaying law are the agent's own history at its estimates; bad channel specs are one-line
errors naming the key."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mjsync.channels import CHANNELS
from mjsync.channels.delay import JitterSpec, read_delayed
from mjsync.channels.loss import LossSpec
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from tests.conftest import SHORT

DT = 0.001
EXAMPLE = scenarios_dir() / "ch4_example_a.yaml"
ARMS = scenarios_dir() / "ch4_delay_arms_a.yaml"


def ring_of(signal, steps: int, H: int, B: int = 1, S: int = 2, F: int = 3):
    """A ring holding broadcasts x(t_k) = signal(t_k) at t_k = k dt for k < steps (newest at
    head), like the loop's, and the time of the newest."""
    hist = np.full((B, S, H, F), np.nan)
    hist_t = np.full(H, np.nan)
    head = -1
    for k in range(steps):
        head = (head + 1) % H
        hist_t[head] = k * DT
        hist[:, :, head, :] = signal(k * DT)
    return hist, hist_t, head, min(steps, H), (steps - 1) * DT


def read(taus, hist, hist_t, head, count, t, senders=None):
    B, F = hist.shape[0], hist.shape[3]
    E = len(taus)
    senders = np.zeros(E, np.int64) if senders is None else senders
    out, out_t = np.zeros((B, E, F)), np.zeros((B, E))
    draws = np.asarray(taus, float).reshape(1, E, 1)
    read_delayed(t, 0, 0, F, hist, hist_t, head, count, np.arange(E, dtype=np.int64), senders,
                 np.full((E, 1), DT), draws, np.zeros((B, E, 0)), out, out_t)  # fmt: skip
    return out, out_t


def linear(t: float) -> np.ndarray:
    return np.array([[0.3 + 2.0 * t, -1.0 + 0.5 * t, 7.0 * t]] * 2)


def test_reads_are_exact_on_linear_signals_and_stamped_with_their_time() -> None:
    taus = np.random.default_rng(0).uniform(0.0, 0.049, 200)
    taus[:3] = [0.0, 0.02, 0.0125]  # whole steps and a half step
    hist, hist_t, head, count, t = ring_of(linear, 400, H=52)
    out, out_t = read(taus, hist, hist_t, head, count, t)
    want = np.stack([linear(t - tau)[0] for tau in taus])
    np.testing.assert_allclose(out[0], want, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(out_t[0], t - taus)
    assert (out_t <= t).all()  # never the future


def test_before_the_first_broadcast_the_initial_state_is_held() -> None:
    hist, hist_t, head, count, t = ring_of(linear, 5, H=52)  # t = 4 ms
    out, out_t = read([0.002, 0.0035, 0.01, 0.04], hist, hist_t, head, count, t)
    np.testing.assert_allclose(out[0, :2], [linear(0.002)[0], linear(0.0005)[0]], atol=1e-12)
    assert np.array_equal(out[0, 2], linear(0.0)[0]) and np.array_equal(out[0, 3], linear(0.0)[0])
    np.testing.assert_array_equal(out_t[0], t - np.array([0.002, 0.0035, 0.01, 0.04]))


def test_whole_steps_read_the_broadcast_exactly() -> None:
    """0.2 / 0.001 is not 200 in floats: the read must still be the broadcast, not a blend."""
    rng = np.random.default_rng(1)
    values = rng.uniform(-1, 1, (300, 2, 3))
    hist, hist_t, head, count, t = ring_of(lambda s: values[round(s / DT)], 300, H=300)
    out, _ = read([0.2, 0.1, 0.003, 0.0], hist, hist_t, head, count, t)
    for e, steps in enumerate([200, 100, 3, 0]):
        assert np.array_equal(out[0, e], values[299 - steps, 0])


def test_ring_holds_the_slots_the_largest_delay_reads() -> None:
    t = np.arange(100) * DT
    spec = JitterSpec(alpha=0.04, beta=0.01)
    assert CHANNELS["jitter"].history_steps([spec], DT, t) == 52
    assert CHANNELS["ideal"].history_steps([CHANNELS["ideal"].example()], DT, t) == 1
    expr = CHANNELS["expr"].Spec(tau="0.01 + 0.01*t")
    assert CHANNELS["expr"].history_steps([expr], DT, t) == 13  # tau(0.099) = 0.01099


@pytest.mark.parametrize("model", ["constant", "loss", "expr"])
def test_a_zero_delay_is_the_ideal_channel_bit_for_bit(variant, model: str) -> None:
    zero = {"constant": {"tau": 0.0}, "loss": {"p": 0.0}, "expr": {"tau": "0*t"}}[model]
    ideal = Runner(load(variant(SHORT))).run()[0]
    delayed = Runner(load(variant({**SHORT, "comms": {"default": {"model": model, **zero}}})))
    res = delayed.run()[0]
    assert np.array_equal(res.u, ideal.u) and np.array_equal(res.q, ideal.q)
    assert res.tau is not None and not res.tau.any()


def test_a_delay_longer_than_the_run_holds_the_initial_state(variant) -> None:
    """tau = 1e4 s in a 1 s run: the ring holds the run (not 1e7 slots), every message is the
    sender's initial state."""
    runner = Runner(load(variant({**SHORT, "comms": {"default": {"model": "constant",
                                                                 "tau": 1e4}}})))  # fmt: skip
    assert runner._net.hist.shape[2] == runner.n_ctrl + 1
    res = runner.run()[0]
    q0 = res.q[0]
    again = Runner(load(variant({**SHORT, "comms": {"default": {"model": "constant",
                                                                "tau": 5.0}}})))  # fmt: skip
    assert np.array_equal(again.run()[0].u, res.u)  # both only ever see the initial states
    assert np.array_equal(q0, res.q[0])


def test_every_message_is_from_the_past(tmp_path) -> None:
    """Over the first steps of the Table 4-2 arms: every stamp <= t, and >= t - the largest
    delay (or the held initial state)."""
    runner = Runner(load(ARMS))
    for k in range(80):
        t = k * DT
        runner.control_step(t)
        stamps = runner._net.inbox_t[0]
        assert (stamps <= t + 1e-15).all()
        assert (stamps >= t - 0.05 - 1e-12).all()


def test_jitter_is_seeded_per_link_and_within_its_bounds() -> None:
    a = Runner(load(ARMS)).run()[0]
    b = Runner(load(ARMS)).run()[0]
    c = Runner(load(ARMS, seed=2)).run()[0]
    assert a.tau is not None and b.tau is not None and c.tau is not None
    assert np.array_equal(a.tau, b.tau) and np.array_equal(a.u, b.u)
    assert not np.array_equal(a.tau, c.tau)
    spec = load(ARMS).links[("f1", "f2")]
    col = a.links.index("f1->f2")
    assert abs(a.tau[:, col].min() - (spec.alpha - spec.beta)) < 1e-4
    assert abs(a.tau[:, col].max() - (spec.alpha + spec.beta)) < 1e-4
    assert abs(a.tau[:, col].mean() - spec.alpha) < 3e-4  # uniform, 20,000 draws
    # the links' draws are independent of each other
    other = a.links.index("f3->f2")
    assert abs(np.corrcoef(a.tau[:, col], a.tau[:, other])[0, 1]) < 0.05
    np.testing.assert_array_equal(a.tau_hat[:, col], 0.041)


def _lossy(p_or_chain: dict, delay: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Delivered flags (K,) of one lossy link over K steps and the stamps the receiver holds."""
    spec = LossSpec(delay=delay, **p_or_chain)
    model = CHANNELS["loss"]
    K, H = 20000, 4
    rng = np.random.default_rng(9)
    draws = model.draws([spec], [rng], np.arange(K) * DT)
    params = model.params([spec], DT)
    hist = np.zeros((1, 1, H, 2))
    hist_t = np.zeros(H)
    state = np.zeros((1, 1, model.n_state))
    out, out_t = np.zeros((1, 1, 2)), np.full((1, 1), -1.0)
    flags, stamps = np.zeros(K, bool), np.zeros(K)
    for k in range(K):
        head = k % H
        hist[0, 0, head] = [k, -k]
        hist_t[head] = k * DT
        model.kernel(k * DT, k, 0, 2, hist, hist_t, head, min(k + 1, H), np.zeros(1, np.int64),
                     np.zeros(1, np.int64), params, draws, state, out, out_t)  # fmt: skip
        flags[k], stamps[k] = state[0, 0, 1] != 0.0, out_t[0, 0]
        assert out[0, 0, 0] == round(out_t[0, 0] / DT)  # the message matches its stamp
    return flags, stamps


def test_bernoulli_loss_holds_the_last_message_and_its_age() -> None:
    flags, stamps = _lossy({"p": 0.3})
    assert flags[0]  # the first broadcast is delivered
    assert abs(1 - flags.mean() - 0.3) < 0.015
    t = np.arange(len(flags)) * DT
    held = ~flags
    # a lost step keeps the previous stamp: the age grows by one step
    np.testing.assert_array_equal(stamps[1:][held[1:]], stamps[:-1][held[1:]])
    np.testing.assert_array_equal(stamps[flags], t[flags])
    again, _ = _lossy({"p": 0.3})
    assert np.array_equal(flags, again)


def test_loss_without_delay_in_the_loop(variant) -> None:
    """A lossy link of delay 0 (a one-slot ring) loses messages too: the receiver's stamps lag
    t on about half of the steps, on every link, and never lead it."""
    runner = Runner(load(variant({**SHORT, "comms": {"default": {"model": "loss", "p": 0.5}}})))
    assert runner._net.hist.shape[2] == 1
    lagging = []
    for k in range(400):
        runner.control_step(k * DT)
        stamps = runner._net.inbox_t[0]
        assert (stamps <= k * DT).all()
        lagging.append(stamps < k * DT)
    share = np.mean(lagging[1:], axis=0)
    assert ((share > 0.4) & (share < 0.6)).all(), share


def test_gilbert_elliott_loss_comes_in_bursts() -> None:
    flags, _ = _lossy({"p_gb": 0.02, "p_bg": 0.2, "loss_good": 0.0, "loss_bad": 1.0})
    lost = ~flags
    rate = 0.02 / (0.02 + 0.2)  # the chain's stationary share of bad steps
    assert abs(lost.mean() - rate) < 0.03
    runs = np.diff(np.flatnonzero(np.diff(np.r_[0, lost.astype(int), 0]) != 0))[::2]
    assert runs.mean() == pytest.approx(1 / 0.2, rel=0.2)  # bursts of 1 / p_bg steps


def test_echo_rows_are_the_own_history_at_the_estimates() -> None:
    """ch4_example_c: tau = 0.2 on the follower link, the estimate 0.25; row E + e of the
    inbox is the receiver's own broadcast 0.25 s ago, row 2E + p its own at the pin's estimate
    (the ideal pin: 0)."""
    runner = Runner(load(scenarios_dir() / "ch4_example_c.yaml"))
    d = runner.datas[0]
    E = len(runner.loaded.graph.senders)
    own = []
    for k in range(400):
        d.qpos[runner.qadr[:, 0]] = [k * 0.01, -k * 0.02]  # a ramp per agent
        runner.control_step(k * DT)
        own.append(runner._net.X[0, :, :2].copy())
    inbox, stamps = runner._net.inbox[0], runner._net.inbox_t[0]
    t = 399 * DT
    recv = [0, 1]  # edges sorted by receiver: f1 <- f2, f2 <- f1
    for e in range(E):
        np.testing.assert_allclose(inbox[E + e, :2], own[399 - 250][recv[e]], atol=1e-12)
        np.testing.assert_allclose(t - stamps[E + e], 0.25, atol=1e-12)
        np.testing.assert_allclose(inbox[e, :2], own[399 - 200][1 - recv[e]], atol=1e-12)
    assert np.array_equal(inbox[2 * E, :2], own[399][0])  # the pin's echo: estimate 0


@pytest.mark.parametrize(
    ("channel", "path", "reason"),
    [
        ({"model": "constant", "tau": -0.1}, "comms.default.tau", "greater than or equal"),
        ({"model": "constant", "tau": ".inf"}, "comms.default.tau", "finite"),
        ({"model": "jitter", "alpha": 0.01, "beta": 0.02}, "comms.default", "negative delay"),
        ({"model": "expr", "tau": "0.1*sin(5*t)"}, "comms.default", "at t = 0.629 s"),
        ({"model": "expr", "tau": "foo(t)"}, "comms.default.tau", "unknown function 'foo'"),
        ({"model": "constant", "tau": 0.1, "estimate": "0.5 - t"}, "comms.default", "estimate is"),
        ({"model": "constant", "tau": 0.1, "estimate": True}, "comms.default.estimate", "number"),
        ({"model": "loss", "p": 0.1, "p_gb": 0.2, "p_bg": 0.2}, "comms.default", "not both"),
        ({"model": "loss"}, "comms.default", "give p"),
        ({"model": "loss", "p": 1.5}, "comms.default.p", "less than or equal"),
        ({"model": "pigeon"}, "comms.default.model", "unknown model 'pigeon' (known: ideal,"),
    ],
)  # fmt: skip
def test_bad_channels_name_key_and_reason(variant, channel, path, reason) -> None:
    raw = {**SHORT, "comms": {"default": channel}}
    p = variant(raw)
    if channel.get("tau") == ".inf":  # YAML's infinity
        p.write_text(p.read_text().replace("tau: .inf", "tau: .inf").replace("'.inf'", ".inf"))
    with pytest.raises(ScenarioError) as err:
        load(p)
    assert err.value.path == path, str(err.value)
    assert reason in err.value.reason, str(err.value)


def test_a_channel_without_its_model_names_the_key(variant) -> None:
    link = {"from": "f1", "to": "f2", "channel": {"tau": 0.1}}
    with pytest.raises(ScenarioError) as err:
        load(variant({**SHORT, "comms": {"links": [link]}}))
    assert err.value.path == "comms.links[0].channel.model", str(err.value)
    assert err.value.reason == "required key missing"


@pytest.mark.parametrize(
    ("gains", "reason"),
    [
        ({"k": 10, "lam": 1, "kappa1": 0.7, "kappa2": 0.4}, "kappa1 + kappa2 must be 1"),
        ({"k": 10, "lam": 1}, "give kappa1 or kappa2"),
        ({"k": 10, "lam": 1, "kappa1": 1.2}, "less than or equal to 1"),
        ({"k": 10, "lam": 1, "kappa1": 1, "kappa_rule": "greedy"}, "per_channel"),
    ],
)
def test_bad_delayed_pd_gains_are_named(tmp_path, gains, reason) -> None:
    raw = yaml.safe_load(EXAMPLE.read_text())
    raw["controller"]["gains"] = gains
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(ScenarioError) as err:
        load(p)
    assert err.value.path.startswith("controller.gains"), str(err.value)
    assert reason in str(err.value)


def test_recording_and_trajectory_carry_each_links_delay(tmp_path) -> None:
    """Each link's delay and estimate as time series in the recording, and in trajectory.npz."""
    from rerun.chunk import RrdReader

    from mjsync.cli import main

    raw = yaml.safe_load(ARMS.read_text())
    raw["time"]["duration"] = 0.5
    raw["metrics"] = {"J": {"window": [0, 0.5]}, "final_tracking_error": {"window": [0.4, 0.5]}}
    raw["checks"] = []
    p = tmp_path / "arms.yaml"
    p.write_text(yaml.safe_dump(raw))
    out = tmp_path / "run"
    assert main(["run", str(p), "--out", str(out)]) == 0
    paths = {str(c.entity_path) for c in RrdReader(out / "recording.rrd").stream().to_chunks()}
    for link in ("L_to_f1", "f1_to_f2", "f4_to_f3"):
        assert f"/plots/delay/{link}/tau" in paths and f"/plots/delay/{link}/tau_hat" in paths
    z = np.load(out / "trajectory.npz")
    col = list(z["links"]).index("f1->f2")
    assert z["tau"].shape == (500, 9) and z["tau_hat"].shape == (500, 9)
    assert ((z["tau"][:, col] >= 0.03) & (z["tau"][:, col] <= 0.05)).all()
    assert (z["tau_hat"][:, col] == 0.041).all()
