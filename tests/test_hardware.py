"""Physical actuators and sensors (mjsync.hardware): the ideal ones change nothing, a motor is
the first-order lag it claims to be, clips at its force limit and keeps its rate limit, and
sensors quantize, difference and add seeded noise as stated."""

from __future__ import annotations

import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from mjsync.hardware import Actuation, ActuatorSpec
from mjsync.loop import kernel as K
from mjsync.runner import Runner
from mjsync.scenario import ScenarioError, load
from mjsync.world import World
from tests.conftest import SHORT, deep_update

TAU = 0.02
MOTOR = {"type": "motor", "time_constant": TAU}


def run(variant, over: dict, name: str = "v.yaml"):
    loaded = load(variant(deep_update(dict(SHORT), over), name=name))
    runner = Runner(loaded)
    return runner, runner.run()[0]


def test_ideal_actuators_and_sensors_change_nothing(variant) -> None:
    """Saying ideal is the default, bit for bit (and records no applied force)."""
    _, base = run(variant, {})
    _, ideal = run(variant, {"actuators": {"*": {"type": "ideal"}}, "sensors": {"*": {}}}, "i.yaml")
    for a in ("q", "qd", "u"):
        assert np.array_equal(getattr(base, a), getattr(ideal, a))
    assert ideal.u_applied is None


def test_motor_step_response_is_the_first_order_solution(variant) -> None:
    """A constant command into the motor: f(k dt) = u (1 - e^(-k dt / tau)) at every physics
    step, within 1e-6 of u (MuJoCo's filterexact, as the world composes it)."""
    loaded = load(variant(deep_update(dict(SHORT), {"actuators": {"*": MOTOR}})))
    world = World(loaded)
    model, d = world.model, mujoco.MjData(world.model)
    model.opt.gravity[:] = 0.0
    act = world.act.reshape(-1)
    u = np.linspace(-40.0, 60.0, len(act))
    dt = model.opt.timestep
    worst = 0.0
    for k in range(200):
        d.ctrl[act] = u
        mujoco.mj_step1(model, d)
        mujoco.mj_step2(model, d)
        want = u * -np.expm1(-k * dt / TAU)
        worst = max(worst, float(np.max(np.abs(d.actuator_force[act] - want) / np.abs(u))))
    assert worst <= 1e-6, worst
    assert np.all(np.abs(d.actuator_force[act] - u) < 1e-3 * np.abs(u))  # settled after 10 tau


def test_the_loop_records_the_lagged_force_of_its_commands(variant) -> None:
    """Through the runner: the recorded applied force is the exact zero-order-hold solution of
    the lag driven by the recorded commands, f_k+1 = f_k + (u_k - f_k)(1 - e^(-dt/tau))."""
    runner, res = run(variant, {"actuators": {"*": MOTOR}})
    dt = runner.loaded.spec.time.dt
    alpha = -math.expm1(-dt / TAU)
    f = np.zeros_like(res.u[0])
    for k in range(len(res.t)):
        np.testing.assert_allclose(res.u_applied[k], f, rtol=1e-9, atol=1e-9)
        f = f + (res.u[k] - f) * alpha
    assert not np.allclose(res.u_applied, res.u)


def test_force_and_rate_limits_hold(variant) -> None:
    lim, rate = [50.0, 20.0], [2000.0, 800.0]
    motor = {**MOTOR, "force_limit": lim, "rate_limit": rate}
    runner, res = run(variant, {"actuators": {"*": motor}})
    dt = runner.loaded.spec.time.dt
    f = res.u_applied
    assert np.all(np.abs(f) <= np.array(lim) + 1e-12)
    assert np.any(np.isclose(np.abs(f), lim, rtol=0, atol=1e-9))  # it does clip
    df = np.abs(np.diff(f, axis=0)) / dt
    assert np.all(df <= np.array(rate) * (1 + 1e-9))
    assert np.any(df >= 0.999 * np.array(rate))  # and the rate limit binds


def test_per_agent_entries_override_every_agent() -> None:
    specs = [ActuatorSpec(**MOTOR), None, ActuatorSpec(type="motor", bandwidth_hz=10)]
    act = Actuation.of(specs, 2)
    assert act.tau[0].tolist() == [TAU, TAU] and act.tau[1].tolist() == [0.0, 0.0]
    assert np.allclose(act.tau[2], 1 / (2 * math.pi * 10))


def test_measure_quantizes_and_differences() -> None:
    res = 2 * math.pi / 4096
    X = np.array([[[0.0105, -0.0105, 3.0, 4.0]]])  # one lane, one agent, m = 2
    table = np.array([[res, 0.0, 1.0, 0.0]])  # q1 quantized and differenced; q2 exact
    prev = np.zeros((1, 1, 2))
    K.measure(X, table, prev, 0, 0.001, 2)
    q1 = math.floor(0.0105 / res) * res
    assert X[0, 0, 0] == q1 and X[0, 0, 1] == -0.0105
    assert X[0, 0, 2] == 0.0 and X[0, 0, 3] == 4.0  # no previous reading: q' = 0
    X2 = np.array([[[0.0105 + 3 * res, -0.02, 3.0, 5.0]]])
    K.measure(X2, table, prev, 1, 0.001, 2)
    assert X2[0, 0, 2] == pytest.approx(3 * res / 0.001)
    assert X2[0, 0, 3] == 5.0


def test_sensor_noise_is_seeded_and_as_large_as_stated(variant) -> None:
    over = {"sensors": {"*": {"noise_q": 0.01, "noise_qd": 0.1}}}
    r1, a = run(variant, over)
    _, b = run(variant, over, "same.yaml")
    assert np.array_equal(a.q, b.q)  # same seed, same bits
    _, c = run(variant, deep_update(over, {"seed": 99}), "other.yaml")
    assert not np.array_equal(a.q, c.q)
    rows = r1.localization_rows(np.arange(r1.n_ctrl))
    m = r1.m
    assert np.std(rows[..., :m]) == pytest.approx(0.01, rel=0.05)
    assert np.std(rows[..., m:]) == pytest.approx(0.1, rel=0.05)


@pytest.mark.parametrize(
    ("over", "path", "words"),
    [
        ({"actuators": {"*": {"type": "ideal", "time_constant": 0.1}}}, "actuators.*",
         "takes no time_constant"),
        ({"actuators": {"*": {"type": "motor"}}}, "actuators.*", "one of time_constant"),
        ({"actuators": {"*": {"type": "motor", "time_constant": -1}}}, "actuators.*.time_constant",
         "greater than 0"),
        ({"actuators": {"f9": MOTOR}}, "actuators.f9", "unknown follower"),
        ({"actuators": {"*": {**MOTOR, "force_limit": [1, 2, 3]}}}, "actuators",
         "3 values for 2 coordinates"),
        ({"sensors": {"*": {"resolution": 0.1, "counts_per_rev": 10}}}, "sensors.*", "not both"),
        ({"sensors": {"*": {"noise_q": float("nan")}}}, "sensors.*.noise_q", "finite"),
    ],
)  # fmt: skip
def test_bad_hardware_is_a_clear_error(variant, over, path, words) -> None:
    f = variant(over)
    with pytest.raises(ScenarioError) as e:
        load(f)
    assert e.value.path.startswith(path) and words in str(e.value), str(e.value)
    out = subprocess.run([sys.executable, "-m", "mjsync", "validate", str(f)],
                         capture_output=True, text=True)  # fmt: skip
    assert out.returncode == 2 and "Traceback" not in out.stderr and words in out.stderr


def test_motors_are_refused_where_the_plant_models_the_force_itself(tmp_path) -> None:
    """The ships' hydrodynamics take the command as the applied force: no motors there."""
    import yaml

    from mjsync.paths import scenarios_dir

    raw = yaml.safe_load((scenarios_dir() / "ch2_formation_ships.yaml").read_text())
    raw["actuators"] = {"*": MOTOR}
    f = tmp_path / "ships.yaml"
    f.write_text(yaml.safe_dump(raw))
    with pytest.raises(ScenarioError, match="actuators: the cybership2 plant takes ideal"):
        load(f)
