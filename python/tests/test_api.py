"""slung.load / slung.run / slung.Simulation against the CLI and against physics."""

import json
import os
import threading

import numpy as np
import pytest

import slung
from conftest import run_cli


def read_log(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}, names


# One scenario per family: single lift, multibody, recovery.
@pytest.mark.parametrize("name", ["ch3_step", "ch5_transport", "ch8_recovery"])
def test_run_matches_cli_bit_for_bit(cli, tmp_path, name):
    run_cli(cli, "run", name, "--seed", "3", "--out", str(tmp_path / "cli"))
    cli_log, names = read_log(tmp_path / "cli" / "log.csv")
    r = slung.run(name, seed=3)
    assert list(r.log) == names
    for n in names:
        assert r.log[n].dtype == np.float64
        assert np.array_equal(r.log[n], cli_log[n]), n
    assert r.summary["status"] == "ok" and r.summary["seed"] == 3
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r.summary["metrics"] == cli_summary["metrics"]
    assert r.events == cli_summary["events"]


def test_run_out_writes_the_cli_folder(cli, tmp_path):
    run_cli(cli, "run", "ch3_step", "--seed", "1", "--out", str(tmp_path / "cli"))
    r = slung.run("ch3_step", seed=1, out=tmp_path / "py")
    assert r.out == str(tmp_path / "py")
    for f in ("log.csv", "scenario.yaml"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    run_cli(cli, "validate", str(tmp_path / "py" / "scenario.yaml"))


def test_mcap_from_python_is_the_clis_file(cli, tmp_path):
    # The same folder converted by the CLI and by slung.convert: the same bytes; run(mcap=True)
    # writes the file into the folder it writes.
    r = slung.run("ch3_step", seed=1, out=tmp_path / "py", mcap=True)
    mine = (tmp_path / "py" / "run.mcap").read_bytes()
    assert mine[:8] == b"\x89MCAP0\r\n" and mine[-8:] == b"\x89MCAP0\r\n"
    run_cli(cli, "convert", str(tmp_path / "py"), "--to", "mcap", "--out", str(tmp_path / "cli.mcap"))
    assert (tmp_path / "cli.mcap").read_bytes() == mine
    assert r.ok
    p = slung.convert(tmp_path / "py", out=tmp_path / "lz4.mcap", compression="lz4")
    assert p == str(tmp_path / "lz4.mcap") and os.path.getsize(p) > 0
    sim = slung.Simulation("ch3_step", seed=1)
    sim.finish(out=tmp_path / "sim", mcap=True)
    assert (tmp_path / "sim" / "run.mcap").read_bytes()[:8] == mine[:8]


def test_mcap_bad_input(tmp_path):
    with pytest.raises(slung.RunFolderError, match="no log.csv"):
        slung.convert(tmp_path)
    assert not (tmp_path / "run.mcap").exists()
    with pytest.raises(ValueError, match="needs out"):
        slung.run("ch3_step", mcap=True)
    slung.run("ch3_step", out=tmp_path / "r")
    with pytest.raises(ValueError, match="compression"):
        slung.convert(tmp_path / "r", compression="gzip")
    with pytest.raises(ValueError, match="to must be"):
        slung.convert(tmp_path / "r", to="bag")
    assert not (tmp_path / "r" / "run.mcap").exists()


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = slung.run("ch3_step", seed=1)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert np.array_equal(df["uav1.p.x"].to_numpy(), r.log["uav1.p.x"])


def test_load_overrides_and_seed():
    s = slung.load("ch3_step", set={"load.mass": 0.3, "controller.period": 0.02}, seed=7)
    assert s.seed == 7 and s.family == "single_lift" and s.vehicles == 1
    assert "mass: 0.3" in s.yaml
    r = slung.run(s)
    assert r.summary["bodies"]["load"]["mass_kg"] == 0.3


def test_scenario_error_has_file_line_key(tmp_path):
    with pytest.raises(slung.ScenarioError) as e:
        slung.load("ch3_step", set={"uav.mass": -1})
    err = e.value
    assert err.key == "uav.mass" and err.line is None and err.file.endswith("ch3_step.yaml")
    assert "must be > 0" in str(err)
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nsim:\n  duration: 10\n  dt: -1\n")
    with pytest.raises(slung.ScenarioError) as e:
        slung.load(str(bad))
    assert e.value.file == str(bad) and e.value.line == 4 and e.value.key == "sim.dt"
    with pytest.raises(slung.ScenarioError) as e:
        slung.load("no_such_scenario")
    assert e.value.line is None and e.value.key is None
    assert isinstance(e.value, ValueError)


def test_simulation_steps_match_run():
    ref = slung.run("ch5_transport", seed=2)
    sim = slung.Simulation("ch5_transport", seed=2)
    assert sim.vehicles == 3 and sim.t == 0.0
    while not sim.done:
        sim.step(777)
    r = sim.finish()
    assert r.status == "ok"
    for n in ref.log:
        assert np.array_equal(r.log[n], ref.log[n]), n
    # Truth accessors agree with the last logged row of truth columns.
    last = {n: v[-1] for n, v in r.log.items()}
    p = sim.positions
    assert p.shape == (3, 3)
    for k in range(3):
        for c, ax in enumerate("xyz"):
            assert p[k, c] == last[f"uav{k + 1}.p.{ax}"]
    assert sim.tensions.shape == (3,) and np.all(sim.tensions > 0)
    q = sim.attitudes
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)


def test_reset_reproduces_and_measurement():
    sim = slung.Simulation("ch3_step", seed=1)
    sim.step(500)
    a = sim.truth(0)["p"].copy()
    m = sim.measurement(0)
    assert m.t == pytest.approx(0.5, abs=1e-9) or m.t <= 0.5
    assert m.p.shape == (3,)
    sim.reset()
    assert sim.t == 0.0
    sim.step(500)
    assert np.array_equal(sim.truth(0)["p"], a)
    assert sim.t == pytest.approx(0.5)


class HoverPD:
    """A Python PD + weight feed-forward holding a point (N, NED)."""

    def __init__(self, target, kp=4.0, kd=4.0):
        self.target = np.asarray(target, float)
        self.kp, self.kd = kp, kd
        self.calls = 0
        self.m = None

    def start(self, ctx):
        self.m = ctx["mass"]
        self.g = ctx["g"]
        self.period = ctx["period"]

    def update(self, t, meas, inbox):
        self.calls += 1
        e = meas.p - self.target
        return -self.kp * e - self.kd * meas.v + np.array([0.0, 0.0, -(self.m + 0.25) * self.g])


def test_python_pd_holds_ch3_step_vehicle_against_the_wind():
    sim = slung.Simulation("ch3_step")
    pd = HoverPD([0, 0, -10])
    sim.set_controller(0, pd)
    r = sim.finish()
    assert r.status == "ok"
    # 100 Hz for 40 s: one call per control period.
    assert pd.calls == 4000 and pd.period == pytest.approx(0.01)
    t = r.log["t"]
    tail = t > 30
    p = np.stack([r.log[f"uav1.p.{a}"][tail] for a in "xyz"], axis=1)
    # Steady state: the PD's force -kp e balances the quadratic drag of the mean wind,
    # F = c |W| W (c = 0.06 N s^2/m^2, W = [1.5, 3, 0] m/s): e = F / kp.
    W = np.array([1.5, 3.0, 0.0])
    e_pred = 0.06 * np.linalg.norm(W) * W / pd.kp
    e = p.mean(axis=0) - np.array([0, 0, -10])
    assert np.linalg.norm(e - e_pred) < 0.02, (e, e_pred)
    assert np.ptp(p, axis=0).max() < 0.05


class Raises:
    def update(self, t, meas, inbox):
        if t >= 0.5:
            raise ZeroDivisionError("planted failure in a user controller")
        return [0.0, 0.0, -2.75 * 9.81]


def test_controller_that_raises_stops_the_run_with_its_traceback(tmp_path):
    sim = slung.Simulation("ch3_step")
    sim.set_controller(0, Raises())
    with pytest.raises(slung.RunError) as e:
        while not sim.done:
            sim.step(100)
    msg = str(e.value)
    assert "Traceback" in msg and "ZeroDivisionError: planted failure" in msg and "uav1" in msg
    assert sim.done and sim.t == pytest.approx(0.501, abs=2e-3)
    r = sim.finish(out=tmp_path / "run")
    assert r.status == "failed" and "planted failure" in r.summary["error"]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "failed"


@pytest.mark.parametrize("bad, words", [([1.0, 2.0], "3 numbers"), ([0, 0, float("nan")], "finite"),
                                        ({"thrust": 3}, "force"), ("up", "3 numbers")])
def test_bad_setpoint_fails_the_run_naming_what_was_expected(bad, words):
    class Bad:
        def update(self, t, meas, inbox):
            return bad

    sim = slung.Simulation("ch3_step")
    sim.set_controller(0, Bad())
    r = sim.finish()
    assert r.status == "failed" and words in r.error and "setpoint" in r.error


def test_python_controller_hears_the_radio():
    heard = []

    class Listener(HoverPD):
        def update(self, t, meas, inbox):
            heard.extend((t, m.sender, m.type, m.data[:3].copy()) for m in inbox)
            return super().update(t, meas, inbox)

    sim = slung.Simulation("ch5_transport")
    lis = Listener([0, 0, -1.5])
    lis.m = 4.0
    sim.set_controller(0, lis)
    sim.step(2000)
    senders = {s for _, s, _, _ in heard}
    assert senders == {1, 2}
    # A state message carries the sender's navigated position (data 0-2).
    t_last, _, typ, p = [h for h in heard if h[1] == 1][-1]
    assert typ == 0 and np.all(np.isfinite(p)) and t_last > 1.0


def test_set_controller_checks():
    sim = slung.Simulation("ch3_step")
    with pytest.raises(IndexError):
        sim.set_controller(1, HoverPD([0, 0, -10]))
    with pytest.raises(TypeError):
        sim.set_controller(0, object())
    sim.step(1)
    with pytest.raises(RuntimeError):
        sim.set_controller(0, HoverPD([0, 0, -10]))


def test_gil_is_released_while_cpp_steps():
    import time

    # How fast this thread counts on its own.
    t0 = time.perf_counter()
    spins = 0
    while time.perf_counter() - t0 < 0.2:
        spins += 1
    rate = spins / (time.perf_counter() - t0)

    inside = threading.Event()
    done = threading.Event()
    out = {}

    def work():
        inside.set()
        out["r"] = slung.run("ch7_design2", seed=1)
        done.set()

    th = threading.Thread(target=work)
    th.start()
    inside.wait()
    spins = 0
    t0 = time.perf_counter()
    while not done.is_set():
        spins += 1
    th.join()
    wall = out["r"].summary["wall_time_s"]
    assert out["r"].status == "ok" and wall > 0.05
    # With the GIL held through the C++ run this thread would count for at most a switch
    # interval (5 ms) of it; released, it counts through most of the run.
    assert spins > 0.2 * rate * wall, (spins, rate, wall)


def test_another_seed_for_a_loaded_scenario():
    # ch3_step_rtk has sensor noise: the seed shows in the log.
    s = slung.load("ch3_step_rtk")
    a = slung.run(s, seed=5)
    b = slung.run("ch3_step_rtk", seed=5)
    assert a.summary["seed"] == 5
    for n in b.log:
        assert np.array_equal(a.log[n], b.log[n]), n
    assert not np.array_equal(a.log["uav1.nav.p.x"], slung.run(s).log["uav1.nav.p.x"])
    # The loaded scenario itself keeps its seed (its resolved tree is not shared).
    assert s.seed == 1 and "seed: 1" in s.yaml and "seed: 5" in slung.Simulation(s, seed=5).scenario.yaml
