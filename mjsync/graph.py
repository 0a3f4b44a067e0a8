"""Network graph of followers and leaders (the seed's Sec. 2.1 notation).

Followers F = {1..n}, leaders L. `A[i, j] = a_ij > 0` when follower i receives follower j's
information (edge (j, i) of the seed), `B[i, l] = b_il > 0` when follower i is pinned to leader
l. For one leader the seed's pinning matrix is B = diag(b_i) with b_i = B[i, 0]. The follower
Laplacian is L_F = D - A with D = diag(sum_j a_ij).

Assumption 2.5 (Chapter 2): the follower graph is undirected and connected and at least one
follower is connected to the leader; then L_F + B is symmetric positive definite.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np


class GraphError(ValueError):
    """The network violates an assumption the controller needs."""


@dataclass(frozen=True)
class Graph:
    followers: tuple[str, ...]
    leaders: tuple[str, ...]
    A: np.ndarray  # (n, n) a_ij: i hears j
    B: np.ndarray  # (n, n_leaders) b_il: i pinned to l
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
        A = np.zeros((len(fol), len(fol)))
        for j, i, w in edges:
            if i == j:
                raise GraphError(f"self-loop on follower '{i}'")
            A[fi[i], fi[j]] = w
            if not directed:
                A[fi[j], fi[i]] = w
        B = np.zeros((len(fol), len(lea)))
        for i, row in pins.items():
            for leader, w in row.items():
                B[fi[i], li[leader]] = w
        A.setflags(write=False)
        B.setflags(write=False)
        return cls(fol, lea, A, B, directed)

    def index(self, name: str) -> int:
        return self.followers.index(name)

    def neighbours(self, i: str) -> dict[str, float]:
        """{j: a_ij} for the followers j that i hears."""
        row = self.A[self.index(i)]
        return {self.followers[j]: float(row[j]) for j in np.flatnonzero(row)}

    def pins(self, i: str) -> dict[str, float]:
        """{l: b_il} for the leaders pinned to follower i."""
        row = self.B[self.index(i)]
        return {self.leaders[k]: float(row[k]) for k in np.flatnonzero(row)}

    def listeners(self, sender: str) -> list[str]:
        """Followers that receive `sender`'s broadcast (sender a follower or a leader)."""
        if sender in self.leaders:
            col = self.B[:, self.leaders.index(sender)]
        else:
            col = self.A[:, self.index(sender)]
        return [self.followers[k] for k in np.flatnonzero(col)]

    @cached_property
    def laplacian(self) -> np.ndarray:
        return np.diag(self.A.sum(axis=1)) - self.A

    @cached_property
    def pinning(self) -> np.ndarray:
        """diag(sum_l b_il): the seed's B for one leader."""
        return np.diag(self.B.sum(axis=1))

    def follower_edges(self) -> list[tuple[str, str]]:
        """Each undirected edge once (or each directed edge (j, i))."""
        out = []
        for i, j in zip(*np.nonzero(self.A), strict=True):
            if self.directed or i < j:
                out.append((self.followers[j], self.followers[i]))
        return out

    def pin_edges(self) -> list[tuple[str, str]]:
        return [
            (self.leaders[k], self.followers[i]) for i, k in zip(*np.nonzero(self.B), strict=True)
        ]

    def components(self) -> list[list[str]]:
        g = nx.Graph()
        g.add_nodes_from(self.followers)
        g.add_edges_from(self.follower_edges())
        return [sorted(c, key=self.followers.index) for c in nx.connected_components(g)]

    def check_assumption_2_5(self) -> None:
        """Raise GraphError unless the follower graph is undirected and connected, at least one
        follower is pinned, and L_F + B is positive definite (Assumption 2.5)."""
        asym = [
            (self.followers[i], self.followers[j])
            for i, j in zip(*np.nonzero(self.A != self.A.T), strict=True)
            if i < j
        ]
        if asym:
            pairs = ", ".join(f"({a}, {b})" for a, b in asym)
            raise GraphError(
                f"follower graph must be undirected (a_ij = a_ji); differs for {pairs}"
            )
        comps = self.components()
        if len(comps) > 1:
            parts = " | ".join("{" + ", ".join(c) + "}" for c in comps)
            raise GraphError(f"follower graph is not connected: components {parts}")
        if not self.B.any():
            raise GraphError(
                "no follower is pinned to a leader: at least one follower must hear the leader "
                f"(followers: {', '.join(self.followers)})"
            )
        lb = self.laplacian + self.pinning
        lam = float(np.linalg.eigvalsh(lb).min())
        if lam <= 0:
            raise GraphError(f"L_F + B is not positive definite (smallest eigenvalue {lam:.3g})")
