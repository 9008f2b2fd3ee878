#!/usr/bin/env python3
"""Speed of the Python layer against the C++ single-world rate of the same scenario, side by
side in one run (issue 15). Prints one line per figure.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--quick]

Figures:
  run          slung.run(scenario) physics steps/s vs the C++ run driver (io::RunSession to
               the end, metrics and summary, log kept in memory, no files) in this process;
  pycontrol    Simulation with a Python PD controller at 100 Hz (ch3_step) vs the same run with
               no feedback (controller none) and with the C++ backstepping controller: steps/s
               and the cost of one Python control call;
  vector       VectorEnv("SlungSingleLift-v0") with K = 1, 8, 64 worlds on T = 1, 2 threads:
               env steps/s (one env step = one 0.01 s control period = 10 physics steps) vs one
               C++ world stepped by C++ (the same SingleLiftCore, no Python) at the hover action.
Each figure is the best of --repeat runs.
"""

import argparse
import os
import sys
import time

import numpy as np

import slung
from slung import _slung


def best(f, repeat):
    out = None
    for _ in range(repeat):
        r = f()
        out = r if out is None or r[0] < out[0] else out
    return out


class PD:
    def start(self, ctx):
        self.m = ctx["mass"] + 0.25
        self.g = ctx["g"]

    def update(self, t, meas, inbox):
        e = meas.p - np.array([0.0, 0.0, -10.0])
        return -4.0 * e - 4.0 * meas.v + np.array([0.0, 0.0, -self.m * self.g])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer steps (a smoke test)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rep = 1 if args.quick else args.repeat
    print(f"python_bench: {os.cpu_count()} cores, slung from {os.path.dirname(slung.__file__)}")

    # -- slung.run vs the C++ driver ------------------------------------------------------------
    for name in ("ch3_step_damped", "ch5_transport", "ch8_recovery"):
        sc = slung.load(name)
        cpp_wall, steps = best(lambda: _slung._bench_cpp_run(sc, True), rep)

        def py():
            t0 = time.perf_counter()
            r = slung.run(sc)
            return (time.perf_counter() - t0, r)

        py_wall, _ = best(py, rep)
        print(f"run {name}: slung.run {steps / py_wall:,.0f} steps/s, C++ driver "
              f"{steps / cpp_wall:,.0f} steps/s, ratio {cpp_wall / py_wall:.3f} "
              f"(Python layer {100 * (py_wall - cpp_wall) / py_wall:.1f} % of the time)")

    # -- a Python controller at 100 Hz ------------------------------------------------------------
    sc = slung.load("ch3_step")
    none = slung.load("ch3_step", set={"controller.type": "none"})
    cpp_wall, steps = best(lambda: _slung._bench_cpp_run(sc, True), rep)
    none_wall, _ = best(lambda: _slung._bench_cpp_run(none, True), rep)

    def pyctl():
        sim = slung.Simulation(sc)
        sim.set_controller(0, PD())
        t0 = time.perf_counter()
        r = sim.finish()
        assert r.status == "ok", r.error
        return (time.perf_counter() - t0, r)

    py_wall, r = best(pyctl, rep)
    calls = round(sc.duration / 0.01)
    err = np.hypot(r.log["uav1.p.x"][-500:], r.log["uav1.p.y"][-500:]).mean()
    print(f"pycontrol ch3_step: Python PD at 100 Hz {steps / py_wall:,.0f} steps/s; C++ "
          f"backstepping {steps / cpp_wall:,.0f} steps/s; no feedback {steps / none_wall:,.0f} "
          f"steps/s; one Python control call {1e6 * (py_wall - none_wall) / calls:.1f} us "
          f"({calls} calls); hover offset in the wind {err:.3f} m")

    # -- VectorEnv --------------------------------------------------------------------------------
    env_steps = 2000 if args.quick else 20000
    single = slung.envs.SingleLiftEnv()
    cpp = best(lambda: (_slung._bench_cpp_env(single.scenario, single._options, env_steps),), rep)[0]
    cpp_rate = env_steps / cpp
    print(f"vector C++ single world: {cpp_rate:,.0f} env steps/s ({10 * cpp_rate:,.0f} physics "
          f"steps/s)")
    hover = np.array([0.0, 0.0, -single._core.total_mass * single._core.g], np.float32)
    for k in (1, 8, 64):
        for t in (1, 2):
            vec = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=k, threads=t)
            a = np.tile(hover, (k, 1))
            n = max(20, env_steps // k)

            def go():
                vec.reset(seed=0)
                t0 = time.perf_counter()
                for _ in range(n):
                    vec.step(a)
                return (time.perf_counter() - t0,)

            wall = best(go, rep)[0]
            rate = k * n / wall
            print(f"vector K={k} T={t}: {rate:,.0f} env steps/s = {rate / cpp_rate:.2f}x the C++ "
                  f"single world")
    return 0


if __name__ == "__main__":
    sys.exit(main())
