#!/usr/bin/env python3
"""Compares two `safenav bench paper --out DIR` directories column by column.

usage: scripts/paper-csv-diff.py BEFORE_DIR AFTER_DIR [--profile paper]

For every main CSV (not *-timing.csv) in BEFORE_DIR, the columns both files have are compared
row by row (rows are in the same deterministic order); columns only in AFTER_DIR are listed as
new. With --profile NAME only rows of that profile are compared. Exit status 1 when a shared
column differs or the row keys differ, so it can gate a change that must not alter old results.
"""
import csv
import pathlib
import sys


def rows(path):
    with open(path, newline="") as f:
        r = list(csv.reader(f))
    return r[0], r[1:]


def main():
    args = sys.argv[1:]
    profile = None
    if "--profile" in args:
        i = args.index("--profile")
        profile = args[i + 1]
        del args[i : i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    before, after = map(pathlib.Path, args)
    bad = 0
    for b in sorted(before.glob("*.csv")):
        if b.name.endswith("-timing.csv"):
            continue
        a = after / b.name
        if not a.exists():
            print(f"{b.name}: missing in {after}")
            bad += 1
            continue
        hb, rb = rows(b)
        ha, ra = rows(a)
        shared = [c for c in hb if c in ha]
        new = [c for c in ha if c not in hb]
        gone = [c for c in hb if c not in ha]
        if profile is not None:
            pb, pa = hb.index("profile"), ha.index("profile")
            rb = [r for r in rb if r[pb] == profile]
            ra = [r for r in ra if r[pa] == profile]
        diffs = 0
        if len(rb) != len(ra):
            print(f"{b.name}: {len(rb)} rows before, {len(ra)} after")
            diffs += 1
        for k, (x, y) in enumerate(zip(rb, ra)):
            for c in shared:
                if x[hb.index(c)] != y[ha.index(c)]:
                    diffs += 1
                    if diffs <= 5:
                        print(f"{b.name} row {k + 1} {c}: {x[hb.index(c)]!r} -> {y[ha.index(c)]!r}")
        status = "same" if diffs == 0 and not gone else f"{diffs} differences"
        print(
            f"{b.name}: {len(ra)} rows, {len(shared)} shared columns {status}"
            + (f"; new columns: {', '.join(new)}" if new else "")
            + (f"; removed columns: {', '.join(gone)}" if gone else "")
        )
        bad += diffs + len(gone)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
