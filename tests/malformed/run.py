#!/usr/bin/python3
"""The malformed-input corpus (issue 13): runs every case of cases.txt and requires a clean
refusal.

    tests/malformed/run.py SLUNG SCENARIO_DIR TMPDIR [-v]

Each case runs with its working folder a fresh empty folder under TMPDIR and must:
  - exit with code 2 (bad input), printing nothing on stdout;
  - print exactly one line on stderr, UTF-8, at most MAX_LINE characters, of the form
    FILE:LINE: key 'a.b': msg | FILE: --set a.b: msg | --set ...: msg | FILE: msg | slung: msg
    with LINE >= 1;
  - create nothing: not its output folder (--out TMPDIR/case_N), nothing in its working folder
    (no runs/), and leave an existing file named by --out as it was.
Prints "N cases: A clean exit 2, B other", then each other case with its command and what it
printed; exits 1 when B > 0. -v also prints every case's line.
"""
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys

MAX_LINE = 300  # characters
TIMEOUT = 20  # s; a case that starts simulating instead of refusing is killed
LINE_RE = re.compile(
    r"^(\S+:\d+: key '[^']+': .+|\S+: --set \S+: .+|--set .+|\S+: .+|slung: .+)$")
FILE_LINE_RE = re.compile(r"^(\S+?):(\d+): ")
PLACEHOLDER_RE = re.compile(r"\{(files|scen|out|dir|regular|gen:\w+|long:\d+|hex:[0-9a-f]{2}|"
                            r"brackets:\d+)\}")

# Scenario files written at run time: too big or too odd to keep in files/.
BASE = ("uav: {mass: 2.5}\nload: {mass: 0.25, length: 4.2}\n"
        "controller:\n  trajectory: {waypoints: [{p: [1, 0, -10]}]}\n")


def uavs_65():
    rows = "".join(f"  - {{mass: 2, initial: {{p: [{2 * k}, 0, -10]}}}}\n" for k in range(65))
    return ("model: multibody\nsim: {duration: 1, dt: 0.001}\nuavs:\n" + rows +
            "load: {mass: 0.5}\n")


def deep_block(levels):
    return "".join(" " * i + "a:\n" for i in range(levels)) + " " * levels + "b: 1\n"


GENERATED = {
    "deep_flow": ("deep_flow.yaml", lambda: "[" * 10000),
    "deep_maps": ("deep_maps.yaml", lambda: "{a: " * 10000),
    "deep_block": ("deep_block.yaml", lambda: deep_block(1000)),
    "nul_byte": ("nul_byte.yaml", lambda: "uav: {mass: 2.5}\n\0load: {mass: 1}\n"),
    "invalid_utf8_key": ("invalid_utf8_key.yaml", lambda: BASE.encode() + b"\xff\xfe: 1\n"),
    "too_big": ("too_big.yaml", lambda: BASE + ("# " + "x" * 1000 + "\n") * 17000),
    "long_value": ("long_value.yaml",
                   lambda: BASE.replace("mass: 2.5", "mass: " + "a" * 200000)),
    # (YAML allows implicit keys of at most 1024 characters.)
    "long_key": ("long_key.yaml", lambda: BASE + "b" * 1000 + ": 1\n"),
    "uavs_65": ("uavs_65.yaml", uavs_65),
    # No name: the default is the file's stem, here "." (the file is "..yaml").
    "dot_stem": ("stem/..yaml", lambda: BASE),
}


def parse_cases(path):
    cases = []
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            if "|" not in line:
                sys.exit(f"{path}:{n}: expected 'ID | ARGS'")
            cid, args = line.split("|", 1)
            cases.append((cid.strip(), args.strip()))
    return cases


def shorten(s, n=160):
    return s if len(s) <= n else s[:n] + f"...({len(s)} characters)"


def main():
    argv = [a for a in sys.argv[1:] if a != "-v"]
    verbose = "-v" in sys.argv[1:]
    if len(argv) != 3:
        sys.exit(__doc__)
    slung, scen, tmp = (os.path.abspath(a) for a in argv)
    here = os.path.dirname(os.path.abspath(__file__))
    cases = parse_cases(os.path.join(here, "cases.txt"))
    shutil.rmtree(tmp, ignore_errors=True)
    gen = os.path.join(tmp, "gen")
    os.makedirs(os.path.join(gen, "a_folder.yaml"))
    regular = os.path.join(gen, "regular_file")
    with open(regular, "w") as f:
        f.write("not a folder\n")
    generated = {}
    for key, (name, make) in GENERATED.items():
        path = os.path.join(gen, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        data = make()
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        generated[key] = path

    ids = [c[0] for c in cases]
    dups = {i for i in ids if ids.count(i) > 1}
    if dups:
        sys.exit(f"cases.txt: duplicate case ids {sorted(dups)}")

    clean, other = 0, []
    for n, (cid, args) in enumerate(cases, 1):
        out = os.path.join(tmp, f"case_{n}")
        cwd = os.path.join(tmp, f"cwd_{n}")
        os.makedirs(cwd)

        def subst(m):
            k = m.group(1)
            if k == "files":
                return os.path.join(here, "files")
            if k == "scen":
                return scen
            if k == "out":
                return out
            if k == "dir":
                return os.path.join(gen, "a_folder.yaml")
            if k == "regular":
                return regular
            if k.startswith("gen:"):
                return generated[k[4:]]
            if k.startswith("long:"):
                return "n" * int(k[5:])
            if k.startswith("brackets:"):
                return "[" * int(k[9:])
            b = int(k[4:], 16)  # hex: one byte; above 0x7f as the OS passes raw bytes
            return chr(b) if b < 0x80 else chr(0xDC00 + b)

        cmd = [slung] + [PLACEHOLDER_RE.sub(subst, t) for t in shlex.split(args)]
        shown = shorten(" ".join(shlex.quote(shorten(c, 60)) for c in cmd), 400)
        try:
            p = subprocess.Popen(cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, start_new_session=True)
            try:
                so, se = p.communicate(timeout=TIMEOUT)
                rc = p.returncode
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                so, se = p.communicate()
                rc = f"killed after {TIMEOUT} s"
        except OSError as e:
            so, se, rc = b"", str(e).encode(), "could not start"

        problems = []
        if rc != 2:
            problems.append(f"exit {rc}")
        if so:
            problems.append(f"stdout {shorten(repr(so))}")
        try:
            text = se.decode("utf-8")
        except UnicodeDecodeError:
            text = se.decode("utf-8", "replace")
            problems.append("stderr is not UTF-8")
        lines = text.split("\n")
        if not text.endswith("\n") or len(lines) != 2:
            problems.append(f"stderr has {text.count(chr(10))} newlines, not exactly one line")
        line = lines[0]
        if not LINE_RE.match(line):
            problems.append("line does not match the message format")
        m = FILE_LINE_RE.match(line)
        if m and int(m.group(2)) < 1:
            problems.append(f"line number {m.group(2)}")
        if any(len(l) > MAX_LINE for l in lines):
            problems.append(f"a line of {max(len(l) for l in lines)} characters")
        if os.path.lexists(out):
            problems.append(f"created {out}")
        left = os.listdir(cwd)
        if left:
            problems.append(f"created {left} in the working folder")
        if not os.path.isfile(regular) or open(regular).read() != "not a folder\n":
            problems.append("changed the existing file named by --out")
            with open(regular, "w") as f:
                f.write("not a folder\n")
        if verbose:
            print(f"{cid}: {shorten(line, 400)}")
        if problems:
            other.append((cid, shown, problems, text))
        else:
            clean += 1
        shutil.rmtree(out, ignore_errors=True)
        shutil.rmtree(cwd, ignore_errors=True)

    print(f"{len(cases)} cases: {clean} clean exit 2, {len(other)} other")
    for cid, shown, problems, text in other:
        print(f"\n{cid}: {'; '.join(problems)}\n  $ {shown}")
        for l in text.rstrip("\n").split("\n")[:4]:
            print(f"  | {shorten(l, 300)}")
    return 1 if other else 0


if __name__ == "__main__":
    sys.exit(main())
