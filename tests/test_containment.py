"""The containment law in the loop: with still leaders the followers settle on the seed's
containment equilibrium q* = (L_F + B)^-1 W q_L (E_1 = 0 in (3-4)); the graph rule of
Assumption 3.5."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync import metrics as met
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from tests.conftest import error_line

FIXTURE = Path(__file__).parent / "data" / "containment_arms.yaml"


def variant(tmp_path: Path, **over) -> Path:
    raw = yaml.safe_load(FIXTURE.read_text())
    raw.update(over)
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def equilibrium(loaded, q_leaders: np.ndarray) -> np.ndarray:
    """(N, m) q* from the graph written out: L_F + B and the pin weights W (N, L)."""
    g = loaded.graph
    n = len(g.followers)
    A = np.zeros((n, n))
    for r, s, a in zip(g.receivers, g.senders, g.a, strict=True):
        A[r, s] -= a
        A[r, r] += a
    W = np.zeros((n, len(g.leaders)))
    for r, ld, b in zip(g.pin_receivers, g.pin_leaders, g.b, strict=True):
        A[r, r] += b
        W[r, ld] += b
    return np.linalg.solve(A, W @ q_leaders)


def test_still_leaders_give_the_containment_equilibrium(tmp_path) -> None:
    leaders = [{"name": "L", "trajectory": {"expr": ["0.5", "0.3"]}},
               {"name": "L2", "trajectory": {"expr": ["-0.4", "-0.3"]}}]  # fmt: skip
    loaded = load(variant(tmp_path, leaders=leaders, time={"duration": 10.0, "dt": 0.001}))
    res = Runner(loaded).run()[0]
    qstar = equilibrium(loaded, res.q_leaders[-1])
    assert np.abs(res.q[0] - qstar).max() > 0.1  # it started away from it
    assert np.abs(res.q[-1] - qstar).max() < 1e-4
    np.testing.assert_allclose(res.error[-1], qstar - res.q[-1], atol=1e-15)  # q* - q
    # and q* is inside the leaders' hull: a convex combination of them (Lemma 3.1)
    lo, hi = res.q_leaders[-1].min(axis=0), res.q_leaders[-1].max(axis=0)
    assert np.all(qstar >= lo - 1e-12) and np.all(qstar <= hi + 1e-12)
    # the run's metrics say the same (their own q*, the leaders' segment as the hull)
    np.testing.assert_allclose(met.equilibrium(loaded.graph, res.q_leaders[-1]), qstar)
    values = met.compute(res, loaded.windows, loaded.plant, graph=loaded.graph)
    assert loaded.windows["hull_distance"] == (0.0, 10.0)
    late = met.compute(res, {**loaded.windows, "hull_distance": (9.0, 10.0),
                             "equilibrium_distance": (9.0, 10.0)}, loaded.plant,
                       graph=loaded.graph)  # fmt: skip
    assert values["equilibrium_distance"] > 0.1 and late["equilibrium_distance"] < 1e-4
    assert late["hull_distance"] < 1e-4 < values["hull_distance"]


def test_equilibrium_of_a_hand_computed_network() -> None:
    """One follower between two leaders, pin weights 1 and 3: q* = (q_1 + 3 q_2) / 4; two
    followers f1 - f2 (a = 2), f1 pinned to L1 (b = 1), f2 to L2 (b = 1): (L_F + B) =
    [[3, -2], [-2, 3]], W q_L = (q_1, q_2), so q* = ((3 q_1 + 2 q_2) / 5, (2 q_1 + 3 q_2) / 5)."""
    from mjsync.graph import Graph

    one = Graph.build(["f"], ["L1", "L2"], [], {"f": {"L1": 1.0, "L2": 3.0}})
    qL = np.array([[0.0, 4.0], [8.0, 0.0]])
    np.testing.assert_allclose(met.equilibrium(one, qL), [[6.0, 1.0]])
    two = Graph.build(["f1", "f2"], ["L1", "L2"], [("f1", "f2", 2.0)],
                      {"f1": {"L1": 1.0}, "f2": {"L2": 1.0}})  # fmt: skip
    np.testing.assert_allclose(met.equilibrium(two, qL), [[3.2, 2.4], [4.8, 1.6]])


@pytest.mark.parametrize(
    ("network", "reason"),
    [
        ({"edges": [["f1", "f2"], ["f3", "f4"]], "pins": {"f1": {"L": 1.0}}},
         "no leader reaches follower 'f3'"),
        ({"edges": [["f1", "f2"], ["f2", "f3"], ["f3", "f4"]], "directed": True,
          "pins": {"f1": {"L": 1.0}}}, "undirected"),
    ],
)  # fmt: skip
def test_assumption_3_5(tmp_path, network: dict, reason: str) -> None:
    p = variant(tmp_path, network=network)
    with pytest.raises(ScenarioError) as err:
        load(p)
    assert error_line(str(err.value), p, "network") and reason in str(err.value)
