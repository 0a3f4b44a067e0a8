"""Numbers a report states about runs: chattering of an effort, residual and settling of a
tracking error, rankings. Plain functions of arrays (no files, no plotting), so tests can check
each one on its own and on synthetic signals.

Signals are sampled at the control steps: `t` has shape (N,), a signal `x` has shape (N, ...)
with time along axis 0; a measure returns one value per remaining index (per agent and
coordinate for an effort `u` of shape (N, n_agents, m)).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np

from mjsync.metrics import window_mask

DEFAULT_CUTOFF_HZ = 25.0


def _windowed(
    t: np.ndarray, x: np.ndarray, window: tuple[float, float] | None
) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if window is not None:
        m = window_mask(t, window)
        t, x = t[m], x[m]
    return t, x


def _sample_period(t: np.ndarray) -> float:
    if len(t) < 2:
        raise ValueError("need at least two samples")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=1e-12):
        raise ValueError("samples are not evenly spaced")
    return float(dt[0])


def hf_power_fraction(
    t: np.ndarray,
    x: np.ndarray,
    cutoff_hz: float = DEFAULT_CUTOFF_HZ,
    window: tuple[float, float] | None = None,
) -> np.ndarray:
    """The fraction of a signal's power above `cutoff_hz`, per channel, in [0, 1].

    The chattering measure of the reports: the samples in `window` (closed, seconds; all when
    None), their mean removed, tapered by a Hann window (so that the jump between the window's
    ends does not leak into the high frequencies), and their periodogram split at `cutoff_hz`.
    A sine well below the cutoff gives ~0, a square wave at or above it, or sample-to-sample
    switching (sliding mode), gives close to 1. A constant channel (no power) gives 0.
    """
    t, x = _windowed(t, x, window)
    dt = _sample_period(t)
    y = x - x.mean(axis=0)
    taper = np.hanning(len(y)).reshape((-1,) + (1,) * (y.ndim - 1))
    power = np.abs(np.fft.rfft(y * taper, axis=0)) ** 2
    f = np.fft.rfftfreq(len(y), dt)
    total = power.sum(axis=0)
    high = power[f > cutoff_hz].sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(total > 0, high / np.where(total > 0, total, 1.0), 0.0)
    return frac


def hf_rms(
    t: np.ndarray,
    x: np.ndarray,
    cutoff_hz: float = DEFAULT_CUTOFF_HZ,
    window: tuple[float, float] | None = None,
) -> np.ndarray:
    """The RMS amplitude of a signal's content above `cutoff_hz`, per channel, in the signal's
    unit: sqrt(hf_power_fraction * variance) over the same samples. It tells how large the
    chattering is where `hf_power_fraction` tells how much of the signal it is."""
    _, xw = _windowed(t, x, window)
    var = xw.var(axis=0)
    return np.sqrt(hf_power_fraction(t, x, cutoff_hz, window) * var)


def increment_sign_changes_per_s(
    t: np.ndarray, x: np.ndarray, window: tuple[float, float] | None = None
) -> np.ndarray:
    """How often per second the increment x[k+1] - x[k] changes sign, per channel.

    Amplitude-blind: any ripple at the sample rate counts as much as a switching of hundreds of
    N m (see `hf_rms` for the size). Zero increments are skipped. At most 1/dt per second.
    """
    t, x = _windowed(t, x, window)
    if len(t) < 3:
        return np.zeros(x.shape[1:])
    s = np.sign(np.diff(x, axis=0))
    flat = s.reshape(len(s), -1)
    out = np.zeros(flat.shape[1])
    for c in range(flat.shape[1]):
        nz = flat[:, c][flat[:, c] != 0]
        out[c] = np.count_nonzero(nz[1:] != nz[:-1])
    return out.reshape(x.shape[1:]) / (t[-1] - t[0])


def error_norm(e: np.ndarray) -> np.ndarray:
    """||q_L - q_i|| per sample and agent, (N, n_agents), from an error (N, n_agents, m)."""
    return np.linalg.norm(np.asarray(e, dtype=float), axis=-1)


def rms_error_norm(t: np.ndarray, e: np.ndarray, window: tuple[float, float]) -> float:
    """sqrt of the mean over the samples in `window` and over the agents of ||q_L - q_i||^2
    (rad): the residual tracking error as one number. NaN when the window holds no sample."""
    _, ew = _windowed(t, e, window)
    if len(ew) == 0:
        return math.nan
    return float(np.sqrt(np.mean(error_norm(ew) ** 2)))


def settling_time(t: np.ndarray, e: np.ndarray, tol: float) -> float:
    """The first time after which max_i ||q_L - q_i|| stays <= tol up to the last sample; NaN
    when the last sample is above tol (never settled in the run)."""
    t = np.asarray(t, dtype=float)
    worst = error_norm(e).max(axis=1)
    above = np.nonzero(worst > tol)[0]
    if len(above) == 0:
        return float(t[0])
    k = above[-1] + 1
    return float(t[k]) if k < len(t) else math.nan


def ranking(values: Mapping[str, float]) -> list[str]:
    """Keys from the least value to the largest (NaN last; ties keep the mapping's order)."""
    order = list(values)
    return sorted(
        order, key=lambda k: (math.isnan(values[k]), values[k] if not math.isnan(values[k]) else 0)
    )


def discordant_pairs(a: Sequence[str], b: Sequence[str]) -> list[tuple[str, str]]:
    """The pairs (x, y), x before y in ranking `a`, that ranking `b` puts the other way round
    (both rankings of the same keys). Empty when they agree."""
    pos = {k: i for i, k in enumerate(b)}
    return [(x, y) for x, y in itertools.combinations(a, 2) if pos[x] > pos[y]]
