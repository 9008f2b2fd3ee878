#!/usr/bin/env python3
"""Mutation check: plants each bug of scripts/mutants.txt in a scratch copy, rebuilds, runs the
suite and records whether a test caught it (killed) or not (survived).

  scripts/mutation.sh [--quick] [--only ID[,ID...]] [--without-golden] [--tests REGEX]
                      [--scratch DIR] [--jobs N] [--timeout S]

- The scratch copy is DIR/src (default DIR: build-mutation/ beside the sources), made from the
  working tree (tracked and untracked files that git does not ignore), built once in DIR/build
  (Release, no benchmarks) and checked to pass unmutated before any mutant.
- Each mutant replaces one exact piece of text (it must occur exactly once in its file: a list
  that drifted from the code stops the check), is rebuilt, and runs the suite without the
  browser test, with --stop-on-failure: the golden tests first (seconds), then the rest
  (minutes). Killed when the build or a test fails (the first failing test is named), survived
  when everything passes. The file is restored afterwards.
- --without-golden leaves out the golden tests (GoldenRuns, GoldenFiles): the score then says
  which planted bugs the behaviour tests catch by what they assert, not by a recorded number
  moving.
- --tests REGEX runs only the matching tests (not golden ones): which tests catch a mutant.
- --quick runs the mutants marked `quick: yes` (a fixed subset, well under 10 minutes).
- Mutants marked `equivalent:` are run and reported but not counted in the score.
The last line is `mutation score: K/N killed`, followed by the survivors. Exit 0 when the
check ran (whatever the score), 2 on bad input, 1 when the unmutated copy fails.
Standard library only; not part of .ci/run (too slow).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg, code=2):
    print(f"mutation: {msg}", file=sys.stderr)
    sys.exit(code)


def unescape(s):
    # \n and \t in find/replace; \\ for a backslash.
    return re.sub(r"\\(.)", lambda m: {"n": "\n", "t": "\t", "\\": "\\"}.get(m.group(1), m.group(0)), s)


def read_mutants(path):
    """Blocks of `key: value` lines separated by blank lines; `#` starts a comment line."""
    mutants, cur, lineno_of = [], {}, {}
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for no, raw in enumerate(lines + [""], 1):
        line = raw.rstrip()
        if line.startswith("#"):
            continue
        if not line:
            if cur:
                mutants.append(cur)
                cur = {}
            continue
        m = re.match(r"([a-z]+):\s?(.*)$", line)
        if not m:
            fail(f"{path}:{no}: expected 'key: value', got: {line}")
        key, val = m.groups()
        if key not in ("id", "file", "find", "replace", "why", "quick", "equivalent", "expect"):
            fail(f"{path}:{no}: unknown key '{key}'")
        if key in cur:
            fail(f"{path}:{no}: '{key}' given twice in one mutant")
        if not cur:
            lineno_of[len(mutants)] = no
        cur[key] = val
    ids = set()
    for i, mu in enumerate(mutants):
        where = f"{path}:{lineno_of[i]}"
        for k in ("id", "file", "find", "replace", "why"):
            if k not in mu:
                fail(f"{where}: mutant lacks '{k}'")
        if mu["id"] in ids:
            fail(f"{where}: id '{mu['id']}' used twice")
        ids.add(mu["id"])
        mu["find"], mu["replace"] = unescape(mu["find"]), unescape(mu["replace"])
        mu["quick"] = mu.get("quick", "no") == "yes"
    return mutants


def sh(cmd, cwd, log, timeout=None):
    with open(log, "w") as out:
        try:
            return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                                  timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            return "timeout"


def copy_tree(dst):
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
                           cwd=ROOT, check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = os.path.join(ROOT, rel)
        if not os.path.isfile(src):
            continue  # deleted in the working tree
        d = os.path.join(dst, rel)
        os.makedirs(os.path.dirname(d), exist_ok=True)
        with open(src, "rb") as a:
            data = a.read()
        if os.path.exists(d):
            with open(d, "rb") as b:
                if b.read() == data:
                    continue  # unchanged: keep its time stamp, so the build stays incremental
        with open(d, "wb") as b:
            b.write(data)
        shutil.copymode(src, d)
    # web/node_modules is not shared: the scratch build runs `npm ci` in its own copy (a link to
    # the working tree's would let that npm ci empty the working tree's packages).


def first_failure(log):
    with open(log, errors="replace") as f:
        text = f.read()
    m = re.search(r"\d+/\d+ Test\s+#\d+: (\S+) \.+\*+(Failed|Timeout|Exception)", text)
    if m:
        return m.group(1)
    m = re.search(r"The following tests FAILED:\s*\n\s*\d+ - (\S+)", text)
    return m.group(1) if m else "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("--without-golden", action="store_true")
    ap.add_argument("--tests", default="", help="only the tests matching this ctest regex "
                    "(to see which tests kill a mutant); the score is then not the suite's")
    ap.add_argument("--scratch", default=os.path.join(ROOT, "build-mutation"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--timeout", type=float, default=1800, help="per suite run (s)")
    ap.add_argument("--list", default=os.path.join(ROOT, "scripts", "mutants.txt"))
    a = ap.parse_args()
    mutants = read_mutants(a.list)
    if a.only:
        want = a.only.split(",")
        unknown = [w for w in want if w not in {m["id"] for m in mutants}]
        if unknown:
            fail(f"--only: unknown mutant {', '.join(unknown)}")
        mutants = [m for m in mutants if m["id"] in want]
    elif a.quick:
        mutants = [m for m in mutants if m["quick"]]
    src = os.path.join(a.scratch, "src")
    build = os.path.join(a.scratch, "build")
    logs = os.path.join(a.scratch, "logs")
    os.makedirs(logs, exist_ok=True)
    copy_tree(src)
    # Every pattern must be in its file exactly once before anything is built.
    for m in mutants:
        path = os.path.join(src, m["file"])
        if not os.path.isfile(path):
            fail(f"{m['id']}: no file {m['file']}")
        with open(path, encoding="utf-8") as f:
            n = f.read().count(m["find"])
        if n != 1:
            fail(f"{m['id']}: the pattern occurs {n} times in {m['file']} (must be once)")
    check_run = os.path.normpath(os.path.join(ROOT, "..", "shared", "tools", "check-run"))
    cfg = ["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DSLUNG_BUILD_BENCH=OFF",
           f"-DSLUNG_CHECK_RUN={check_run}"]
    # The golden tests (seconds) first, then the rest of the suite (minutes).
    ctest = ["ctest", "--test-dir", build, "--stop-on-failure", "-j", str(a.jobs),
             "--output-on-failure"]
    stages = [] if a.without_golden or a.tests else [ctest + ["-R", "Golden"]]
    stages.append(ctest + ["-E", "report_browser|Golden"] + (["-R", a.tests] if a.tests else []))
    described = "; ".join(" ".join(c[len(ctest):]) for c in stages)

    def suite(log):
        for i, cmd in enumerate(stages):
            rc = sh(cmd, src, log if i == 0 else log + f".{i}", a.timeout)
            if rc != 0:
                return rc, log if i == 0 else log + f".{i}"
        return 0, log
    make = ["cmake", "--build", build, "-j", str(a.jobs)]
    t0 = time.time()
    print(f"mutation: {len(mutants)} mutants; scratch copy {src}; suite: ctest {described}",
          flush=True)
    if sh(cfg, src, os.path.join(logs, "configure.log")) != 0 or \
       sh(make, src, os.path.join(logs, "build.log")) != 0:
        fail(f"the unmutated copy does not build (see {logs})", 1)
    rc, blog = suite(os.path.join(logs, "baseline.log"))
    if rc != 0:
        fail(f"the unmutated suite fails ({first_failure(blog)}; see {blog})", 1)
    print(f"mutation: unmutated copy builds and passes ({time.time() - t0:.0f} s)", flush=True)
    results = []
    for i, m in enumerate(mutants, 1):
        path = os.path.join(src, m["file"])
        with open(path, encoding="utf-8") as f:
            original = f.read()
        t1 = time.time()
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original.replace(m["find"], m["replace"]))
            log = os.path.join(logs, f"{m['id']}.log")
            if sh(make, src, log) != 0:
                verdict, by = "killed", "build"
            else:
                rc, flog = suite(log)
                verdict = "survived" if rc == 0 else "killed"
                by = "" if rc == 0 else ("timeout" if rc == "timeout" else first_failure(flog))
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
        tag = " (equivalent)" if "equivalent" in m else ""
        print(f"[{i}/{len(mutants)}] {m['id']}: {verdict}{' by ' + by if by else ''}{tag} "
              f"({time.time() - t1:.0f} s)", flush=True)
        results.append((m, verdict, by))
    # Leave the scratch build matching the sources again.
    sh(make, src, os.path.join(logs, "restore.log"))
    counted = [(m, v) for m, v, _ in results if "equivalent" not in m]
    killed = sum(v == "killed" for _, v in counted)
    print(f"mutation: {time.time() - t0:.0f} s in all")
    for m, v, _ in results:
        if "equivalent" in m:
            print(f"equivalent: {m['id']} ({v}): {m['equivalent']}")
    survivors = [m["id"] for m, v in counted if v == "survived"]
    print(f"mutation score: {killed}/{len(counted)} killed"
          + (f"; survivors: {', '.join(survivors)}" if survivors else "; no survivors"))


if __name__ == "__main__":
    main()
