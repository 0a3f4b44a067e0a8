"""Body-frame disturbances that depend on the state (the seed's Sec. 3.4 AUV disturbance):
the hook applies -J^T d_b(t, nu, rand), rand drawn per physics step from the seeded stream."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mjsync.plants.remus100 import BodyDisturbance6
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from tests.conftest import DEFAULT, error_line
from tests.test_plant_remus100 import rot, t_inv

AUV = Path(__file__).parent / "data" / "auv_rise.yaml"
EXPR = ["u*cos(t) + 1", "0.5*v*sin(2.5*t + 1)", "0.2*w*rand()", "p", "0.1*q*rand() + 2", "r*t"]


def scenario(tmp_path: Path, base: Path = AUV, **disturbance) -> Path:
    raw = yaml.safe_load(base.read_text())
    raw["disturbance"] = {"*": {"frame": "body", "expr": EXPR, **disturbance}}
    p = tmp_path / "d.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def hook_of(runner: Runner) -> BodyDisturbance6:
    return next(h for h in runner.hooks if isinstance(h, BodyDisturbance6))


def test_hook_applies_minus_j_transpose_of_the_wrench(tmp_path) -> None:
    runner = Runner(load(scenario(tmp_path)))
    hook = hook_of(runner)
    d = runner.datas[0]
    rng = np.random.default_rng(1)
    d.qpos[:] = rng.uniform(-1, 1, d.qpos.shape)
    d.qvel[:] = rng.uniform(-1, 1, d.qvel.shape)
    d.qfrc_applied[:] = 0.0
    k0 = 7  # control step 7: t = 0.007 s
    fdata, idata = hook.data(k0, k0 + 1)
    u = np.zeros((2, 6))
    hook.kernel(0, 0, 0.0, 0, d.qpos, d.qvel, d.qfrc_applied, d.xmat.ravel(), 0, u, fdata, idata)
    t = k0 * runner.loaded.spec.time.dt
    draws = hook.draws[k0]  # one stream per agent and entry with rand(): (a1, 2), (a1, 4), ...
    for i, slot in enumerate(runner.world.agents):
        q, qd = d.qpos[slot.qadr], d.qvel[slot.dadr]
        R, Ti = rot(*q[3:]), t_inv(q[3], q[4])
        nu = np.concatenate([R.T @ qd[:3], Ti @ qd[3:]])
        r2, r4 = draws[2 * i], draws[2 * i + 1]
        db = np.array([nu[0] * np.cos(t) + 1, 0.5 * nu[1] * np.sin(2.5 * t + 1), 0.2 * nu[2] * r2,
                       nu[3], 0.1 * nu[4] * r4 + 2, nu[5] * t])  # fmt: skip
        want = -np.concatenate([R @ db[:3], Ti.T @ db[3:]])
        np.testing.assert_allclose(d.qfrc_applied[slot.dadr], want, rtol=1e-12, atol=1e-12)
    assert np.all(np.abs(draws) <= 1) and len(set(draws.round(12))) == len(draws)


def test_draws_are_seeded_and_kept_across_chunks(tmp_path) -> None:
    a = hook_of(Runner(load(scenario(tmp_path))))
    first = a.data(0, 10)[0].copy()
    again = a.data(5, 15)[0]  # a chunk asked again from step 5 after an early return
    np.testing.assert_array_equal(first[5:10], again[:5])
    b = hook_of(Runner(load(scenario(tmp_path))))
    np.testing.assert_array_equal(b.data(0, 15)[0][:10], first)
    other = hook_of(Runner(load(scenario(tmp_path), seed=4)))
    assert not np.array_equal(other.data(0, 10)[0], first)


def test_a_disturbed_run_is_reproducible(tmp_path) -> None:
    p = scenario(tmp_path)
    r1, r2 = Runner(load(p)).run()[0], Runner(load(p)).run()[0]
    assert np.array_equal(r1.q, r2.q) and np.array_equal(r1.u, r2.u)
    plain = Runner(load(AUV)).run()[0]
    assert not np.array_equal(r1.q, plain.q)


@pytest.mark.parametrize(
    ("base", "over", "path", "reason"),
    [
        (DEFAULT, {"expr": ["u", "v"]}, "disturbance.*.frame", "has no body frame"),
        (AUV, {"expr": ["u*v", "0", "0", "0", "0", "0"]}, "disturbance.*.expr",
         "entry 0: in \"u*v\": must be affine"),
        (AUV, {"expr": ["0", "0", "0"]}, "disturbance.*.expr", "needs 6 expressions"),
        (AUV, {"expr": ["x", "0", "0", "0", "0", "0"]}, "disturbance.*.expr", "unknown name 'x'"),
    ],
)  # fmt: skip
def test_bad_body_disturbance(tmp_path, base, over, path, reason) -> None:
    p = scenario(tmp_path, base, **over)
    with pytest.raises(ScenarioError) as err:
        load(p)
    line = str(err.value)
    assert error_line(line, p, path), line
    assert reason in line, line
