#!/usr/bin/python3
"""The recovery coordinator in headwinds (issue 14.1): sweeps of ch8_recovery over headwind
speeds and runway headings, with the reference's defects counted from the logs.

    /usr/bin/python3 scripts/headwind_matrix.py [--slung build/slung] [--seeds 50]
        [--winds 0,2,4,5,6,6.5,7,7.5,8] [--headings 0,90,225] [--out /tmp/headwind]

For each (heading, wind) cell: `slung sweep scenarios/ch8_recovery.yaml --keep-runs` with the
pattern (and so the runway) turned to the heading and a mean wind of that speed blowing straight
down the runway against the fixed-wing (the scenario's gusts and turbulence as they are), over
80 s so that the slowest approach (ground speed 4 m/s) arrives. Each seed's log.csv is read here,
independently of slung's own metrics, for:
  - step: the largest change of ref.along between two log rows (m), and the jump: that change
    beyond what v_max allows in the time between rows, at least one coordinator period;
  - speed: the largest along-track component of ref.v (the commanded mission velocity), m/s;
  - lead: the truth time to impact when sup.mode first enters start (s);
all until an abort. A run is a defect when the jump is over 1 mm or the speed over v_max + 1 mm/s.
Where the binary writes them, the per_run `defect` fields are checked against this count.
The table goes to stdout (markdown); the cells' numbers to OUT/matrix.json.
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys

V_MAX = 8.0  # coordinator.v_max of ch8_recovery (the default)
DT_COORD = 0.1  # s, coordinator.period
START = 2  # sup.mode of start (RecoveryMode::kStart)
ABORT = 6


def log_defects(path, heading_deg):
    c, s = math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))
    step = jump = speed = 0.0
    lead = None
    prev = None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["t"])
            mode = float(row["sup.mode"])
            if mode == ABORT:
                break
            x = float(row["ref.along"])
            # The along-track component of the commanded velocity ({n} NED, runway at heading).
            speed = max(speed, abs(c * float(row["ref.v.x"]) + s * float(row["ref.v.y"])))
            if lead is None and mode == START:
                lead = float(row["sup.time_to_impact"])
            if prev is not None:
                d = abs(x - prev[1])
                step = max(step, d)
                jump = max(jump, d - V_MAX * max(t - prev[0], DT_COORD))
            prev = (t, x)
    return step, jump, speed, lead


def cell(args, heading, wind):
    tag = f"h{heading:g}_w{wind:g}"
    out = os.path.join(args.out, tag)
    hw = [-wind * math.cos(math.radians(heading)), -wind * math.sin(math.radians(heading)), 0.0]
    cmd = [args.slung, "sweep", "scenarios/ch8_recovery.yaml", "--seeds", str(args.seeds),
           "--keep-runs", "--out", out, "--set", f"fixed_wing.pattern.heading_deg={heading:g}",
           "--set", "wind.mean=[%.9g,%.9g,0]" % (hw[0], hw[1]), "--set", "sim.duration=80"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "sweep.json")) as f:
        sw = json.load(f)
    steps, speeds, leads, along, rel = [], [], [], [], []
    defects = caught = successes = 0
    mismatch = []
    for r in sw["per_run"]:
        seed_dir = os.path.join(out, "seed_%04d" % r["seed"])
        step, jump, speed, lead = log_defects(os.path.join(seed_dir, "log.csv"), heading)
        defect = jump > 1e-3 or speed > V_MAX + 1e-3
        defects += defect
        steps.append(step)
        speeds.append(speed)
        if lead is not None:
            leads.append(lead)
        caught += r["caught"]
        if r["caught"] and r["abort_reason"] == "none" and not defect:
            successes += 1
        if "defect" in r and (r["defect"] != "none") != defect:
            mismatch.append(r["seed"])
        with open(os.path.join(seed_dir, "summary.json")) as f:
            m = json.load(f)["metrics"]
        if "catch_net_along_m" in m:
            along.append(m["catch_net_along_m"])
            rel.append(m["catch_relative_speed_mps"])
        # Keep the sweep, not the 50 logs.
        os.remove(os.path.join(seed_dir, "log.csv"))
    n = len(sw["per_run"])
    return {
        "heading_deg": heading, "headwind_mps": wind, "runs": n, "caught": caught,
        "successes_by_logs": successes, "successes_by_slung": sw["successes"],
        "defects": defects, "defect_mismatch_seeds": mismatch,
        "ref_step_max_m": max(steps), "along_speed_max_mps": max(speeds),
        "start_lead_s": [min(leads), statistics.median(leads), max(leads)] if leads else None,
        "catch_along_mean_m": statistics.mean(along) if along else None,
        "catch_rel_speed_mean_mps": statistics.mean(rel) if rel else None,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--slung", default="build/slung")
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--winds", default="0,2,4,5,6,6.5,7,7.5,8")
    ap.add_argument("--headings", default="0,90,225")
    ap.add_argument("--out", default="/tmp/headwind")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cells = []
    print("| heading | headwind | caught | successes | defects | worst ref step | worst along "
          "speed (v_max 8) | start lead min/med/max | catch along | rel speed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for h in [float(x) for x in args.headings.split(",")]:
        for w in [float(x) for x in args.winds.split(",")]:
            c = cell(args, h, w)
            cells.append(c)
            lead = "/".join("%.1f" % v for v in c["start_lead_s"]) if c["start_lead_s"] else "-"
            fmt = lambda v, f: f % v if v is not None else "-"  # noqa: E731
            print(f"| {h:g} | {w:g} | {c['caught']}/{c['runs']} | {c['successes_by_logs']} | "
                  f"{c['defects']} | {c['ref_step_max_m']:.2f} m | "
                  f"{c['along_speed_max_mps']:.2f} m/s | {lead} s | "
                  f"{fmt(c['catch_along_mean_m'], '%.1f m')} | "
                  f"{fmt(c['catch_rel_speed_mean_mps'], '%.2f m/s')} |", flush=True)
            if c["defect_mismatch_seeds"]:
                print(f"  slung's per_run defect disagrees on seeds {c['defect_mismatch_seeds']}",
                      file=sys.stderr)
    with open(os.path.join(args.out, "matrix.json"), "w") as f:
        json.dump(cells, f, indent=1)
    total = sum(c["defects"] for c in cells)
    print(f"\n{len(cells)} cells, {sum(c['runs'] for c in cells)} runs, {total} defects")
    return 1 if any(c["defect_mismatch_seeds"] for c in cells) else 0


if __name__ == "__main__":
    sys.exit(main())
