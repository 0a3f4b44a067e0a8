"""The loop's contract with its parts: what a hook or channel model may rely on, and what the
driver guarantees whatever the parts do (an exception inside a compiled part fails the run;
random draws do not depend on when other lanes stop; a runner is used one way or the other)."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import mujoco
import numba
import numpy as np
import pytest

from mjsync.channels import CHANNELS
from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.channels.ideal import IdealSpec
from mjsync.loop.abi import CHANNEL, HOOK
from mjsync.loop.hooks import EffortBound, Hook, Stage, StopAt
from mjsync.plants import PLANTS
from mjsync.runner import KernelError, Runner
from mjsync.scenario import load
from mjsync.world import INTEGRATORS
from tests.conftest import SHORT

# -------------------------------------------------------------- a compiled part that raises


@numba.njit(HOOK, cache=True)
def _raise_late(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    if t > 0.1:
        raise ValueError("hook failed")
    return 0


class RaiseLate(Hook):
    stage: ClassVar[Stage] = "after_step"
    kernel: ClassVar[object] = staticmethod(_raise_late)


def test_an_exception_in_a_compiled_hook_fails_the_run(variant) -> None:
    runner = Runner(load(variant(SHORT)), hooks=[RaiseLate()])
    with pytest.raises(KernelError, match="ValueError: hook failed"):
        runner.run()


# -------------------------------------------------------------- a channel that draws noise


class NoisySpec(ChannelSpec):
    model: str = "noisy_test"


@numba.njit(CHANNEL, cache=True)
def _read_noisy(t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
                out, out_t):  # fmt: skip
    """The newest broadcast plus this step's draw of the link (q and q' only)."""
    for b in range(out.shape[0]):
        for g in range(edges.shape[0]):
            e = edges[g]
            for f in range(lo, hi):
                out[b, e, f] = hist[b, senders[e], head, f] + (draws[k, g, 0] if f < 4 else 0.0)
            out_t[b, e] = hist_t[head]


class Noisy(ChannelModel):
    name: ClassVar[str] = "noisy_test"
    Spec: ClassVar[type[ChannelSpec]] = NoisySpec
    kernel: ClassVar[object] = staticmethod(_read_noisy)
    n_draws: ClassVar[int] = 1

    @classmethod
    def draws(cls, specs, rngs, t):  # type: ignore[no-untyped-def]
        out = np.zeros((len(t), len(specs), 1))
        for g, rng in enumerate(rngs):
            out[:, g, 0] = 1e-3 * rng.standard_normal(len(t))
        return out


def test_draws_do_not_depend_on_other_lanes_stopping(variant, monkeypatch) -> None:
    """A link's stream is drawn per chunk; when a chunk ends early (a lane stopped), the rows
    it did not use open the next chunk, so a lane gives its single run's numbers."""
    monkeypatch.setitem(CHANNELS, "noisy_test", Noisy)
    loaded = load(variant(SHORT))
    noisy = NoisySpec()
    loaded = dataclasses.replace(loaded, links={k: noisy for k in loaded.links})
    gains = loaded.gains
    wild = {i: g.model_copy(update={"k": 400.0}) for i, g in gains.items()}
    alone = Runner(loaded).run()[0]
    batch = Runner(loaded, lanes=[gains, wild]).run()
    assert batch[1].divergence is not None
    assert np.array_equal(batch[0].u, alone.u) and np.array_equal(batch[0].q, alone.q)
    ideal = Runner(dataclasses.replace(loaded, links={k: IdealSpec() for k in loaded.links}))
    assert not np.array_equal(ideal.run()[0].u, alone.u)  # the noise did reach the law


# -------------------------------------------------------------- guarded inputs


def test_a_runner_is_used_for_control_steps_or_for_a_run(variant) -> None:
    runner = Runner(load(variant(SHORT)))
    runner.control_step(0.0)
    with pytest.raises(RuntimeError, match="make a new one"):
        runner.run()
    with pytest.raises(ValueError, match="expected"):
        runner.control_step(0.0, leaders=np.zeros((1, 2)))


def test_hook_arguments_are_checked(variant) -> None:
    with pytest.raises(ValueError, match="one per coordinate"):
        EffortBound("max_abs_u", [500.0], (0.2, 1.0), ["q1", "q2"])
    loaded = load(variant(SHORT))
    res = Runner(loaded, lanes=[loaded.gains] * 2, hooks=[StopAt(0.1, lanes=[])]).run()
    assert all(r.aborted is None and len(r.t) == 1000 for r in res)


def test_a_bad_acceleration_names_the_agent_mujoco_flagged(variant, tmp_path, monkeypatch) -> None:
    """MuJoCo resets a state whose acceleration is not finite and names the dof; the report
    names the agent that owns it (not one read from the reset state)."""
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working directory
    p = variant({**SHORT, "disturbance": {"f3": {"expr": ["1e300*t*t", "0"]}}})
    res = Runner(load(p)).run()[0]
    assert res.divergence is not None, "expected a divergence"
    assert res.divergence.agent == "f3" and "non-finite acceleration" in res.divergence.reason


# -------------------------------------------------------------- the split physics step


@pytest.mark.parametrize("integrator", ["Euler", "implicitfast", "implicit"])
@pytest.mark.parametrize("kind", sorted(PLANTS))
def test_split_step_is_mj_step_to_the_bit(kind: str, integrator: str) -> None:
    """The kernel steps mj_step1, its before_substep hooks, mj_step2 (not RK4): that is
    mj_step, bit for bit, for every plant at random states, controls and applied forces."""
    plant = PLANTS[kind]
    model = plant.spec(plant.default_params()).compile()
    model.opt.integrator = INTEGRATORS[integrator]
    rng = np.random.default_rng(4)
    q0, qd0 = rng.uniform(-1, 1, model.nq), rng.uniform(-1, 1, model.nv)
    whole, split = mujoco.MjData(model), mujoco.MjData(model)
    for d in (whole, split):
        d.qpos[:], d.qvel[:] = q0, qd0
    for _ in range(50):
        ctrl, frc = rng.uniform(-50, 50, model.nu), rng.uniform(-5, 5, model.nv)
        whole.ctrl[:] = split.ctrl[:] = ctrl
        whole.qfrc_applied[:] = frc
        mujoco.mj_step(model, whole)
        mujoco.mj_step1(model, split)
        split.qfrc_applied[:] = frc  # where the kernel's before_substep hooks write
        mujoco.mj_step2(model, split)
    assert np.array_equal(whole.qpos, split.qpos) and np.array_equal(whole.qvel, split.qvel)
    assert not np.array_equal(whole.qpos, q0)
