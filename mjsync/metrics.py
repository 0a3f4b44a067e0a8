"""Metrics of a run and the pass/fail checks on them.

    J                     sum_i sum_j rms_[t1,t2](q_L,j - q_i,j)     the seed's (2-37), [2, 10] s
    max_u_norm            max_{t in [t1,t2]} max_i ||u_i(t)||          Table 2-2, [0.2, 10] s
    max_abs_u             per coordinate: max_{t, i} |u_i,j(t)|        the effort bound of Sec. 2.4
    final_tracking_error  max_{t in [t1,t2]} max_i ||q_L - q_i||       the last second by default

All are computed on the control-step samples (the sampled trajectory of the seed). Windows are
closed intervals. A metric whose window holds no sample (a run that diverged earlier) is NaN,
written as null in metrics.json, and fails every check on it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from mjsync.runner import Result
from mjsync.scenario import CheckSpec

WINDOW_EPS = 1e-9


def window_mask(t: np.ndarray, window: tuple[float, float]) -> np.ndarray:
    return (t >= window[0] - WINDOW_EPS) & (t <= window[1] + WINDOW_EPS)


def J(result: Result, window: tuple[float, float]) -> float:
    e = result.error[window_mask(result.t, window)]
    if len(e) == 0:
        return math.nan
    return float(np.sqrt(np.mean(e**2, axis=0)).sum())


def max_u_norm(result: Result, window: tuple[float, float]) -> float:
    u = result.u[window_mask(result.t, window)]
    return float(np.linalg.norm(u, axis=2).max()) if len(u) else math.nan


def max_abs_u(result: Result, window: tuple[float, float]) -> list[float]:
    u = result.u[window_mask(result.t, window)]
    if len(u) == 0:
        return [math.nan] * result.u.shape[2]
    return [float(v) for v in np.abs(u).max(axis=(0, 1))]


def final_tracking_error(result: Result, window: tuple[float, float]) -> float:
    e = result.error[window_mask(result.t, window)]
    return float(np.linalg.norm(e, axis=2).max()) if len(e) else math.nan


METRICS = {
    "J": J,
    "max_u_norm": max_u_norm,
    "max_abs_u": max_abs_u,
    "final_tracking_error": final_tracking_error,
}


def compute(result: Result, windows: Mapping[str, tuple[float, float]]) -> dict[str, object]:
    return {name: fn(result, windows[name]) for name, fn in METRICS.items()}


@dataclass(frozen=True)
class CheckResult:
    name: str
    value: float | list[float]
    bound: str
    passed: bool

    def as_dict(self) -> dict[str, object]:
        return {"name": self.name, "value": self.value, "bound": self.bound, "passed": self.passed}


def _within(v: float, lo: float | None, hi: float | None) -> bool:
    if not math.isfinite(v):
        return False
    return (lo is None or v >= lo) and (hi is None or v <= hi)


def evaluate(check: CheckSpec, values: Mapping[str, object]) -> CheckResult:
    v = values[check.metric]
    vec = list(v) if isinstance(v, list) else [v]

    def per(b: float | list[float] | None) -> list[float | None]:
        if b is None:
            return [None] * len(vec)
        return list(b) if isinstance(b, list) else [b] * len(vec)

    lo, hi = per(check.min), per(check.max)
    passed = all(_within(float(x), a, b) for x, a, b in zip(vec, lo, hi, strict=True))
    parts = []
    if check.min is not None:
        parts.append(f">= {check.min}")
    if check.max is not None:
        parts.append(f"<= {check.max}")
    return CheckResult(check.metric, v, " and ".join(parts), passed)
