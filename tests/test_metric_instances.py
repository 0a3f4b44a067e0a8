"""Named metric instances: a metric over its own window and followers, written under its name,
checkable; and the Chapter 5 cost error_norm_rms, computed only when asked for."""

from __future__ import annotations

import numpy as np
import pytest

from mjsync.job import run
from mjsync.scenario import ScenarioError, load
from tests.conftest import SHORT

INSTANCES = {
    **SHORT["metrics"],
    "J_f123": {"metric": "error_norm_rms", "window": [0.5, 1.0], "agents": ["f1", "f2", "f3"]},
    "fte_f4": {"metric": "final_tracking_error", "agents": ["f4"]},
    "u_f2": {"metric": "max_abs_u", "window": [0.2, 1.0], "agents": ["f2"]},
}


def test_instances_are_their_metric_over_their_followers(variant) -> None:
    checks = [{"metric": "u_f2", "max": [1e4, 1e4]}, {"metric": "J_f123", "max": 1e3}]
    p = variant({**SHORT, "metrics": INSTANCES, "checks": checks})
    rep = run(load(p), out=None, record=False)
    r, v = rep.result, rep.values
    e = r.error
    w = (r.t >= 0.5 - 1e-9) & (r.t <= 1.0 + 1e-9)
    want = sum(np.sqrt(np.mean(np.sum(e[w, i] ** 2, axis=1))) for i in range(3))
    assert v["J_f123"] == pytest.approx(want, rel=1e-12)
    last = r.t >= 0.9 - 1e-9
    assert v["fte_f4"] == pytest.approx(np.linalg.norm(e[last, 3], axis=1).max(), rel=1e-12)
    eff = r.t >= 0.2 - 1e-9
    assert v["u_f2"] == pytest.approx(list(np.abs(r.u[eff, 1]).max(axis=0)), rel=1e-12)
    assert "error_norm_rms" not in v  # only on request
    assert [c.name for c in rep.checks] == ["u_f2", "J_f123"] and all(c.passed for c in rep.checks)
    assert rep.loaded.windows["fte_f4"] == rep.loaded.windows["final_tracking_error"]


@pytest.mark.parametrize(
    ("metrics", "checks", "path", "reason"),
    [
        ({"x": {"metric": "error_norm_rsm"}}, [], "metrics.x.metric", "mean 'error_norm_rms'"),
        ({"J": {"metric": "max_u_norm"}}, [], "metrics.J", "is a metric's name"),
        ({"a": {"metric": "J", "agents": ["f9"]}}, [], "metrics.a.agents[0]", "unknown follower"),
        ({"a": {"metric": "J", "agents": ["f1", "f1"]}}, [], "metrics.a.agents[1]", "listed twice"),
        ({"a": {"metric": "J", "agents": []}}, [], "metrics.a.agents", "at least one"),
        ({"a-b": {"metric": "J"}}, [], "metrics.a-b", "must match"),
        ({"a": {"metric": "J"}}, [{"metric": "b", "max": 1}], "checks[0].metric", "unknown metric"),
        ({"u": {"metric": "max_abs_u"}}, [{"metric": "u", "max": [1, 2, 3]}], "checks[0].max",
         "a list of 2 bounds"),
    ],
)  # fmt: skip
def test_bad_instances(variant, metrics, checks, path, reason) -> None:
    with pytest.raises(ScenarioError) as err:
        load(variant({**SHORT, "metrics": {**SHORT["metrics"], **metrics}, "checks": checks}))
    assert err.value.path == path and reason in err.value.reason, str(err.value)


def test_a_relative_check_bounds_the_ratio_of_two_metrics(variant) -> None:
    checks = [
        {"metric": "J_f123", "relative_to": "J", "max": 1.0},  # agents 1-3 of four: at most J
        {"metric": "J_f123", "relative_to": "J", "min": 1.0},
    ]
    p = variant({**SHORT, "metrics": INSTANCES, "checks": checks})
    rep = run(load(p), out=None, record=False)
    ratio = rep.values["J_f123"] / rep.values["J"]
    assert 0 < ratio < 1
    below, above = rep.checks
    assert below.name == "J_f123 / J" and below.value == pytest.approx(ratio, rel=1e-15)
    assert below.passed and not above.passed
    assert below.bound == "<= 1.0" and above.bound == ">= 1.0"
