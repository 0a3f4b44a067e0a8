"""Networks larger than the seed's, declared by generators; channel models per link.

Generated agents draw their parameter spread from the scenario's seed; generated networks are
seeded and checked; `comms.links` overrides the channel model of named links; every bad input
is one line naming the file, the key path and the reason."""

from __future__ import annotations

import numpy as np
import pytest

from mjsync.scenario import ScenarioError, load

ARM = {"p1": 3.7, "p2": 0.22, "p3": 0.19, "fd1": 5.3, "fd2": 1.1}
GENERATED = {
    "agents": {"count": 20, "params": ARM, "spread": {"p1": 0.2, "fd2": 0.5}, "q0": [0.1, 0]},
    "network": {
        "generator": {"kind": "ring", "chords": 3},
        "edges": [],
        "pins": {"f1": {"L": 4.0}},
    },
    "disturbance": {"*": {"expr": ["sin(t)", "0"]}, "f2": {"expr": ["0", "cos(t)"]}},
    "time": {"duration": 0.2},
    "metrics": {"J": {"window": [0.1, 0.2]}, "max_u_norm": {"window": [0.1, 0.2]},
                "max_abs_u": {"window": [0.1, 0.2]},
                "final_tracking_error": {"window": [0.1, 0.2]}},
    "checks": [],
}  # fmt: skip


def test_generated_agents_network_and_disturbances(variant) -> None:
    a = load(variant(GENERATED))
    assert a.followers == tuple(f"f{k}" for k in range(1, 21))
    p1 = np.array([a.params[i].p1 for i in a.followers])
    assert np.all(np.abs(p1 / 3.7 - 1) <= 0.2) and np.std(p1) > 0
    assert all(a.params[i].p2 == 0.22 for i in a.followers)  # no spread given
    assert np.array_equal(a.q0["f7"], [0.1, 0.0])
    assert len(a.graph.senders) == 2 * (20 + 3)
    a.graph.check_assumption_2_5()
    assert a.disturbances["f2"].texts == ("0", "cos(t)")
    assert a.disturbances["f9"].texts == ("sin(t)", "0")
    b = load(variant(GENERATED))
    assert np.array_equal(b.graph.senders, a.graph.senders)
    assert [b.params[i] for i in b.followers] == [a.params[i] for i in a.followers]
    c = load(variant({**GENERATED, "seed": 99}))
    assert [c.params[i] for i in c.followers] != [a.params[i] for i in a.followers]
    assert not np.array_equal(c.graph.senders, a.graph.senders)


def test_generated_edges_add_to_listed_ones(variant) -> None:
    over = {**GENERATED, "network": {**GENERATED["network"], "edges": [["f1", "f11"]]}}
    g = load(variant(over)).graph
    assert "f11" in g.neighbours("f1") and len(g.senders) == 2 * (20 + 3 + 1)


@pytest.mark.parametrize(
    ("over", "path", "reason"),
    [
        ({"agents": {"count": 0, "params": ARM}}, "agents.count", "greater than or equal to 1"),
        ({"agents": {"count": 4, "params": ARM, "spread": {"zz": 0.1}}}, "agents.spread.zz",
         "no such entry"),
        ({"agents": {"count": 4, "params": ARM, "spread": {"p1": 1.5}}}, "agents.spread.p1",
         "[0, 1)"),
        ({"agents": {"count": 4, "params": {**ARM, "p1": 0.3}}}, "agents.params", "too small"),
        ({"network": {"generator": {"kind": "grid"}, "pins": {"f1": {"L": 1}}}},
         "network.generator.rows", "required for grid"),
        ({"network": {"generator": {"kind": "grid", "rows": 3}, "pins": {"f1": {"L": 1}}}},
         "network.generator.rows", "do not fill"),
        ({"network": {"generator": {"kind": "ring", "neighbours": 10}, "pins": {"f1": {"L": 1}}}},
         "network.generator.neighbours", "must be <"),
        ({"network": {"generator": {"kind": "star"}, "pins": {"f1": {"L": 1}}}},
         "network.generator.kind", "ring"),
        ({"network": {"generator": {"kind": "erdos_renyi", "p": 0.01}, "pins": {"f1": {"L": 1}}}},
         "network", "not connected"),
        ({"network": {"generator": {"kind": "ring"}, "edges": [["f2", "f1"]],
                      "pins": {"f1": {"L": 1}}}}, "network.edges[0]", "listed twice"),
        ({"comms": {"links": [{"from": "f1", "to": "f4", "channel": {"model": "ideal"}}]}},
         "comms.links[0]", "no link f1 -> f4"),
        ({"comms": {"links": [{"from": "L", "to": "f1", "channel": {"model": "ideal"}}] * 2}},
         "comms.links[1]", "given twice"),
        ({"comms": {"default": {"model": "pigeon"}}}, "comms.default.model", "ideal"),
    ],
)  # fmt: skip
def test_bad_generators_and_links_name_key_and_reason(variant, over, path, reason) -> None:
    base = {**GENERATED, "agents": {**GENERATED["agents"], "count": 8}}
    if "agents" not in over and "network" not in over:
        base = {}
    if "network" in over:
        over = {**over, "network": {"edges": [], **over["network"]}}
    p = variant({**base, **over})
    with pytest.raises(ScenarioError) as err:
        load(p)
    assert err.value.path == path, str(err.value)
    assert reason in err.value.reason, str(err.value)


def test_links_override_the_default_channel(variant) -> None:
    ideal = {"model": "ideal"}
    links = [
        {"from": "L", "to": "f1", "channel": ideal},
        {"from": "f3", "to": "f4", "channel": ideal},
    ]
    over = {"comms": {"default": ideal, "links": links}}
    a = load(variant(over))
    assert set(a.links) == {("L", "f1")} | {(j, i) for i in a.followers
                                             for j in a.graph.neighbours(i)}  # fmt: skip
    assert all(s.model == "ideal" for s in a.links.values())
