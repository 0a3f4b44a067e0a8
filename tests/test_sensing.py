"""Intermittent neighbour sensing reaches a sensing law as its own inbox rows: at its sensor's
ticks, with the scenario's probability, one in-neighbour's true relative position, and nothing
of anyone else's; seeded; validated."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

import numba
import numpy as np
import pytest
import yaml

from mjsync.controllers import CONTROLLERS
from mjsync.controllers.base import Gains, Law
from mjsync.loop.abi import LAW
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from mjsync.sensing import schedule

BASE = Path(__file__).parent / "data" / "unit_coriolis_pd.yaml"


@numba.njit(LAW, cache=True)
def _echo_sensed(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """u_i = the relative positions agent i sensed at this step (0 else): a probe law."""
    E = eoff[-1]
    row0 = inbox.shape[1] - E
    for bb in range(out.shape[0]):
        for i in range(out.shape[1]):
            for c in range(out.shape[2]):
                out[bb, i, c] = 0.0
            for e in range(eoff[i], eoff[i + 1]):
                if inbox_t[bb, row0 + e] == t:
                    for c in range(out.shape[2]):
                        out[bb, i, c] += inbox[bb, row0 + e, c]


class ProbeGains(Gains):
    pass


class SensedProbe(Law):
    name: ClassVar[str] = "sensed_probe"
    GainsModel: ClassVar[type[Gains]] = ProbeGains
    senses: ClassVar[bool] = True
    control_kernel: ClassVar[object] = staticmethod(_echo_sensed)


@pytest.fixture
def probe(monkeypatch, tmp_path):
    monkeypatch.setitem(CONTROLLERS, "sensed_probe", SensedProbe)

    def make(**over) -> Path:
        raw = yaml.safe_load(BASE.read_text())
        raw.update({"controller": {"type": "sensed_probe", "gains": {}}, "checks": [],
                    "time": {"duration": 2.0, "dt": 0.001},
                    "sensing": {"rate_hz": 20, "probability": 0.5},
                    "localization": {"f4": {"error": [90, 90]}}})  # fmt: skip
        raw.update(over)
        p = tmp_path / "probe.yaml"
        p.write_text(yaml.safe_dump(raw))
        return p

    return make


def test_a_sensing_law_reads_true_relative_positions_at_its_ticks(probe) -> None:
    loaded = load(probe())
    res = Runner(loaded).run()[0]
    g = loaded.graph
    ev = res.sensing
    assert ev is not None and len(ev) > 0
    ticks = np.round(ev[:, 0] / 0.05, 9)
    assert np.array_equal(ticks, np.round(ticks))  # 20 Hz
    # about half the ticks of each agent sense (40 ticks each in 2 s)
    per_agent = np.bincount(ev[:, 1].astype(int), minlength=g.n)
    assert np.all((per_agent > 8) & (per_agent < 32)), per_agent
    want = np.zeros_like(res.u)
    for t, i, j in ev:
        k, i, j = round(t / 0.001), int(i), int(j)
        assert j in [g.index(n) for n in g.neighbours(g.followers[i])]  # its own in-neighbour
        want[k, i] += res.q[k, j] - res.q[k, i]  # true positions: f4's error does not enter
    np.testing.assert_array_equal(res.u, want)


def test_the_schedule_is_seeded_and_lanes_share_it(probe) -> None:
    loaded = load(probe())
    one = Runner(loaded).run()[0]
    again = Runner(load(probe())).run()[0]
    lanes = Runner(loaded, lanes=[loaded.gains] * 2).run()
    assert np.array_equal(one.sensing, again.sensing)
    for lane in lanes:
        assert np.array_equal(lane.sensing, one.sensing) and np.array_equal(lane.u, one.u)
    other = Runner(load(probe(seed=6))).run()[0]
    assert not np.array_equal(other.sensing, one.sensing)


def test_probability_zero_and_one(probe) -> None:
    g = load(probe()).graph
    none = schedule(g.eoff, g.followers, 1, 20, 0.0, 0.001, 2000)
    every = schedule(g.eoff, g.followers, 1, 20, 1.0, 0.001, 2000)
    assert len(none) == 0 and len(every) == 40 * g.n


@pytest.mark.parametrize(
    ("over", "path", "reason"),
    [
        ({"sensing": None}, "sensing", "needs sensing"),
        ({"sensing": {"rate_hz": 30, "probability": 0.5}}, "sensing.rate_hz", "not a multiple"),
        ({"sensing": {"rate_hz": 20, "probability": 1.5}}, "sensing.probability", "less than or"),
        ({"controller": {"type": "delayed_pd", "gains": {"k": 1, "lam": 1, "kappa1": 1}}},
         "sensing", "does not use sensing"),
    ],
)  # fmt: skip
def test_bad_sensing(probe, over, path, reason) -> None:
    with pytest.raises(ScenarioError) as err:
        load(probe(**over))
    assert err.value.path == path and reason in err.value.reason, str(err.value)
