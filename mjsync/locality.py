"""`mjsync check-locality S.yaml`: is the scenario's law decentralized on its own network?

The loop's own test, for any law (a user's too): from a random state with the physics frozen,
run the law's control steps (sense, both communication rounds, control) with agent k's state
shifted from step 2 on, long enough for the shift to cross every link's delay, and compare
every u_i with the unshifted run. A law that sees only its inbox may change u_i only where k
is i itself, a follower i hears, or (for a law that publishes round-1 fields, which carry the
sender's neighbours' states) a follower one of those hears. It must change u_k itself.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjsync.runner import Runner
from mjsync.scenario import Loaded

SHIFT_Q, SHIFT_QD = 0.3, -0.2  # added to the perturbed agent's q and q' (rad, rad/s or m, m/s)


@dataclass(frozen=True)
class Finding:
    agent: str  # whose state was shifted
    changed: list[str]  # the followers whose u changed
    outside: list[str]  # of those, the ones it may not reach
    own_unchanged: bool  # its own u did not change (a law that ignores its own state)


def reach(loaded: Loaded) -> list[set[int]]:
    """For every follower i, the followers whose state may reach u_i: i, those i hears, and
    (a law that publishes) those they hear."""
    g = loaded.graph
    hears = [set(g.senders[g.eoff[i] : g.eoff[i + 1]].tolist()) for i in range(len(g.followers))]
    publishes = bool(loaded.law().n_published)
    out = []
    for i, near in enumerate(hears):
        r = {i} | near
        if publishes:
            for j in near:
                r |= hears[j]
        out.append(r)
    return out


def controls(
    loaded: Loaded, perturb: int | None, seed: int = 11, leader_shift: float = 0.0
) -> np.ndarray:
    """u (N, m) of lane 0 after the shift of agent `perturb` (None: no shift) and of the
    leaders' q_L by `leader_shift`, from step 2 on, was held for as many control steps as the
    longest history holds, and 20 more (a lossy link delivers at least once in them)."""
    runner = Runner(loaded, trace=False)
    d = runner.datas[0]
    rng = np.random.default_rng(seed)
    d.qpos[:] = d.qpos + rng.uniform(-0.5, 0.5, d.qpos.shape)
    d.qvel[:] = rng.uniform(-0.5, 0.5, d.qvel.shape)
    steps = 23 + max(runner._net.hist.shape[2], runner._net.lhist.shape[2])
    U = np.zeros(0)
    for k in range(steps):
        t = k * runner.dt_control
        row = runner.leader_rows(np.array([t]))[0]
        if k >= 2:
            if perturb is not None and k == 2:
                d.qpos[runner.qadr[perturb]] += SHIFT_Q
                d.qvel[runner.dadr[perturb]] += SHIFT_QD
            row[:, : runner.m] += leader_shift
        U = runner.control_step(t, leaders=row)[0]
    return U


def check(loaded: Loaded, agents: list[int] | None = None) -> list[Finding]:
    """One finding per shifted agent (all followers unless `agents`)."""
    names = list(loaded.followers)
    base = controls(loaded, None)
    near = reach(loaded)
    out = []
    for k in agents if agents is not None else range(len(names)):
        u = controls(loaded, k)
        changed = [i for i in range(len(names)) if not np.array_equal(base[i], u[i])]
        outside = [i for i in changed if k not in near[i]]
        out.append(Finding(names[k], [names[i] for i in changed], [names[i] for i in outside],
                           k not in changed))  # fmt: skip
    return out


def spread(n: int, most: int) -> list[int]:
    """At most `most` agents of n, evenly spread (all of them when n <= most)."""
    if n <= most:
        return list(range(n))
    return sorted({round(x) for x in np.linspace(0, n - 1, most)})
