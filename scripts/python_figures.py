#!/usr/bin/env python3
"""Figures of the Python module that are not speeds (issue 15), printed one per line:
slung.run against the CLI's log.csv for one scenario of each family; API conformance of the three
environment kinds; random-action episodes (steps, how they ended, any NaN).

    PYTHONPATH=build/python /usr/bin/python3 scripts/python_figures.py [--cli build/slung]
"""

import argparse
import collections
import os
import subprocess
import sys
import tempfile

import numpy as np

import slung
from slung.envs import checker


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(__file__), "..", "build", "slung"))
    ap.add_argument("--episodes", type=int, default=20)
    args = ap.parse_args()
    ok = True
    with tempfile.TemporaryDirectory() as d:
        for name in ("ch3_step", "ch5_transport", "ch8_recovery"):
            out = os.path.join(d, name)
            subprocess.run([args.cli, "run", name, "--seed", "1", "--out", out], check=True,
                           capture_output=True)
            with open(os.path.join(out, "log.csv")) as f:
                names = f.readline().strip().split(",")
            data = np.loadtxt(os.path.join(out, "log.csv"), delimiter=",", skiprows=1, ndmin=2)
            r = slung.run(name, seed=1)
            same = [np.array_equal(r.log[n], data[:, i]) for i, n in enumerate(names)]
            ok &= all(same) and list(r.log) == names
            print(f"bit-identity {name}: {sum(same)}/{len(names)} columns identical to the CLI's "
                  f"log.csv ({data.shape[0]} rows)")

    for label, env, check in (
        ("SlungSingleLift-v0", slung.envs.make("SlungSingleLift-v0"), checker.check_env),
        ("SlungCoopTransport-v0 n=3", slung.envs.make("SlungCoopTransport-v0", n=3),
         checker.check_parallel_env),
        ("VectorEnv K=8 T=2", slung.envs.VectorEnv(num_envs=8, threads=2), checker.check_vector_env),
    ):
        try:
            check(env)
            print(f"conformance {label}: pass")
        except AssertionError as e:
            ok = False
            print(f"conformance {label}: FAIL {e}")

    # Random actions until each episode ends; per env kind: a reset, a step returning
    # (obs dict or array, rewards, terminated, truncated, info) and how to read them.
    env = slung.envs.make("SlungSingleLift-v0")
    env.action_space.seed(0)
    team = slung.envs.make("SlungCoopTransport-v0", n=3)
    for a in team.possible_agents:
        team.action_space(a).seed(1)
    kinds = (
        ("SlungSingleLift-v0", env, lambda: env.step(env.action_space.sample()),
         lambda o, r: [(o, r)], lambda te, tr, i: (te, tr, i.get("reason"))),
        ("SlungCoopTransport-v0 n=3", team,
         lambda: team.step({a: team.action_space(a).sample() for a in team.agents}),
         lambda o, r: [(o[a], r[a]) for a in o],
         lambda te, tr, i: (any(te.values()), any(tr.values()), i["uav1"].get("reason"))),
    )
    for label, e, step, pairs, ended in kinds:
        ends, steps, nan = collections.Counter(), [], 0
        for ep in range(args.episodes):
            e.reset(seed=ep)
            for k in range(100000):
                obs, rew, te, tr, info = step()
                nan += sum(int(not (np.all(np.isfinite(o)) and np.isfinite(r)))
                           for o, r in pairs(obs, rew))
                te, tr, reason = ended(te, tr, info)
                if te or tr:
                    ends["terminated: " + reason if te else "truncated"] += 1
                    steps.append(k + 1)
                    break
        print(f"random {label}: {args.episodes} episodes, steps min/median/max "
              f"{min(steps)}/{int(np.median(steps))}/{max(steps)}, NaN values {nan}, ended: "
              + "; ".join(f"{v} x {k}" for k, v in ends.most_common()))
        ok &= nan == 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
