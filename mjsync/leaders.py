"""Leader trajectories.

The leaders of the seed are virtual leaders: Chapter 2 (Sec. 2.4) drives the network with
q_L(t) = [2 sin 2t, cos 3t]. A scenario gives such a leader as one expression in t per
generalized coordinate (see :mod:`mjsync.expr`), e.g. ``["2*sin(2*t)", "cos(3*t)"]``. The
seed's Assumption 2.4 needs q_L in C^2 with bounded derivatives, and the controllers use
q_L, q_L' and q_L'' (the leader broadcasts {"q", "qd", "qdd"}), so the derivatives are exact
symbolic ones, built once when the trajectory is made, never finite differences. A leader
may also be given by its start and acceleration (Sec. 3.4): `mjsync.expr.integrate` turns
that into q_L(t) in closed form.
(``abs``, ``min``, ``max``, ``step`` and ``where`` are accepted by the expression language but
make q_L only piecewise smooth; its derivatives are then taken piecewise, ignoring the jumps.)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from mjsync.expr import VectorExpr

__all__ = ["ExprTrajectory", "LeaderState", "LeaderTrajectory"]


@dataclass(frozen=True, slots=True)
class LeaderState:
    """A leader's q_L, q_L' and q_L'' at one instant, each of shape (m,)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


@runtime_checkable
class LeaderTrajectory(Protocol):
    """What a leader trajectory offers: its dimension, its state at t, vectorized samples."""

    @property
    def dim(self) -> int: ...

    def state(self, t: float) -> LeaderState: ...

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


class ExprTrajectory:
    """A virtual leader q_L(t) given by one expression in t per coordinate."""

    __slots__ = ("expr",)

    def __init__(self, expr: VectorExpr) -> None:
        self.expr = expr

    @classmethod
    def from_strings(cls, texts: Sequence[str | float | int]) -> ExprTrajectory:
        """Build from expression texts (or numbers); see :meth:`VectorExpr.from_strings`."""
        return cls(VectorExpr.from_strings(texts))

    @property
    def dim(self) -> int:
        return self.expr.dim

    def state(self, t: float) -> LeaderState:
        """(q_L, q_L', q_L'') at time t (s), from one evaluation (the same bits as
        :meth:`sample` at t)."""
        q, qd, qdd = self.expr.sample(np.array([t], dtype=float))
        return LeaderState(q[0], qd[0], qdd[0])

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at every element of the 1-D array t, each of shape (len(t), dim)."""
        return self.expr.sample(t)

    def __repr__(self) -> str:
        return f"ExprTrajectory({list(self.expr.texts)!r})"
