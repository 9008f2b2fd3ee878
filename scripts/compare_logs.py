#!/usr/bin/env python3
"""Compares two run folders' log.csv column by column, by name, as text (bit for bit).

usage: compare_logs.py OLD_DIR NEW_DIR [OLD_DIR NEW_DIR ...]
Every column of the old log must exist in the new one with the same values in every row; new
columns are allowed. Prints one line per pair and exits 1 when any pair differs.
"""
import csv
import sys


def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return head, {name: [r[i] for r in body] for i, name in enumerate(head)}


def compare(old_dir, new_dir):
    old_head, old = columns(old_dir + "/log.csv")
    new_head, new = columns(new_dir + "/log.csv")
    missing = [n for n in old_head if n not in new]
    if missing:
        return f"missing columns {missing[:5]}"
    moved = [n for n in old_head if old[n] != new[n]]
    if moved:
        n = moved[0]
        i = next(k for k, (a, b) in enumerate(zip(old[n], new[n])) if a != b) \
            if len(old[n]) == len(new[n]) else -1
        return f"{len(moved)} columns differ, first {n} at row {i}"
    added = len(new_head) - len(old_head)
    return f"identical: {len(old_head)} columns x {len(old[old_head[0]])} rows, {added} new columns"


def main(argv):
    if len(argv) < 2 or len(argv) % 2:
        print(__doc__.strip())
        return 2
    bad = 0
    for a, b in zip(argv[0::2], argv[1::2]):
        r = compare(a, b)
        bad |= not r.startswith("identical")
        print(f"{b}: {r}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
