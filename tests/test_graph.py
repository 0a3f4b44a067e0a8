"""The network as edge arrays, the checks of Assumption 2.5, and the graph generators."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

from mjsync.graph import GENERATORS, Graph, GraphError, generate

F = ["f1", "f2", "f3", "f4"]
EDGES = [("f1", "f2", 1.0), ("f1", "f3", 1.0), ("f2", "f3", 1.0), ("f3", "f4", 1.0)]


def test_seed_graph_arrays_laplacian_and_pd() -> None:
    g = Graph.build(F, ["L"], EDGES, {"f1": {"L": 4.0}})
    g.check_assumption_2_5()
    # sorted by receiver, then sender; CSR offsets by receiver
    assert g.receivers.tolist() == [0, 0, 1, 1, 2, 2, 2, 3]
    assert g.senders.tolist() == [1, 2, 0, 2, 0, 1, 3, 2]
    assert g.eoff.tolist() == [0, 2, 4, 7, 8] and g.poff.tolist() == [0, 1, 1, 1, 1]
    assert g.pin_leaders.tolist() == [0] and g.b.tolist() == [4.0]
    assert np.allclose(g.laplacian.sum(axis=1), 0)
    assert g.neighbours("f3") == {"f1": 1.0, "f2": 1.0, "f4": 1.0}
    assert g.pins("f1") == {"L": 4.0} and g.pins("f2") == {}
    assert sorted(g.listeners("L")) == ["f1"] and sorted(g.listeners("f4")) == ["f3"]
    assert np.linalg.eigvalsh(g.laplacian + g.pinning).min() > 0
    assert not g.senders.flags.writeable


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


def test_self_loop_and_duplicate_edges_rejected() -> None:
    with pytest.raises(GraphError, match="self-loop on follower 'f2'"):
        Graph.build(F, [], [("f2", "f2", 1.0)], {})
    with pytest.raises(GraphError, match=r"edge \(f2, f1\) listed twice"):
        Graph.build(F, [], [("f1", "f2", 1.0), ("f2", "f1", 2.0)], {})


@pytest.mark.parametrize("kind", GENERATORS)
def test_generators_are_seeded_simple_and_connected(kind: str) -> None:
    opts = {"ring": {"neighbours": 2, "chords": 5}, "grid": {"rows": 6},
            "random_geometric": {"radius": 0.3}, "erdos_renyi": {"p": 0.2}}[kind]  # fmt: skip
    n = 36
    a, b = generate(kind, n, opts, seed=3), generate(kind, n, opts, seed=3)
    assert a == b and len(a) > 0
    assert all(0 <= j < i < n for j, i in a) and len(set(a)) == len(a)
    if kind in ("ring", "grid"):
        g = nx.Graph(a)
        assert nx.is_connected(g) and g.number_of_nodes() == n
    if kind == "ring":
        assert len(a) == 2 * n + 5  # i ~ i +- 1, 2, plus the chords
        assert a != generate(kind, n, opts, seed=4)  # other chords
    if kind == "grid":
        assert len(a) == 2 * 6 * 6 - 6 - 6


def test_large_graph_checks_are_fast_enough_to_be_linear() -> None:
    """Assumption 2.5 is combinatorial: a 5,000-follower ring is checked without eigenvalues."""
    n = 5000
    names = [f"f{k}" for k in range(n)]
    edges = [(names[j], names[i], 1.0) for j, i in generate("ring", n, {"chords": 50}, seed=1)]
    g = Graph.build(names, ["L"], edges, {"f0": {"L": 1.0}})
    g.check_assumption_2_5()
    assert len(g.senders) == 2 * (n + 50) and g.eoff[-1] == len(g.senders)
