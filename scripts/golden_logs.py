#!/usr/bin/env python3
"""Writes the golden log columns (tests/golden/log_columns.tsv) from run folders.

usage: golden_logs.py OUT.tsv RUN_DIR [RUN_DIR ...]
One line per column of each run's log.csv: scenario (the folder's name), column name, rows, and
the FNV-1a 64-bit hash of the column's values as little-endian IEEE doubles (the values the CSV
prints exactly). tests/test_golden_logs.cpp runs every listed scenario and requires each listed
column to hash the same: a number that moves fails. Regenerate only when an issue asks for a
change in behaviour, and name the scenarios that changed in the closing note.
"""
import os
import struct
import sys

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
MASK = (1 << 64) - 1


def fnv(h, data):
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & MASK
    return h


def columns(path):
    with open(path) as f:
        head = f.readline().rstrip("\n").split(",")
        hashes = [FNV_OFFSET] * len(head)
        rows = 0
        for line in f:
            for i, v in enumerate(line.rstrip("\n").split(",")):
                hashes[i] = fnv(hashes[i], struct.pack("<d", float(v)))
            rows += 1
    return head, hashes, rows


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip())
        return 2
    out = []
    for d in argv[1:]:
        name = os.path.basename(os.path.normpath(d))
        head, hashes, rows = columns(os.path.join(d, "log.csv"))
        out += [f"{name}\t{c}\t{rows}\t{h:016x}" for c, h in zip(head, hashes)]
    with open(argv[0], "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"wrote {argv[0]}: {len(out)} columns of {len(argv) - 1} runs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
