#!/usr/bin/env python3
"""What --mcap costs (docs/mcap.md), side by side in one run.

  python3 bench/mcap_bench.py [--slung build/slung] [--scenario ch7_design2] [--repeat 7]

Alternates `slung run SCENARIO` and `slung run SCENARIO --mcap` (best and median of --repeat
wall times each), then reports run.mcap's size against log.csv's for each compression, and the
writer's throughput from `slung convert` (which times the MCAP writer alone, not the reading
of log.csv): MB of file written per second, and MB of messages (uncompressed) per second.
Standard library only.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import tempfile
import time


def timed(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slung", default="build/slung")
    ap.add_argument("--scenario", default="ch7_design2")
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="mcap_bench_")
    try:
        plain, mcap = [], []
        for _ in range(a.repeat):
            plain.append(timed([a.slung, "run", a.scenario, "--out", os.path.join(tmp, "p")]))
            mcap.append(timed([a.slung, "run", a.scenario, "--mcap", "--out", os.path.join(tmp, "m")]))
        bp, bm = min(plain), min(mcap)
        mp, mm = statistics.median(plain), statistics.median(mcap)
        print(f"{a.scenario}: run {bp:.3f} s best / {mp:.3f} s median; run --mcap {bm:.3f} s best / "
              f"{mm:.3f} s median: +{100 * (bm / bp - 1):.1f} % best, +{100 * (mm / mp - 1):.1f} % median "
              f"({a.repeat} runs each, alternating)")
        run = os.path.join(tmp, "m")
        csv = os.path.getsize(os.path.join(run, "log.csv"))
        print(f"log.csv {csv / 1e6:.2f} MB")
        raw = None
        for comp in ("none", "lz4", "zstd"):
            out = os.path.join(tmp, f"{comp}.mcap")
            best = None
            for _ in range(3):
                text = subprocess.run([a.slung, "convert", run, "--to", "mcap", "--compression", comp,
                                       "--out", out], check=True, capture_output=True, text=True).stdout
                secs = float(re.search(r"([0-9.]+) s$", text.strip()).group(1))
                best = secs if best is None else min(best, secs)
            size = os.path.getsize(out)
            if comp == "none":
                raw = size
            print(f"run.mcap {comp:>4}: {size / 1e6:6.2f} MB = {100 * size / csv:5.1f} % of log.csv; "
                  f"writer {best:.3f} s: {size / 1e6 / best:6.1f} MB/s written, "
                  f"{raw / 1e6 / best:6.1f} MB/s of messages")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
