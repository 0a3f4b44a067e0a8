"""The network as edge arrays (the seed's Sec. 2.1 notation; jraph's senders / receivers).

Followers F = {0..N-1}, leaders L. A follower edge e carries sender j's broadcast to receiver i
with weight a_e = a_ij (edge (j, i) of the seed); a pin edge p carries leader l's broadcast to
follower i with weight b_p = b_il. Both edge lists are sorted by receiver, then sender, and
indexed by CSR offsets: the edges into follower i are eoff[i]:eoff[i+1] (pins: poff). Sums
over a follower's edges therefore run over its neighbours in ascending order, then its pins.

Assumption 2.5 (Chapter 2): the follower graph is undirected and connected and at least one
follower is pinned. With positive weights, L_F + B is then irreducibly diagonally dominant,
hence positive definite; the check is combinatorial (no eigenvalues: linear in the edges).

Generators (`generate`): ring (with neighbours up to distance k and seeded random chords), grid,
random geometric and Erdos-Renyi graphs from networkx, seeded by the scenario's stream.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np


class GraphError(ValueError):
    """The network violates an assumption the controller needs; `edge` the position of the
    edge at fault in the list given to `Graph.build`, when one is."""

    def __init__(self, reason: str, edge: int | None = None) -> None:
        super().__init__(reason)
        self.edge = edge


def _csr(receivers: np.ndarray, n: int) -> np.ndarray:
    off = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(receivers, minlength=n), out=off[1:])
    return off


def _readonly(*arrays: np.ndarray) -> None:
    for a in arrays:
        a.setflags(write=False)


@dataclass(frozen=True)
class Graph:
    followers: tuple[str, ...]
    leaders: tuple[str, ...]
    senders: np.ndarray  # (E,) int64, follower edges, sorted by (receiver, sender)
    receivers: np.ndarray  # (E,)
    a: np.ndarray  # (E,) float, a_ij
    pin_leaders: np.ndarray  # (P,) leader index of each pin edge, sorted by (receiver, leader)
    pin_receivers: np.ndarray  # (P,)
    b: np.ndarray  # (P,) b_il
    directed: bool = False

    @classmethod
    def build(
        cls,
        followers: Iterable[str],
        leaders: Iterable[str],
        edges: Iterable[tuple[str, str, float]],
        pins: Mapping[str, Mapping[str, float]],
        directed: bool = False,
    ) -> Graph:
        """Edges (j, i, a): i hears j with weight a (both ways unless `directed`)."""
        fol, lea = tuple(followers), tuple(leaders)
        fi = {n: k for k, n in enumerate(fol)}
        li = {n: k for k, n in enumerate(lea)}
        w: dict[tuple[int, int], float] = {}  # (receiver, sender) -> a
        for k, (j, i, a) in enumerate(edges):
            if i == j:
                raise GraphError(f"self-loop on follower '{i}'", k)
            pairs = [(fi[i], fi[j])] if directed else [(fi[i], fi[j]), (fi[j], fi[i])]
            for key in pairs:
                if key in w:
                    raise GraphError(f"edge ({j}, {i}) listed twice", k)
                w[key] = float(a)
        keys = sorted(w)
        recv = np.array([r for r, _ in keys], dtype=np.int64)
        send = np.array([s for _, s in keys], dtype=np.int64)
        a = np.array([w[k] for k in keys], dtype=float)
        pk = sorted((fi[i], li[ld], float(b)) for i, row in pins.items() for ld, b in row.items())
        p_recv = np.array([r for r, _, _ in pk], dtype=np.int64)
        p_lead = np.array([ld for _, ld, _ in pk], dtype=np.int64)
        b = np.array([v for _, _, v in pk], dtype=float)
        _readonly(recv, send, a, p_recv, p_lead, b)
        return cls(fol, lea, send, recv, a, p_lead, p_recv, b, directed)

    # -- arrays the loop uses ----------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.followers)

    @cached_property
    def eoff(self) -> np.ndarray:
        """(N + 1,) CSR offsets of the follower edges by receiver."""
        return _csr(self.receivers, self.n)

    @cached_property
    def poff(self) -> np.ndarray:
        """(N + 1,) CSR offsets of the pin edges by receiver."""
        return _csr(self.pin_receivers, self.n)

    # -- views by name -------------------------------------------------------------------
    def index(self, name: str) -> int:
        return self._index[name]

    @cached_property
    def _index(self) -> dict[str, int]:
        return {n: k for k, n in enumerate(self.followers)}

    def neighbours(self, i: str) -> dict[str, float]:
        """{j: a_ij} for the followers j that i hears, ascending."""
        k = self.index(i)
        lo, hi = self.eoff[k], self.eoff[k + 1]
        return {
            self.followers[s]: float(a)
            for s, a in zip(self.senders[lo:hi], self.a[lo:hi], strict=True)
        }

    def pins(self, i: str) -> dict[str, float]:
        """{l: b_il} for the leaders pinned to follower i."""
        k = self.index(i)
        lo, hi = self.poff[k], self.poff[k + 1]
        return {
            self.leaders[p]: float(b)
            for p, b in zip(self.pin_leaders[lo:hi], self.b[lo:hi], strict=True)
        }

    def listeners(self, sender: str) -> list[str]:
        """Followers that receive `sender`'s broadcast (sender a follower or a leader)."""
        if sender in self.leaders:
            recv = self.pin_receivers[self.pin_leaders == self.leaders.index(sender)]
        else:
            recv = self.receivers[self.senders == self.index(sender)]
        return [self.followers[k] for k in recv]

    @property
    def laplacian(self) -> np.ndarray:
        """L_F = D - A, dense (N, N): for small networks and analysis."""
        A = np.zeros((self.n, self.n))
        A[self.receivers, self.senders] = self.a
        return np.diag(A.sum(axis=1)) - A

    @property
    def pinning(self) -> np.ndarray:
        """diag(sum_l b_il), dense (N, N): the seed's B for one leader."""
        d = np.zeros(self.n)
        np.add.at(d, self.pin_receivers, self.b)
        return np.diag(d)

    def links(self) -> list[tuple[str, str]]:
        """(sender, receiver) of every directed follower edge, in edge order."""
        return [
            (self.followers[s], self.followers[r])
            for s, r in zip(self.senders, self.receivers, strict=True)
        ]

    def follower_edges(self) -> list[tuple[str, str]]:
        """Each undirected edge once (or each directed edge (j, i))."""
        links = self.links()
        if self.directed:
            return links
        pairs = zip(links, self.receivers, self.senders, strict=True)
        return [link for link, r, s in pairs if r < s]

    def pin_edges(self) -> list[tuple[str, str]]:
        """(leader, follower) of every pin edge, in edge order."""
        return [
            (self.leaders[ld], self.followers[r])
            for r, ld in zip(self.pin_receivers, self.pin_leaders, strict=True)
        ]

    def components(self) -> list[list[str]]:
        g = nx.Graph()
        g.add_nodes_from(range(self.n))
        g.add_edges_from(zip(self.senders.tolist(), self.receivers.tolist(), strict=True))
        comps = sorted((sorted(c) for c in nx.connected_components(g)), key=lambda c: c[0])
        return [[self.followers[k] for k in c] for c in comps]

    def check_assumption_2_5(self) -> None:
        """Raise GraphError unless the follower graph is undirected and connected and at least
        one follower is pinned (then L_F + B is positive definite; module docstring)."""
        fwd = set(zip(self.receivers.tolist(), self.senders.tolist(), self.a.tolist(), strict=True))
        asym = sorted({(min(r, s), max(r, s)) for r, s, a in fwd if (s, r, a) not in fwd})
        if asym:
            pairs = ", ".join(f"({self.followers[i]}, {self.followers[j]})" for i, j in asym[:5])
            more = f" and {len(asym) - 5} more" if len(asym) > 5 else ""
            raise GraphError(
                f"follower graph must be undirected (a_ij = a_ji); differs for {pairs}{more}"
            )
        comps = self.components()
        if len(comps) > 1:
            raise GraphError(f"follower graph is not connected: components {_show(comps)}")
        if not len(self.b):
            shown = ", ".join(self.followers[:8]) + (", ..." if self.n > 8 else "")
            raise GraphError(
                f"no follower is pinned to a leader: at least one follower must hear the leader "
                f"(followers: {shown})"
            )

    def containment_equilibrium(self, q_leaders: np.ndarray) -> np.ndarray:
        """q* (..., N, m) = (L_F + B)^-1 W q_L for leaders' q_L (..., L, m): where E_1 = 0 in
        the seed's (3-4), W the pin weights (N, L)."""
        n = len(self.followers)
        A = np.zeros((n, n))
        np.add.at(A, (self.receivers, self.senders), -self.a)
        np.add.at(A, (self.receivers, self.receivers), self.a)
        np.add.at(A, (self.pin_receivers, self.pin_receivers), self.b)
        W = np.zeros((n, len(self.leaders)))
        np.add.at(W, (self.pin_receivers, self.pin_leaders), self.b)
        return np.linalg.solve(A, W) @ q_leaders

    def check_assumption_3_5(self) -> None:
        """Raise GraphError unless the follower graph is undirected and a leader reaches every
        follower (the seed's Assumption 3.5: each connected component holds a pinned follower;
        then L_F + B is positive definite). The error names a follower no leader reaches."""
        fwd = set(zip(self.receivers.tolist(), self.senders.tolist(), self.a.tolist(), strict=True))
        if any((s, r, a) not in fwd for r, s, a in fwd):
            raise GraphError("follower graph must be undirected (a_ij = a_ji)")
        pinned = {self.followers[r] for r in self.pin_receivers.tolist()}
        for comp in self.components():
            if not pinned.intersection(comp):
                raise GraphError(
                    f"no leader reaches follower '{comp[0]}': its component {_show([comp])} "
                    "has no pin (Assumption 3.5)"
                )

    def check_assumption_5_1(self, a: np.ndarray | None = None) -> None:
        """Raise GraphError unless the follower graph of the edges with a_ij > 0 (`a` (E,), the
        graph's own weights when None) is strongly connected and a follower is pinned (the
        seed's Assumption 5.1). The error names the strongly connected components and the
        followers no leader reaches."""
        w = self.a if a is None else np.asarray(a)
        on = w > 0
        g = nx.DiGraph()
        g.add_nodes_from(range(self.n))
        g.add_edges_from(zip(self.senders[on].tolist(), self.receivers[on].tolist(), strict=True))
        if not len(self.b):
            raise GraphError("no follower is pinned to a leader (Assumption 5.1)")
        if self.n and not nx.is_strongly_connected(g):
            comps = sorted(sorted(c) for c in nx.strongly_connected_components(g))
            pinned = self.pin_receivers.tolist()
            reached = set().union(*(nx.descendants(g, r) | {r} for r in pinned))
            lost = [self.followers[k] for k in range(self.n) if k not in reached]
            tail = f"; no leader reaches {', '.join(lost)}" if lost else "; a leader reaches all"
            raise GraphError(
                "follower graph is not strongly connected: components "
                f"{_show([[self.followers[k] for k in c] for c in comps])}{tail} "
                "(Assumption 5.1)"
            )


def _show(comps: list[list[str]], limit: int = 4) -> str:
    def one(c: list[str]) -> str:
        return "{" + ", ".join(c[:6]) + (f", ... ({len(c)})" if len(c) > 6 else "") + "}"

    out = " | ".join(one(c) for c in comps[:limit])
    return out + (f" | ... ({len(comps)} components)" if len(comps) > limit else "")


# --------------------------------------------------------------------------- generators
GENERATORS = ("ring", "grid", "random_geometric", "erdos_renyi")


def generate(kind: str, n: int, options: Mapping[str, float], seed: int) -> list[tuple[int, int]]:
    """Undirected edges (j, i), j < i, of n followers (0-based) from a named generator.

    ring: i ~ i +- 1..`neighbours` (mod n), plus `chords` random chords;
    grid: `rows` x (n / rows), row-major; random_geometric: points in the unit square, an edge
    when closer than `radius`; erdos_renyi: each pair with probability `p`."""
    rng = np.random.default_rng(seed)
    if kind == "ring":
        k = int(options.get("neighbours", 1))
        g = nx.circulant_graph(n, list(range(1, k + 1))) if n > 2 else nx.path_graph(n)
        chords = int(options.get("chords", 0))
        have = {tuple(sorted(e)) for e in g.edges}
        while chords > 0 and len(have) < n * (n - 1) // 2:
            i, j = (int(v) for v in rng.choice(n, size=2, replace=False))
            e = (min(i, j), max(i, j))
            if e not in have:
                have.add(e)
                g.add_edge(*e)
                chords -= 1
    elif kind == "grid":
        rows = int(options["rows"])
        g = nx.convert_node_labels_to_integers(nx.grid_2d_graph(rows, n // rows), ordering="sorted")
    elif kind == "random_geometric":
        g = nx.random_geometric_graph(n, float(options["radius"]), seed=int(rng.integers(2**31)))
    elif kind == "erdos_renyi":
        g = nx.fast_gnp_random_graph(n, float(options["p"]), seed=int(rng.integers(2**31)))
    else:
        raise GraphError(f"unknown generator '{kind}' (known: {', '.join(GENERATORS)})")
    return sorted((min(u, v), max(u, v)) for u, v in g.edges)
