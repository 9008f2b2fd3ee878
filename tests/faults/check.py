#!/usr/bin/python3
"""JSON and log.csv checks for tests/faults/run.sh. Standard library only.

usage: check.py COMMAND ARGS...
  interrupted-run DIR SIGNAL       summary.json says interrupted by SIGNAL at t > 0; log.csv has
                                   whole rows only, the last one close to interrupted_at_s
  whole-rows DIR                   log.csv: every line has the header's number of fields;
                                   summary.json status ok
  sweep-interrupted DIR TOTAL SIGNAL
                                   sweep.json: complete false, runs < TOTAL, missing_runs,
                                   signal; the journal per_run.jsonl is there. Prints runs=N.
  sweep-incomplete DIR TOTAL       sweep.json: complete false, runs < TOTAL, missing_runs; prints
                                   runs=N
  sweep-complete DIR TOTAL [RESUMED]
                                   sweep.json: complete true, TOTAL runs (and resumed_runs =
                                   RESUMED); no journal left
  same-per-run DIR BASE [N]        DIR's per_run equals the first N (default all) of BASE's,
                                   field for field except wall_time_s
  sweep-after-failure DIR          sweep.json absent, or whole JSON with "complete": false
Exit 0 when everything holds; 1 with one line per problem otherwise.
"""
import json
import math
import os
import sys

probs = []


def bad(msg):
    probs.append(msg)


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        bad("%s: missing" % path)
    except ValueError as e:
        bad("%s: not whole JSON (%s, %d bytes)" % (path, e, os.path.getsize(path)))
    return None


def log_rows(d):
    """(fields in the header, rows, last t); every line checked."""
    p = os.path.join(d, "log.csv")
    if not os.path.isfile(p):
        bad("%s: missing" % p)
        return None
    with open(p, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        bad("%s: does not end with a newline (a cut row)" % p)
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    if not lines:
        bad("%s: empty" % p)
        return None
    n = lines[0].count(b",") + 1
    if not lines[0].startswith(b"t,"):
        bad("%s: the first column is not t" % p)
    for i, line in enumerate(lines[1:], start=2):
        k = line.count(b",") + 1
        if k != n:
            bad("%s line %d of %d: %d fields, the header has %d" % (p, i, len(lines), k, n))
            break
    last_t = None
    if len(lines) > 1:
        try:
            last_t = float(lines[-1].split(b",", 1)[0])
        except ValueError:
            bad("%s: last row's t is not a number" % p)
    return n, len(lines) - 1, last_t


def interrupted_run(d, sig):
    s = load(os.path.join(d, "summary.json"))
    if s is None:
        return
    if s.get("status") != "interrupted":
        bad("summary.json status %r, expected 'interrupted'" % s.get("status"))
    at = s.get("interrupted_at_s")
    if not isinstance(at, (int, float)) or not at > 0:
        bad("summary.json interrupted_at_s %r, expected > 0" % (at,))
        at = None
    if s.get("signal") != sig:
        bad("summary.json signal %r, expected %r" % (s.get("signal"), sig))
    r = log_rows(d)
    if r and at is not None:
        n, rows, last_t = r
        if last_t is None:
            bad("log.csv has no rows")
        elif not (abs(last_t - at) <= 0.1):
            bad("log.csv last t = %g, interrupted_at_s = %g (more than 0.1 s apart)" % (last_t, at))
        print("rows=%d fields=%d last_t=%s interrupted_at_s=%s" % (rows, n, last_t, at))


def whole_rows(d):
    s = load(os.path.join(d, "summary.json"))
    if s is not None and s.get("status") != "ok":
        bad("summary.json status %r, expected 'ok'" % s.get("status"))
    r = log_rows(d)
    if r:
        print("rows=%d fields=%d last_t=%s" % (r[1], r[0], r[2]))


def sweep_incomplete(d, total, sig=None):
    j = load(os.path.join(d, "sweep.json"))
    if j is None:
        return
    if j.get("complete") is not False:
        bad("sweep.json complete %r, expected false" % j.get("complete"))
    runs = j.get("runs")
    per = j.get("per_run", [])
    if not isinstance(runs, int) or not 0 <= runs < total:
        bad("sweep.json runs %r, expected 0 <= runs < %d" % (runs, total))
    elif len(per) != runs:
        bad("sweep.json per_run has %d entries, runs = %d" % (len(per), runs))
    elif j.get("missing_runs") != total - runs:
        bad("sweep.json missing_runs %r, expected %d" % (j.get("missing_runs"), total - runs))
    if sig is not None:
        if j.get("signal") != sig:
            bad("sweep.json signal %r, expected %r" % (j.get("signal"), sig))
        if not os.path.isfile(os.path.join(d, "per_run.jsonl")):
            bad("the journal per_run.jsonl is missing")
    print("runs=%s" % runs)


def sweep_complete(d, total, resumed=None):
    j = load(os.path.join(d, "sweep.json"))
    if j is None:
        return
    if j.get("complete") is not True:
        bad("sweep.json complete %r, expected true" % j.get("complete"))
    if j.get("runs") != total or len(j.get("per_run", [])) != total:
        bad("sweep.json runs %r (per_run %d), expected %d" % (j.get("runs"), len(j.get("per_run", [])), total))
    # No run to reuse: resumed_runs may be left out.
    if resumed is not None and j.get("resumed_runs", 0 if resumed == 0 else None) != resumed:
        bad("sweep.json resumed_runs %r, expected %d (the interrupted sweep's runs)" % (j.get("resumed_runs"), resumed))
    if os.path.exists(os.path.join(d, "per_run.jsonl")):
        bad("the journal per_run.jsonl is still there")


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def same_per_run(d, base, n=None):
    a = load(os.path.join(d, "sweep.json"))
    b = load(os.path.join(base, "sweep.json"))
    if a is None or b is None:
        return
    pa, pb = a.get("per_run", []), b.get("per_run", [])
    if n is not None:
        pb = pb[:n]
    if len(pa) != len(pb):
        bad("per_run has %d entries, the uninterrupted sweep's %d" % (len(pa), len(pb)))
        return
    for i, (x, y) in enumerate(zip(pa, pb)):
        kx = set(x) - {"wall_time_s"}
        ky = set(y) - {"wall_time_s"}
        if kx != ky:
            bad("per_run[%d] (seed %s): fields %s, the uninterrupted sweep's %s" % (i, x.get("seed"), sorted(kx), sorted(ky)))
            return
        for k in sorted(kx):
            if not same(x[k], y[k]):
                bad("per_run[%d] (seed %s) %s = %r, the uninterrupted sweep's %r" % (i, x.get("seed"), k, x[k], y[k]))
                return


def sweep_after_failure(d):
    p = os.path.join(d, "sweep.json")
    if not os.path.exists(p):
        return
    j = load(p)
    if j is not None and j.get("complete") is not False:
        bad("sweep.json after a failed sweep says complete %r" % j.get("complete"))


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    cmd, a = argv[0], argv[1:]
    if cmd == "interrupted-run":
        interrupted_run(a[0], a[1])
    elif cmd == "whole-rows":
        whole_rows(a[0])
    elif cmd == "sweep-interrupted":
        sweep_incomplete(a[0], int(a[1]), a[2])
    elif cmd == "sweep-incomplete":
        sweep_incomplete(a[0], int(a[1]))
    elif cmd == "sweep-complete":
        sweep_complete(a[0], int(a[1]), int(a[2]) if len(a) > 2 else None)
    elif cmd == "same-per-run":
        same_per_run(a[0], a[1], int(a[2]) if len(a) > 2 else None)
    elif cmd == "sweep-after-failure":
        sweep_after_failure(a[0])
    else:
        print("check.py: unknown command %s" % cmd)
        return 2
    for p in probs:
        print(p)
    return 1 if probs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
