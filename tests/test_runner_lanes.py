"""Lanes: B copies of a scenario that differ only in their gains, run side by side in lock step
(`Runner(loaded, lanes=...)`), give each lane bit for bit the run it would have alone, also when
other lanes diverge or are stopped early, for every control law."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mjsync.controllers import CONTROLLERS
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import SHORT
from tests.test_laws import LANE_GAINS
from tests.test_locality import LAWS

FIELDS = ("t", "q", "qd", "u", "d", "q_leaders", "qd_leaders")


def _short(law: str, variant) -> object:
    """The law's Chapter 2 scenario (its hand-tuned gains) cut to 1 s."""
    import yaml

    gains = load(LAWS[law]).gains["f1"].model_dump()
    p = variant(SHORT, name=f"{law}.yaml")
    raw = yaml.safe_load(p.read_text())
    raw["controller"] = {"type": law, "gains": gains}  # replaced whole
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return load(p)


def _lane(loaded, gains: dict) -> dict:
    model = CONTROLLERS[loaded.spec.controller.type].GainsModel
    return {i: model.model_validate({**g.model_dump(), **gains}) for i, g in loaded.gains.items()}


@pytest.mark.parametrize("law", sorted(LANE_GAINS))
def test_each_lane_is_its_single_run(law: str, variant) -> None:
    loaded = _short(law, variant)
    lanes = [_lane(loaded, g) for g in LANE_GAINS[law]]
    results = Runner(loaded, lanes=lanes).run_lanes()
    assert len(results) == len(lanes)
    for gains, res in zip(lanes, results, strict=True):
        alone = Runner(dataclasses.replace(loaded, gains=gains)).run(record_frames=False)
        for f in FIELDS:
            assert np.array_equal(getattr(res, f), getattr(alone, f)), (law, f)
        assert res.steps == alone.steps and res.divergence == alone.divergence
    assert not np.array_equal(results[0].u, results[1].u)  # the lanes did differ


def test_a_diverging_or_stopped_lane_leaves_the_others_alone(variant) -> None:
    loaded = _short("rise", variant)
    good, wild = LANE_GAINS["rise"][0], {**LANE_GAINS["rise"][0], "k": 400.0}
    lanes = [_lane(loaded, g) for g in (good, wild, good, good)]

    def abort(t: float, U: np.ndarray) -> dict[int, str]:
        return {2: "asked to stop"} if t >= 0.25 else {}

    res = Runner(loaded, lanes=lanes).run_lanes(abort=abort)
    alone = Runner(dataclasses.replace(loaded, gains=lanes[0])).run(record_frames=False)
    wild_alone = Runner(dataclasses.replace(loaded, gains=lanes[1])).run(record_frames=False)
    assert res[1].divergence is not None and res[1].divergence == wild_alone.divergence
    assert len(res[1].t) == len(wild_alone.t) < len(alone.t)
    assert np.array_equal(res[1].u, wild_alone.u)
    assert res[2].aborted == "asked to stop" and res[2].t[-1] == pytest.approx(0.25)
    assert np.array_equal(res[2].u, alone.u[: len(res[2].t)])
    for b in (0, 3):
        assert res[b].divergence is None and res[b].aborted is None
        for f in FIELDS:
            assert np.array_equal(getattr(res[b], f), getattr(alone, f)), f


def test_lanes_need_a_controller_that_serves_them(variant, monkeypatch) -> None:
    loaded = _short("rise", variant)
    monkeypatch.setattr(CONTROLLERS["rise"], "lanes", False)
    with pytest.raises(ValueError, match="does not serve lanes"):
        Runner(loaded, lanes=[loaded.gains])
    with pytest.raises(ValueError, match="has no lanes"):
        Runner(load(LAWS["rise"]), lanes=None).run_lanes()
