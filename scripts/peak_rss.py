#!/usr/bin/env python3
"""Peak resident memory of `slung run` against simulated duration (issue 13: a run's memory
must not follow its length). Each case runs in its own child process; its peak RSS is the
child's ru_maxrss. Usage: peak_rss.py [SLUNG [SCENARIO_DIR]] (default build/slung and its bundled
scenarios; give the folder of .yaml files for a binary without its data folder, as an older
build copied elsewhere).
"""
import os
import subprocess
import sys
import tempfile
import time

CASES = [("ch3_step", 600), ("ch3_step", 3600), ("ch3_step", 7200),
         ("ch7_ring6", 600), ("ch7_ring6", 1200)]


def peak_kb(cmd):
    """Runs cmd in a fresh process, returns (exit code, peak RSS in KB, wall s)."""
    pid = os.fork()
    if pid == 0:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.execv(cmd[0], cmd)
    t0 = time.monotonic()
    _, status, usage = os.wait4(pid, 0)
    return os.waitstatus_to_exitcode(status), usage.ru_maxrss, time.monotonic() - t0


def main():
    args = sys.argv[1:]
    slung = os.path.abspath(args[0] if args else "build/slung")
    scen = args[1] if len(args) > 1 else None
    out = tempfile.mkdtemp(prefix="slung_rss_")
    print(f"{'scenario':<12} {'simulated s':>11} {'peak RSS MB':>11} {'wall s':>7}")
    for name, duration in CASES:
        what = os.path.join(scen, name + ".yaml") if scen else name
        rc, kb, wall = peak_kb([slung, "run", what, "--set", f"sim.duration={duration}",
                                "--out", os.path.join(out, f"{name}_{duration}")])
        if rc != 0:
            print(f"{name} {duration}: slung exited {rc}", file=sys.stderr)
            return 1
        print(f"{name:<12} {duration:>11} {kb / 1024:>11.1f} {wall:>7.2f}")
    subprocess.run(["rm", "-rf", out], check=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
