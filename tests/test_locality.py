"""Decentralized by test: a controller sees only its inbox.

Changing the state of an agent that is neither i, nor a neighbour of i, nor (if i is pinned) the
leader leaves u_i unchanged; changing a neighbour or the leader changes it.
"""

from __future__ import annotations

import numpy as np
import pytest

from mjsync.controllers import CONTROLLERS, Inbox
from mjsync.paths import scenarios_dir
from mjsync.runner import Runner
from mjsync.scenario import load

# One Chapter 2 scenario per control law: every law is held to the same rule.
LAWS = {
    "rise": scenarios_dir() / "ch2_sync_rise.yaml",
    "nn_adaptive": scenarios_dir() / "ch2_sync_nn.yaml",
    "sliding_mode": scenarios_dir() / "ch2_sync_smc.yaml",
}


def test_every_law_is_covered() -> None:
    assert set(LAWS) == set(CONTROLLERS)
    for law, path in LAWS.items():
        assert load(path).spec.controller.type == law


def controls_after(
    law: str, perturb: str | None, steps: int = 3, leader_shift: float = 0.0
) -> np.ndarray:
    """u of every agent at the last of `steps` control steps; one agent's state perturbed."""
    runner = Runner(load(LAWS[law]))
    d = runner.world.data
    rng = np.random.default_rng(11)
    d.qpos[:] = rng.uniform(-1, 1, d.qpos.shape)
    d.qvel[:] = rng.uniform(-1, 1, d.qvel.shape)
    traj = runner.loaded.leaders["L"]
    U = np.zeros(0)
    for k in range(steps):
        t = k * runner.dt_control
        if k == steps - 1:
            if perturb is not None:
                slot = next(s for s in runner.world.agents if s.name == perturb)
                d.qpos[slot.qadr] += 0.3
                d.qvel[slot.dadr] -= 0.2
            st = traj.state(t)
            runner.network.broadcast("L", t, {"q": st.q + leader_shift, "qd": st.qd, "qdd": st.qdd})
        else:
            runner.broadcast_leaders(t)
        U = runner.control_step(t)
    return U


AGENTS = ["f1", "f2", "f3", "f4"]
NEIGHBOURS = {"f1": {"f2", "f3"}, "f2": {"f1", "f3"}, "f3": {"f1", "f2", "f4"}, "f4": {"f3"}}


@pytest.mark.parametrize("law", sorted(LAWS))
@pytest.mark.parametrize("perturbed", AGENTS)
def test_only_neighbours_and_self_affect_u(law: str, perturbed: str) -> None:
    base, pert = controls_after(law, None), controls_after(law, perturbed)
    for k, i in enumerate(AGENTS):
        changed = not np.array_equal(base[k], pert[k])
        expect = perturbed == i or perturbed in NEIGHBOURS[i]
        assert changed == expect, f"u_{i} {'changed' if changed else 'unchanged'} by {perturbed}"


@pytest.mark.parametrize("law", sorted(LAWS))
def test_leader_affects_only_pinned_follower(law: str) -> None:
    base, pert = controls_after(law, None), controls_after(law, None, leader_shift=0.1)
    changed = [not np.array_equal(base[k], pert[k]) for k in range(4)]
    assert changed == [True, False, False, False]


@pytest.mark.parametrize("law", sorted(LAWS))
def test_inbox_holds_only_neighbours(law: str) -> None:
    runner = Runner(load(LAWS[law]))
    seen: dict[str, Inbox] = {}
    for name, ctrl in runner.controllers.items():
        original = ctrl.control

        def spy(inbox: Inbox, _orig=original, _name=name) -> np.ndarray:
            seen[_name] = inbox
            return _orig(inbox)

        ctrl.control = spy  # type: ignore[method-assign]
    runner.broadcast_leaders(0.0)
    runner.control_step(0.0)
    for i, inbox in seen.items():
        assert set(inbox.neighbours) == NEIGHBOURS[i]
        assert set(inbox.leaders) == ({"L"} if i == "f1" else set())
        for fields in inbox.neighbours.values():
            assert set(fields) == {"q", "qd", *CONTROLLERS[law].publishes}
            assert not next(iter(fields.values())).flags.writeable
