"""Disturbance models: d_i(t), the generalized force of the seed's (2-2)
M q'' + C q' + F + G + d = u, as a function of time.

The built-in is `expr` (expressions in t, `scenario.DisturbanceSpec.expr`). A user's model is a
`DisturbanceModel` subclass named by `disturbance.<follower>.type: package.module:Class` or by
an entry point of the group "mjsync.disturbances", with its parameters in `params:`. It is
made by each run, per follower, from a fresh copy of that follower's seeded stream
("disturbance", follower), and asked for d at the physics steps in order, each step once: what
the loop applied is what the run records, however the run is chunked or its lanes stop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mjsync.expr import ExprError
from mjsync.plugins import Registry
from mjsync.rng import stream


class DisturbanceParams(BaseModel):
    """Base of a model's parameters: strict, finite, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class DisturbanceModel:
    """d(t) of one follower: subclasses set `name`, `Params`, `description` and `d`."""

    name: ClassVar[str]
    Params: ClassVar[type[DisturbanceParams]] = DisturbanceParams
    description: ClassVar[str] = ""

    def __init__(self, params: DisturbanceParams, m: int, rng: np.random.Generator) -> None:
        self.params, self.m, self.rng = params, m, rng
        self._table = np.zeros((0, m))  # d at physics steps 0 .. done - 1, as applied

    def d(self, t: np.ndarray) -> np.ndarray:
        """(len(t), m) the disturbance at times t (s, ascending, len(t) >= 1; each time is
        asked for once, after every earlier one)."""
        raise NotImplementedError

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """d(t), checked: ExprError if d raises, its shape is not (len(t), m) or a value is
        not finite."""
        t = np.asarray(t, dtype=float)
        if len(t) == 0:
            return np.zeros((0, self.m))
        try:
            out = np.asarray(self.d(t), dtype=float)
        except Exception as e:  # a user's code: whatever it raises is this run's failure
            raise ExprError(f"{self.name}: d(t) raised {type(e).__name__}: {e}") from None
        if out.shape != (len(t), self.m):
            raise ExprError(f"{self.name}: d(t) has shape {out.shape}, not ({len(t)}, {self.m})")
        bad = ~np.isfinite(out).all(axis=1)
        if bad.any():
            raise ExprError(f"{self.name}: d(t) is not finite at t = {t[np.argmax(bad)]:g}")
        return out

    def at_steps(self, j0: int, j1: int, dt: float) -> np.ndarray:
        """(j1 - j0, m) d at physics steps j0 .. j1-1 (t = j dt): steps asked for before are
        served as they were applied, the new ones computed in order."""
        done = len(self._table)
        if j1 > done:
            new = self.evaluate(np.arange(done, j1) * dt)
            self._table = np.concatenate([self._table, new])
        return self._table[j0:j1]


@dataclass(frozen=True)
class Source:
    """A follower's disturbance model as a scenario gives it; `make` builds the model a run
    uses, from a fresh copy of the follower's stream (so runs of one scenario draw alike)."""

    cls: type[DisturbanceModel]
    params: DisturbanceParams
    seed: int
    follower: str

    @property
    def texts(self) -> tuple[str, ...]:
        """The loop's key for sharing a disturbance's column: a model is the follower's own."""
        return ("model", self.cls.__qualname__, self.follower)

    def make(self, m: int) -> DisturbanceModel:
        return self.cls(self.params, m, stream(self.seed, "disturbance", self.follower))


class Expr(DisturbanceModel):
    """Marker of the built-in: the scenario's expressions (`mjsync.expr.VectorExpr`)."""

    name: ClassVar[str] = "expr"
    description: ClassVar[str] = (
        "d_i(t) as expressions in t; in a vehicle's body frame affine in its velocities, "
        "rand() allowed"
    )


def _has_d(cls: type) -> str | None:
    return None if cls.d is not DisturbanceModel.d else f"{cls.__qualname__} does not define d(t)"


# the built-in `expr`, installed entry points of "mjsync.disturbances", or package.module:Class
DISTURBANCES = Registry(
    "disturbance model", "mjsync.disturbances", DisturbanceModel, lambda: {"expr": Expr},
    required=("name",), check=_has_d,
)  # fmt: skip
