"""Graph checks of Assumption 2.5."""

from __future__ import annotations

import numpy as np
import pytest

from mjsync.graph import Graph, GraphError

F = ["f1", "f2", "f3", "f4"]
EDGES = [("f1", "f2", 1.0), ("f1", "f3", 1.0), ("f2", "f3", 1.0), ("f3", "f4", 1.0)]


def test_seed_graph_laplacian_and_pd() -> None:
    g = Graph.build(F, ["L"], EDGES, {"f1": {"L": 4.0}})
    g.check_assumption_2_5()
    assert np.allclose(g.laplacian.sum(axis=1), 0)
    assert g.neighbours("f3") == {"f1": 1.0, "f2": 1.0, "f4": 1.0}
    assert g.pins("f1") == {"L": 4.0} and g.pins("f2") == {}
    assert sorted(g.listeners("L")) == ["f1"] and sorted(g.listeners("f4")) == ["f3"]
    assert np.linalg.eigvalsh(g.laplacian + g.pinning).min() > 0


def test_disconnected_rejected_naming_components() -> None:
    g = Graph.build(F, ["L"], [("f1", "f2", 1.0), ("f3", "f4", 1.0)], {"f1": {"L": 4.0}})
    with pytest.raises(GraphError, match=r"not connected: components \{f1, f2\} \| \{f3, f4\}"):
        g.check_assumption_2_5()


def test_no_pin_rejected() -> None:
    g = Graph.build(F, ["L"], EDGES, {})
    with pytest.raises(GraphError, match="no follower is pinned"):
        g.check_assumption_2_5()


def test_directed_asymmetric_rejected_naming_pair() -> None:
    g = Graph.build(F, ["L"], EDGES, {"f1": {"L": 1.0}}, directed=True)
    with pytest.raises(GraphError, match=r"undirected.*\(f1, f2\)"):
        g.check_assumption_2_5()
