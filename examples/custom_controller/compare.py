#!/usr/bin/env python3
"""Tracking figures of run folders on a single-lift waypoint scenario, side by side.

usage: compare.py RUN_DIR [RUN_DIR ...]
For each run: the distance of the multirotor from the scenario's last waypoint at the end, the
last time it was farther than 0.5 m from it (settling), the largest load angle, and the
summary's tracking and swing metrics.
"""
import csv
import json
import math
import os
import sys

import yaml  # python3-yaml (Debian)


def figures(d):
    sc = yaml.safe_load(open(os.path.join(d, "scenario.yaml")))
    target = sc["controller"]["trajectory"]["waypoints"][-1]["p"]
    rows = list(csv.DictReader(open(os.path.join(d, "log.csv"))))
    err = [math.dist([float(r[f"uav1.p.{c}"]) for c in "xyz"], target) for r in rows]
    t = [float(r["t"]) for r in rows]
    settle = max([ti for ti, e in zip(t, err) if e > 0.5], default=0.0)
    swing = max(math.hypot(float(r["load.phi_L"]), float(r["load.theta_L"])) for r in rows)
    m = json.load(open(os.path.join(d, "summary.json")))["metrics"]
    keep = ("tracking_error_rms_m", "hover_error_rms_last10s_m", "residual_swing_amplitude_rad")
    extra = ", ".join(f"{k} {m[k]:.4f}" for k in keep if k in m)
    ctl = sc["controller"]["type"]
    print(f"{d} ({ctl}): final error {err[-1]:.3f} m, settled within 0.5 m at {settle:.2f} s, "
          f"max load angle {swing:.3f} rad; {extra}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__.strip())
        sys.exit(2)
    for d in sys.argv[1:]:
        figures(d)
