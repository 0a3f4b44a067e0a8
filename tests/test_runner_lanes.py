"""Lanes: B copies of a scenario that differ only in their gains, run side by side in lock step
(`Runner(loaded, lanes=...)`), give each lane bit for bit the run it would have alone (B = 1),
also when other lanes diverge or are stopped early, for every control law."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mjsync.controllers import CONTROLLERS
from mjsync.loop.hooks import StopAt
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import SHORT, deep_update
from tests.test_locality import LAWS

FIELDS = ("t", "q", "qd", "u", "d", "q_leaders", "qd_leaders")

LANE_GAINS = {  # three lanes per law: the swept floats differ (the NN's hidden units too)
    "rise": [{"k": 50.0, "alpha1": 6.0, "alpha2": 10.0, "chi": 200.0},
             {"k": 20.0, "alpha1": 1.5, "alpha2": 60.0, "chi": 0.0},
             {"k": 51.5, "alpha1": 4.0, "alpha2": 14.3, "chi": 392.0}],
    "sliding_mode": [{"alpha": 10.0, "beta": 12.0, "K": 100.0, "beta_s": 40.0},
                     {"alpha": 170.0, "beta": 9.7, "K": 0.3, "beta_s": 80.0},
                     {"alpha": 1.0, "beta": 30.0, "K": 5.0, "beta_s": 0.0}],
    "nn_adaptive": [{"lam": 15.0, "c": 50.0, "F": 50.0, "kappa": 0.01, "hidden": 8},
                    {"lam": 90.0, "c": 37.0, "F": 12.5, "kappa": 0.06, "hidden": 5},
                    {"lam": 2.0, "c": 10.0, "F": 200.0, "kappa": 0.001, "hidden": 8,
                     "activation": "sigmoid"}],
    "containment": [{"k": [30.0, 10.0], "chi": [2.0, 1.0], "alpha1": 2.0, "alpha2": 2.0},
                    {"k": 50.0, "chi": 0.0, "alpha1": 4.0, "alpha2": 1.0},
                    {"k": [5.0, 20.0], "chi": 5.0, "alpha1": 0.5, "alpha2": 8.0}],
    # on jittered channels; the third lane diverges (only self-delayed feedback, k too high)
    "delayed_pd": [{"k": 30.0, "lam": 15.0, "kappa1": 0.71},
                   {"k": 12.0, "lam": 4.0, "kappa1": 0.3, "kappa_rule": "per_channel"},
                   {"k": 900.0, "lam": 15.0, "kappa1": 0.0}],
    # its own Chapter 5 agents, sensing and faulty broadcasts; updates within the second
    "reputation": [{"k": 60.0, "lam": 20.0, "s": 1.0, "t_bar": 0.5, "eta_zeta": 10.0,
                    "eta_sigma": 0.1, "dwell_time": 0.1, "first_update": 0.3},
                   {"k": 20.0, "lam": 5.0, "s": 2.0, "t_bar": 0.2, "eta_zeta": 3.0,
                    "eta_sigma": 1.0, "dwell_time": 0.05, "first_update": 0.5,
                    "reputation": "unweighted", "sever_below": 0.2},
                   {"k": 90.0, "lam": 2.0, "s": 0.5, "t_bar": 1.0, "eta_zeta": 1.0,
                    "eta_sigma": 5.0, "dwell_time": 0.2, "first_update": 0.2}],
}  # fmt: skip
JITTER = {"model": "jitter", "alpha": 0.03, "beta": 0.01, "estimate": 0.028}


def test_every_law_has_lanes() -> None:
    assert set(LANE_GAINS) == set(CONTROLLERS)


def _short(law: str, variant) -> object:
    """The law's Chapter 2 scenario (its hand-tuned gains) cut to 1 s."""
    import yaml

    gains = load(LAWS[law]).gains["f1"].model_dump(exclude_none=True)
    p = variant(SHORT, name=f"{law}.yaml")
    raw = yaml.safe_load(p.read_text())
    if CONTROLLERS[law].senses:  # its own scenario, cut to 1 s
        raw = deep_update(yaml.safe_load(LAWS[law].read_text()), {"time": SHORT["time"]})
        raw["metrics"], raw["checks"] = SHORT["metrics"], []
    raw["controller"] = {"type": law, "gains": gains}  # replaced whole
    if CONTROLLERS[law].self_delay:
        raw["comms"] = {"default": JITTER}
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return load(p)


def _lane(loaded, gains: dict) -> dict:
    model = CONTROLLERS[loaded.spec.controller.type].GainsModel
    return {i: model.model_validate({**g.model_dump(), **gains}) for i, g in loaded.gains.items()}


def _alone(loaded, gains: dict, hooks=()):
    return Runner(dataclasses.replace(loaded, gains=gains), hooks=hooks).run()[0]


@pytest.mark.parametrize("law", sorted(LANE_GAINS))
def test_each_lane_is_its_single_run(law: str, variant) -> None:
    loaded = _short(law, variant)
    lanes = [_lane(loaded, g) for g in LANE_GAINS[law]]
    results = Runner(loaded, lanes=lanes).run()
    assert len(results) == len(lanes)
    for gains, res in zip(lanes, results, strict=True):
        alone = _alone(loaded, gains)
        for f in FIELDS:
            assert np.array_equal(getattr(res, f), getattr(alone, f)), (law, f)
        for name, series in (res.edge_trace or {}).items():  # a law's traced per-edge state
            assert np.array_equal(series, alone.edge_trace[name]), (law, name)
        assert res.steps == alone.steps and res.divergence == alone.divergence
    assert not np.array_equal(results[0].u, results[1].u)  # the lanes did differ
    if law == "delayed_pd":
        assert results[2].divergence is not None and results[0].divergence is None


def test_a_diverging_or_stopped_lane_leaves_the_others_alone(variant) -> None:
    loaded = _short("rise", variant)
    good, wild = LANE_GAINS["rise"][0], {**LANE_GAINS["rise"][0], "k": 400.0}
    lanes = [_lane(loaded, g) for g in (good, wild, good, good)]
    res = Runner(loaded, lanes=lanes, hooks=[StopAt(0.25, lanes=[2])]).run()
    alone = _alone(loaded, lanes[0])
    wild_alone = _alone(loaded, lanes[1])
    assert res[1].divergence is not None and res[1].divergence == wild_alone.divergence
    assert len(res[1].t) == len(wild_alone.t) < len(alone.t)
    assert np.array_equal(res[1].u, wild_alone.u)
    assert res[2].aborted == "asked to stop" and res[2].t[-1] == pytest.approx(0.25)
    assert np.array_equal(res[2].u, alone.u[: len(res[2].t)])
    for b in (0, 3):
        assert res[b].divergence is None and res[b].aborted is None
        for f in FIELDS:
            assert np.array_equal(getattr(res[b], f), getattr(alone, f)), f


def test_stop_hook_stops_early_and_is_reported(variant) -> None:
    loaded = load(variant(SHORT))
    res = _alone(loaded, loaded.gains, hooks=[StopAt(0.25, why="late")])
    assert res.aborted == "late" and res.divergence is None
    assert abs(res.t[-1] - 0.25) < 1e-9 and len(res.t) == 251
    assert res.steps == 251


def test_a_runner_runs_once(variant) -> None:
    r = Runner(load(variant(SHORT)))
    r.run()
    with pytest.raises(RuntimeError, match="runs once"):
        r.run()
