#!/usr/bin/env python3
"""Writes the golden metrics (tests/golden/metrics.json) from run folders, and shows what moved.

usage: golden_metrics.py OUT.json RUN_DIR [RUN_DIR ...]
For each run (the folder's name is the scenario): summary.json's status, physics_steps, every
metric and the events (t, kind, what). tests/test_golden.cpp runs every bundled scenario and
compares (relative 1e-9 / absolute 1e-12, event times 1e-9 s: the runs are deterministic).
Before overwriting OUT it prints every recorded number that moves, as `scenario metric: old ->
new (change)`, and every event that differs: that list goes in the closing note of an issue
that asked for the change. Regenerate only then (bash scripts/golden.sh does the runs).
"""
import json
import math
import os
import sys

TOLERANCE = {"relative": 1e-9, "absolute": 1e-12, "event_time_s": 1e-9}


def record(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    events = [{"t": e["t"], "kind": e["kind"], "what": e.get("what", "")} for e in s["events"]]
    return {"status": s["status"], "physics_steps": s["physics_steps"], "events": events,
            "metrics": dict(sorted(s["metrics"].items()))}


def moved(a, b):
    if a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return a != b
    if math.isnan(a) or math.isnan(b):
        return not (math.isnan(a) and math.isnan(b))
    return abs(b - a) > TOLERANCE["absolute"] + TOLERANCE["relative"] * abs(a)


def diff(old, new):
    lines = []
    for name in sorted(set(old) | set(new)):
        if name not in old:
            lines.append(f"{name}: new scenario")
            continue
        if name not in new:
            lines.append(f"{name}: scenario gone")
            continue
        o, n = old[name], new[name]
        for k in ("status", "physics_steps"):
            if o[k] != n[k]:
                lines.append(f"{name} {k}: {o[k]} -> {n[k]}")
        for k in sorted(set(o["metrics"]) | set(n["metrics"])):
            a, b = o["metrics"].get(k), n["metrics"].get(k)
            if k not in n["metrics"]:
                lines.append(f"{name} {k}: {a} -> gone")
            elif k not in o["metrics"]:
                lines.append(f"{name} {k}: new, {b}")
            elif moved(a, b):
                ch = f" ({100 * (b - a) / abs(a):+.3g} %)" if isinstance(a, (int, float)) and \
                    isinstance(b, (int, float)) and a != 0 else ""
                lines.append(f"{name} {k}: {a:.6g} -> {b:.6g}{ch}")
        oe = [(e["kind"], e["what"]) for e in o["events"]]
        ne = [(e["kind"], e["what"]) for e in n["events"]]
        if oe != ne:
            lines.append(f"{name} events: {len(oe)} -> {len(ne)} "
                         f"({', '.join(k + ':' + w for k, w in ne[:8])}{' ...' if len(ne) > 8 else ''})")
        else:
            for e0, e1 in zip(o["events"], n["events"]):
                if abs(e0["t"] - e1["t"]) > TOLERANCE["event_time_s"]:
                    lines.append(f"{name} event {e1['kind']} {e1['what']}: t {e0['t']:.6g} -> {e1['t']:.6g} s")
    return lines


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip())
        return 2
    out = argv[0]
    new = {os.path.basename(os.path.normpath(d)): record(d) for d in argv[1:]}
    old = {}
    if os.path.exists(out):
        with open(out) as f:
            old = json.load(f).get("scenarios", {})
    lines = diff(old, new) if old else []
    for line in lines:
        print(line)
    print(f"{len(lines)} changes against {out}" if old else f"{out} is new")
    text = json.dumps({"tolerance": TOLERANCE, "scenarios": dict(sorted(new.items()))}, indent=1,
                      allow_nan=True) + "\n"
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    print(f"wrote {out}: {sum(len(r['metrics']) for r in new.values())} metrics of {len(new)} runs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
