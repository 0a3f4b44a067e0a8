"""Physical actuators and sensors of the agents: what the scenario's `actuators:` and `sensors:`
say, resolved to one row per follower and coordinate (N followers, m coordinates).

Actuators (`ActuatorSpec`). `ideal`, the default: ctrl is the generalized force itself, as in
the seed. `motor`: a MuJoCo actuator with first-order dynamics on the plant's coordinate,

    tau f' = u - f,        f the force the joint receives, u what the controller commands,

realized as `dyntype="filterexact"` (the exact discretization of the lag, so the force at every
physics step is the continuous solution's; `filter`'s explicit Euler step is 1 % off at a 20 ms
lag and 1 ms steps), `dynprm[0] = tau` (or tau = 1 / (2 pi bandwidth)); `forcerange` = +-force
limit (MuJoCo clips the force); a rate limit |f'| <= r applied by the hook
`mjsync.loop.actuation.RateLimit` (it shapes ctrl before every physics step).

Sensors (`SensorSpec`). What each agent reads of its own q and q' (and so uses and broadcasts):
white noise (seeded, one draw per control step), then quantization of q to a resolution (an
encoder of n counts per revolution: 2 pi / n rad), and optionally its velocity as the finite
difference of the quantized q over the control period instead of the measured q'. The ideal
sensor, the default, is the true state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ActuatorSpec(_Strict):
    type: Literal["ideal", "motor"] = Field(
        "ideal", description="ideal: ctrl is the generalized force; motor: a first-order lag"
    )
    time_constant: Positive | list[Positive] | None = Field(
        None, description="s, tau of tau f' = u - f (one, or one per coordinate)"
    )
    bandwidth_hz: Positive | list[Positive] | None = Field(
        None, description="Hz, the lag's corner frequency instead: tau = 1 / (2 pi bandwidth)"
    )
    force_limit: Positive | list[Positive] | None = Field(
        None, description="|f| at most this (N or N m; MuJoCo's forcerange)"
    )
    rate_limit: Positive | list[Positive] | None = Field(
        None, description="|f'| at most this (N/s or N m/s)"
    )

    @model_validator(mode="after")
    def _consistent(self) -> ActuatorSpec:
        given = [k for k in ("time_constant", "bandwidth_hz", "force_limit", "rate_limit")
                 if getattr(self, k) is not None]  # fmt: skip
        if self.type == "ideal" and given:
            raise ValueError(f"an ideal actuator takes no {given[0]} (type: motor does)")
        if self.type == "motor" and (self.time_constant is None) == (self.bandwidth_hz is None):
            raise ValueError("a motor takes one of time_constant and bandwidth_hz")
        return self


class SensorSpec(_Strict):
    noise_q: NonNegative | list[NonNegative] = Field(
        0.0, description="standard deviation of the white noise on q (rad or m)"
    )
    noise_qd: NonNegative | list[NonNegative] = Field(
        0.0, description="standard deviation of the white noise on q' (rad/s or m/s)"
    )
    resolution: Positive | list[Positive] | None = Field(
        None, description="q is read as floor(q / resolution) * resolution (rad or m)"
    )
    counts_per_rev: int | None = Field(
        None, ge=1, le=2**40, description="an encoder: resolution = 2 pi / counts (rad)"
    )
    velocity: Literal["measured", "difference"] = Field(
        "measured",
        description="difference: q' is (q_k - q_k-1) / the control period of the "
        "quantized q (0 at the first step)",
    )

    @model_validator(mode="after")
    def _consistent(self) -> SensorSpec:
        if self.resolution is not None and self.counts_per_rev is not None:
            raise ValueError("give resolution or counts_per_rev, not both")
        return self


def _per_coord(value: float | list[float] | None, m: int, what: str, default: float) -> np.ndarray:
    if value is None:
        return np.full(m, default)
    if isinstance(value, list):
        if len(value) != m:
            raise ValueError(f"{what}: {len(value)} values for {m} coordinates")
        return np.array(value, float)
    return np.full(m, float(value))


def _columns(rows: list[tuple[np.ndarray, ...]], m: int, k: int) -> list[np.ndarray]:
    """k arrays (N, m) from N rows of k per-coordinate vectors (m,)."""
    return [np.array([r[j] for r in rows]).reshape(len(rows), m) for j in range(k)]


@dataclass(frozen=True)
class Actuation:
    """Per follower and coordinate (N, m): the lag tau (s; 0: ideal), the force limit and the
    rate limit (inf: none)."""

    tau: np.ndarray
    force_limit: np.ndarray
    rate_limit: np.ndarray

    @classmethod
    def of(cls, specs: list[ActuatorSpec | None], m: int) -> Actuation:
        """One spec per follower (None: ideal); ValueError naming the field that does not fit."""
        rows = []
        for s in specs:
            if s is None or s.type == "ideal":
                rows.append((np.zeros(m), np.full(m, math.inf), np.full(m, math.inf)))
                continue
            tau = (
                _per_coord(s.time_constant, m, "time_constant", 0.0)
                if s.time_constant is not None
                else 1.0 / (2 * math.pi * _per_coord(s.bandwidth_hz, m, "bandwidth_hz", 1.0))
            )
            rows.append((tau, _per_coord(s.force_limit, m, "force_limit", math.inf),
                         _per_coord(s.rate_limit, m, "rate_limit", math.inf)))  # fmt: skip
        return cls(*_columns(rows, m, 3))

    @property
    def ideal(self) -> bool:
        return not np.any(self.tau > 0)

    @property
    def rate_limited(self) -> bool:
        return bool(np.any(np.isfinite(self.rate_limit)))

    def apply(self, spec: mujoco.MjSpec, actuators: list[list[str]]) -> None:
        """Make actuators[i][c] (full names in `spec`) agent i's motor on coordinate c."""
        for i, names in enumerate(actuators):
            for c, name in enumerate(names):
                if self.tau[i, c] <= 0:
                    continue
                a = spec.actuator(name)
                a.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
                a.dynprm = [self.tau[i, c]] + [0.0] * (len(a.dynprm) - 1)
                if math.isfinite(self.force_limit[i, c]):
                    lim = self.force_limit[i, c]
                    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                    a.forcerange = [-lim, lim]


@dataclass(frozen=True)
class Sensing:
    """Per follower and coordinate (N, m): noise standard deviations of q and q', the
    resolution of q (0: none), 1 where q' is the difference of the quantized q."""

    noise_q: np.ndarray
    noise_qd: np.ndarray
    resolution: np.ndarray
    difference: np.ndarray

    @classmethod
    def of(cls, specs: list[SensorSpec | None], m: int) -> Sensing:
        rows = []
        for s in specs:
            s = s or SensorSpec()
            res = (
                np.full(m, 2 * math.pi / s.counts_per_rev)
                if s.counts_per_rev is not None
                else _per_coord(s.resolution, m, "resolution", 0.0)
            )
            diff = np.full(m, 1.0 if s.velocity == "difference" else 0.0)
            rows.append((_per_coord(s.noise_q, m, "noise_q", 0.0),
                         _per_coord(s.noise_qd, m, "noise_qd", 0.0), res, diff))  # fmt: skip
        return cls(*_columns(rows, m, 4))

    @property
    def noisy(self) -> bool:
        return bool(np.any(self.noise_q > 0) or np.any(self.noise_qd > 0))

    @property
    def shaped(self) -> bool:
        """Whether q is quantized or q' differenced anywhere (the kernel's `measure` step)."""
        return bool(np.any(self.resolution > 0) or np.any(self.difference > 0))

    def table(self) -> np.ndarray:
        """(N, 2m) [resolution | difference] as the kernel's `measure` reads it."""
        return np.ascontiguousarray(np.concatenate([self.resolution, self.difference], axis=1))

    def noise(self, rngs: list[np.random.Generator], n: int) -> np.ndarray:
        """(n, N, 2m) the white noise on [q | q'] at control steps 0..n-1, follower i's from
        rngs[i] (q' noise drawn after q's, each a standard normal scaled)."""
        N, m = self.noise_q.shape
        out = np.zeros((n, N, 2 * m))
        for i, rng in enumerate(rngs):
            z = rng.standard_normal((n, 2 * m))
            out[:, i] = z * np.concatenate([self.noise_q[i], self.noise_qd[i]])
        return out
