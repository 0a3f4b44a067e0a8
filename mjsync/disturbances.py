"""Disturbance models: d_i(t), the generalized force of the seed's (2-2)
M q'' + C q' + F + G + d = u, as a function of time.

The built-in is `expr` (expressions in t, `scenario.DisturbanceSpec.expr`). A user's model is a
`DisturbanceModel` subclass named by `disturbance.<follower>.type: package.module:Class` or by
an entry point of the group "mjsync.disturbances", with its parameters in `params:`. It is
made once per follower with that follower's seeded stream ("disturbance", follower) and
evaluated on whole time tables (the loop applies d at every physics step, as for `expr`).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mjsync.expr import ExprError
from mjsync.plugins import Registry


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
        self.texts = (type(self).__qualname__, id(self))  # the loop's key: not shared

    def d(self, t: np.ndarray) -> np.ndarray:
        """(len(t), m) the disturbance at times t (s, ascending; the loop asks for each
        stretch of time once, in order)."""
        raise NotImplementedError

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """d(t), checked: ExprError if its shape is not (len(t), m) or a value not finite."""
        out = np.asarray(self.d(np.asarray(t, dtype=float)), dtype=float)
        if out.shape != (len(t), self.m):
            raise ExprError(f"{self.name}: d(t) has shape {out.shape}, not ({len(t)}, {self.m})")
        bad = ~np.isfinite(out).all(axis=1)
        if bad.any():
            raise ExprError(f"{self.name}: d(t) is not finite at t = {t[np.argmax(bad)]:g}")
        return out


class Expr(DisturbanceModel):
    """Marker of the built-in: the scenario's expressions (`mjsync.expr.VectorExpr`)."""

    name: ClassVar[str] = "expr"
    description: ClassVar[str] = (
        "d_i(t) as expressions in t; in a vehicle's body frame affine in its velocities, "
        "rand() allowed"
    )


# the built-in `expr`, installed entry points of "mjsync.disturbances", or package.module:Class
DISTURBANCES = Registry(
    "disturbance model", "mjsync.disturbances", DisturbanceModel, lambda: {"expr": Expr}
)
