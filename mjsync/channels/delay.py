"""Delayed channels: the receiver gets the sender's broadcast of tau_ji(t) seconds ago, read by
linear interpolation between the two broadcasts around t - tau (Assumption 4.6 of the seed).

    message_ji(t) = (1 - f) x_j(t_k0) + f x_j(t_k0 - dt),  t_k0 = t - floor(tau / dt) dt,
                    f = tau / dt - floor(tau / dt)

with dt the control period (broadcasts are made at every control step). A read never reaches
the future (tau >= 0 is checked when a scenario loads); older than the first broadcast (before
t = 0) it is the initial state, held. A delay within 1e-9 steps of a whole number of steps reads
that broadcast exactly, so tau = 0 is the ideal channel bit for bit. The message is stamped with
the time of the state it carries, t - tau.

Models: `constant` (tau), `jitter` (tau = alpha + beta rand(-1, 1), drawn anew every control
step from the link's seeded stream, the seed's Sec. 4.5), `expr` (tau(t) an expression in t).
Each has the receiver's delay estimate `estimate` (a number or an expression in t; unset: the
nominal delay tau, alpha, or tau(t)). Draws: (K, edges, 1) the delay of every step; params:
(edges, 1) the control period.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any, ClassVar, Literal

import numba
import numpy as np
from pydantic import Field, field_validator, model_validator

from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.expr import Expr, ExprError, VectorExpr
from mjsync.expr import parse as parse_expr
from mjsync.loop.abi import CHANNEL

TimeValue = float | str  # a number, or an expression in t (mjsync.expr)
EXACT = 1e-9  # delays this close to a whole number of steps read that step exactly


@functools.lru_cache(maxsize=256)
def time_expr(value: float | str) -> Expr:
    """A number or an expression in t, parsed once (raises ExprError)."""
    if isinstance(value, str):
        return parse_expr(value)
    return VectorExpr.from_strings([value]).exprs[0]


def values_at(value: float | str, t: np.ndarray) -> np.ndarray:
    """(len(t),) a number or an expression in t at times t (raises ExprError)."""
    if not isinstance(value, str):
        return np.full(len(t), float(value))
    return np.broadcast_to(time_expr(value).evaluate(np.asarray(t, float)), (len(t),)).copy()


def _time_value(v: Any) -> Any:
    if isinstance(v, bool):
        raise ValueError("must be a number or an expression in t")
    if isinstance(v, int | float):
        try:
            f = float(v)
        except OverflowError:
            raise ValueError("must be finite (too large for a float)") from None
        if not math.isfinite(f):
            raise ValueError(f"must be finite, got {v}")
        return f
    if isinstance(v, str):
        try:
            time_expr(v)
        except ExprError as e:
            raise ValueError(str(e)) from None
        return v
    raise ValueError("must be a number or an expression in t")


def check_delay(name: str, values: np.ndarray, t: np.ndarray) -> None:
    """ValueError unless values (n,) at times t are finite and >= 0 (naming the first t)."""
    bad = np.flatnonzero(~(values >= 0.0))
    if len(bad):
        k = bad[0]
        raise ValueError(f"{name} is {values[k]} at t = {t[k]:g} s: a delay must be >= 0")


@numba.njit(cache=True, inline="always")
def delayed_slots(tau, dt, head, count, size):
    """(newer slot, older slot, weight f of the older) of a read tau seconds back."""
    s = tau / dt
    j = math.floor(s)
    f = s - j
    if f >= 1.0 - EXACT:
        j += 1
        f = 0.0
    elif f <= EXACT:
        f = 0.0
    if j >= count - 1:  # older than the first broadcast: the initial state, held
        j = count - 1
        f = 0.0
    return (head - j) % size, (head - j - 1) % size, f


@numba.njit(cache=True, inline="always")
def read_delayed_edge(b, e, s, t, tau, dt, lo, hi, hist, head, count, out, out_t):
    """out[b, e, lo:hi] from sender s's history tau seconds back; out_t[b, e] = t - tau."""
    s0, s1, f = delayed_slots(tau, dt, head, count, hist.shape[2])
    if f == 0.0:
        for c in range(lo, hi):
            out[b, e, c] = hist[b, s, s0, c]
    else:
        for c in range(lo, hi):
            out[b, e, c] = (1.0 - f) * hist[b, s, s0, c] + f * hist[b, s, s1, c]
    out_t[b, e] = t - tau


@numba.njit(CHANNEL, cache=True)
def read_delayed(t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
                 out, out_t):  # fmt: skip
    """Every edge of the group read at its delay of this step, draws[k, g, 0]."""
    for b in range(out.shape[0]):
        for g in range(edges.shape[0]):
            e = edges[g]
            read_delayed_edge(b, e, senders[e], t, draws[k, g, 0], params[g, 0], lo, hi, hist,
                              head, count, out, out_t)  # fmt: skip


class DelaySpecBase(ChannelSpec):
    estimate: TimeValue | None = Field(
        None,
        description="tau_hat_ji (s), a number or an expression in t; unset: the nominal delay",
    )

    @field_validator("estimate", mode="before")
    @classmethod
    def _estimate(cls, v: Any) -> Any:
        return None if v is None else _time_value(v)


class ConstantSpec(DelaySpecBase):
    model: Literal["constant"] = "constant"
    tau: float = Field(ge=0, allow_inf_nan=False, description="the delay (s)")


class JitterSpec(DelaySpecBase):
    model: Literal["jitter"] = "jitter"
    alpha: float = Field(ge=0, allow_inf_nan=False, description="alpha_ji (s), Table 4-2")
    beta: float = Field(ge=0, allow_inf_nan=False, description="beta_ji (s), Table 4-2")

    @model_validator(mode="after")
    def _nonnegative(self) -> JitterSpec:
        if self.beta > self.alpha:
            raise ValueError(
                f"beta ({self.beta}) > alpha ({self.alpha}): alpha + beta rand(-1, 1) would be "
                "a negative delay"
            )
        return self


class ExprDelaySpec(DelaySpecBase):
    model: Literal["expr"] = "expr"
    tau: TimeValue = Field(description="tau_ji(t) (s), an expression in t")

    @field_validator("tau", mode="before")
    @classmethod
    def _tau(cls, v: Any) -> Any:
        return _time_value(v)


class DelayModel(ChannelModel):
    """Shared by the delayed models: one read kernel, the delay of each step as the draw."""

    kernel: ClassVar[object] = staticmethod(read_delayed)
    n_params: ClassVar[int] = 1
    n_draws: ClassVar[int] = 1

    @classmethod
    def nominal(cls, spec: Any) -> float | str:
        """The nominal delay (a number or an expression in t): the default estimate."""
        raise NotImplementedError

    @classmethod
    def delay_at(cls, spec: Any, rng: np.random.Generator, t: np.ndarray) -> np.ndarray:
        """(len(t),) one link's delay at the control steps t, drawing from its stream."""
        return values_at(cls.nominal(spec), t)

    @classmethod
    def estimate_at(cls, spec: Any, t: np.ndarray) -> np.ndarray:
        return values_at(cls.nominal(spec) if spec.estimate is None else spec.estimate, t)

    @classmethod
    def max_delay(cls, spec: Any, t: np.ndarray) -> float:
        return float(values_at(cls.nominal(spec), t).max(initial=0.0))

    @classmethod
    def check(cls, spec: Any, t: np.ndarray) -> None:
        try:
            check_delay("the delay", values_at(cls.nominal(spec), t), t)
            check_delay("the estimate", cls.estimate_at(spec, t), t)
        except ExprError as e:
            raise ValueError(str(e)) from None

    @classmethod
    def params(cls, specs: Sequence[ChannelSpec], dt_control: float) -> np.ndarray:
        return np.full((len(specs), 1), float(dt_control))

    @classmethod
    def draws(
        cls, specs: Sequence[ChannelSpec], rngs: Sequence[np.random.Generator], t: np.ndarray
    ) -> np.ndarray:
        out = np.zeros((len(t), len(specs), 1))
        for g, (spec, rng) in enumerate(zip(specs, rngs, strict=True)):
            out[:, g, 0] = cls.delay_at(spec, rng, t)
        return out

    @classmethod
    def delays(cls, draws: np.ndarray) -> np.ndarray:
        return draws[..., 0]


class Constant(DelayModel):
    name: ClassVar[str] = "constant"
    Spec: ClassVar[type[ChannelSpec]] = ConstantSpec
    description: ClassVar[str] = "a constant delay tau"

    @classmethod
    def example(cls) -> ChannelSpec:
        return ConstantSpec(tau=0.0125, estimate=0.011)

    @classmethod
    def nominal(cls, spec: Any) -> float | str:
        return spec.tau


class Jitter(DelayModel):
    name: ClassVar[str] = "jitter"
    Spec: ClassVar[type[ChannelSpec]] = JitterSpec
    description: ClassVar[str] = "alpha + beta rand(-1, 1), drawn anew every control step"

    @classmethod
    def example(cls) -> ChannelSpec:
        return JitterSpec(alpha=0.02, beta=0.005, estimate=0.018)

    @classmethod
    def nominal(cls, spec: Any) -> float | str:
        return spec.alpha

    @classmethod
    def delay_at(cls, spec: Any, rng: np.random.Generator, t: np.ndarray) -> np.ndarray:
        return spec.alpha + spec.beta * rng.uniform(-1.0, 1.0, len(t))

    @classmethod
    def max_delay(cls, spec: Any, t: np.ndarray) -> float:
        return spec.alpha + spec.beta


class ExprDelay(DelayModel):
    name: ClassVar[str] = "expr"
    Spec: ClassVar[type[ChannelSpec]] = ExprDelaySpec
    description: ClassVar[str] = "tau(t), an expression in t"

    @classmethod
    def example(cls) -> ChannelSpec:
        return ExprDelaySpec(tau="0.02 + 0.01*sin(3*t)", estimate=0.02)

    @classmethod
    def nominal(cls, spec: Any) -> float | str:
        return spec.tau
