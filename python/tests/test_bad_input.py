"""Bad input from Python raises a Python exception naming what was expected; nothing crashes."""

import numpy as np
import pytest

import slung


@pytest.mark.parametrize(
    "call, exc",
    [
        (lambda: slung.load(None), TypeError),
        (lambda: slung.load(42), TypeError),
        (lambda: slung.load("ch3_step", seed=-1), ValueError),
        (lambda: slung.load("ch3_step", seed=1.5), TypeError),
        (lambda: slung.load("ch3_step", set={"no.such.key": 1}), slung.ScenarioError),
        (lambda: slung.load("ch3_step", set={"uav.mass": "heavy"}), slung.ScenarioError),
        (lambda: slung.run(None), TypeError),
        (lambda: slung.Simulation("ch3_step").truth(1), IndexError),
        (lambda: slung.Simulation("ch3_step").measurement(-1), IndexError),
        (lambda: slung.Simulation("ch3_step").step(-1), ValueError),
        (lambda: slung.Simulation("ch3_step").step("x"), ValueError),
        (lambda: slung.Simulation("ch3_step").set_controller("0", object()), IndexError),
        (lambda: slung.envs.VectorEnv(num_envs=0), ValueError),
        (lambda: slung.envs.VectorEnv(num_envs=2, threads=0), ValueError),
        (lambda: slung.envs.make("SlungSingleLift-v0").step(np.zeros(3)), RuntimeError),
        (lambda: slung.envs.make("SlungSingleLift-v0", action="jerk"), ValueError),
        (lambda: slung.envs.make("SlungSingleLift-v0").reset(seed=-3), ValueError),
        (lambda: slung.envs.make("SlungCoopTransport-v0", n=1), ValueError),
        (lambda: slung.envs.make("SlungCoopTransport-v0", n=3, scenario="ch3_step"), ValueError),
        (lambda: slung.sweep("ch8_recovery", 3, set={"sim.dt": 0}), slung.ScenarioError),
        (lambda: slung.merge(["/nonexistent/dir"]), ValueError),
    ],
)
def test_bad_calls_raise(call, exc):
    with pytest.raises(exc):
        call()


def test_vector_env_nan_and_wrong_dtype():
    vec = slung.envs.VectorEnv(num_envs=3, threads=2)
    vec.reset(seed=0)
    a = np.zeros((3, 3), np.float32)
    a[2, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        vec.step(a)
    with pytest.raises(ValueError, match="float"):
        vec.step(np.zeros((3, 3), np.int32))
    # Still usable afterwards.
    obs, *_ = vec.step(np.tile(np.array([0, 0, -27.0], np.float32), (3, 1)))
    assert np.all(np.isfinite(obs))


class Weird:
    """Controllers that misbehave in other ways: non-callable update, odd return types."""

    def __init__(self, ret):
        self.ret = ret

    def update(self, t, meas, inbox):
        return self.ret


@pytest.mark.parametrize(
    "ret", [object(), [[1, 2, 3]], {"force": [0, 0]}, {"attitude": [0, 0, 0, 0], "thrust": 1},
            {"attitude": [1, 0, 0, 0]}, {"force": [0, 0, -27], "surprise": 1}, np.zeros((3, 1))]
)
def test_odd_setpoints_fail_the_run_cleanly(ret):
    sim = slung.Simulation("ch3_step")
    sim.set_controller(0, Weird(ret))
    r = sim.finish()
    assert r.status == "failed" and "setpoint" in r.error


def test_start_that_raises_fails_the_run():
    class BadStart(Weird):
        def start(self, ctx):
            raise KeyError("no such thing")

    sim = slung.Simulation("ch3_step")
    sim.set_controller(0, BadStart([0, 0, -27.0]))
    with pytest.raises(slung.RunError, match="KeyError"):
        sim.step(10)


def test_update_not_callable():
    class NoUpdate:
        update = 3

    with pytest.raises(TypeError):
        slung.Simulation("ch3_step").set_controller(0, NoUpdate())
