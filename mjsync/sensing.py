"""Intermittent neighbour sensing (the seed's Sec. 5.6): each follower's sensor ticks at
`rate_hz`; at a tick, with probability `probability`, it senses one of the followers it hears,
chosen uniformly, and measures the true relative position x_j - x_i. Seeded per follower
(stream ("sensing", name)); the schedule is drawn once per run, so lanes share it.

A law with `Law.senses` reads the measurements as E extra inbox rows after its channel rows:
row R + e holds x_j - x_i of follower edge e (j -> i) as last sensed (m values), and its
inbox_t the time it was sensed (-1 before the first). Shapes: E follower edges, K events.
"""

from __future__ import annotations

import numpy as np

from mjsync.rng import stream

NEVER = -1.0  # inbox_t of a sensing row not sensed yet


def tick_steps(rate_hz: float, dt_control: float) -> int:
    """Control steps between a sensor's ticks (ticks fall on control steps)."""
    return max(1, round(1.0 / (rate_hz * dt_control)))


def schedule(
    eoff: np.ndarray, names: tuple[str, ...], seed: int, rate_hz: float, probability: float,
    dt_control: float, n_steps: int,
) -> np.ndarray:  # fmt: skip
    """(K, 2) int64 events [control step, edge], by step then receiver: which in-edge each
    follower senses at its ticks (ticks fall on control steps: the period is a multiple)."""
    every = tick_steps(rate_hz, dt_control)
    ticks = np.arange(0, n_steps, every)
    events = []
    for i, name in enumerate(names):
        lo, hi = int(eoff[i]), int(eoff[i + 1])
        if hi == lo:
            continue
        rng = stream(seed, "sensing", name)
        hit = rng.uniform(size=len(ticks)) < probability
        pick = rng.integers(lo, hi, size=len(ticks))
        events += [(int(k), int(e)) for k, e, h in zip(ticks, pick, hit, strict=True) if h]
    out = np.array(sorted(events), dtype=np.int64).reshape(-1, 2)
    return out


def table(events: np.ndarray, k0: int, k1: int, n_edges: int) -> np.ndarray:
    """(k1 - k0, E) float: 1 where edge e is sensed at control step k0 + row."""
    out = np.zeros((k1 - k0, n_edges))
    sel = (events[:, 0] >= k0) & (events[:, 0] < k1)
    out[events[sel, 0] - k0, events[sel, 1]] = 1.0
    return out
