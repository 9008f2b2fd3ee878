#!/usr/bin/env python3
"""slung.sweep on a 2-worker Dask LocalCluster against `slung sweep --jobs 2`, side by side
(issue 15): wall times and whether per_run is identical (wall_time_s aside).

    PYTHONPATH=build/python /usr/bin/python3 bench/dask_bench.py [--seeds 200] [--cli build/slung]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import slung


def per_run(d):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in d["per_run"]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--scenario", default="ch8_recovery")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(__file__), "..", "build", "slung"))
    args = ap.parse_args()
    import distributed

    # Best of --repeat for each, alternating, the cluster started once (its start is printed).
    cli_wall = dask_wall = local_wall = float("inf")
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None, silence_logs=40) as cluster, \
                distributed.Client(cluster) as client:
            startup = time.perf_counter() - t0
            for _ in range(args.repeat):
                t1 = time.perf_counter()
                subprocess.run([args.cli, "sweep", args.scenario, "--seeds", str(args.seeds),
                                "--jobs", "2", "--out", os.path.join(d, "cli")], check=True,
                               capture_output=True)
                cli_wall = min(cli_wall, time.perf_counter() - t1)
                t1 = time.perf_counter()
                dk = slung.sweep(args.scenario, args.seeds, client=client)
                dask_wall = min(dask_wall, time.perf_counter() - t1)
        cli = json.load(open(os.path.join(d, "cli", "sweep.json")))
        t1 = time.perf_counter()
        local = slung.sweep(args.scenario, args.seeds, jobs=2)
        local_wall = time.perf_counter() - t1
    same = per_run(dk) == per_run(cli)
    print(f"dask {args.scenario} x {args.seeds}: slung sweep --jobs 2 {cli_wall:.2f} s; "
          f"Dask LocalCluster(2 processes) {dask_wall:.2f} s = {dask_wall / cli_wall:.2f}x "
          f"(+ {startup:.2f} s cluster start); local threads {local_wall:.2f} s; "
          f"per_run identical: {same}; successes {dk['successes']}/{dk['runs']}")
    return 0 if same and per_run(local) == per_run(cli) else 1


if __name__ == "__main__":
    sys.exit(main())
