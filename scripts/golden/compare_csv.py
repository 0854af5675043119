#!/usr/bin/env python3
"""Compares CSV tables against the golden baseline with its rule (standard library only).

    python compare_csv.py OLD NEW [--glob 'fryba_*.csv'] [--glob 'physics_*.csv']

OLD and NEW are two CSV files, or two directories (then every OLD/<glob> file must exist in
NEW with the same name; default globs: fryba_*.csv and physics_*.csv, i.e. the dumps of
scripts/golden/fryba_dump.rs; the fmu_*.csv are checked by fmu_runs.py --check, which
re-simulates). Exit status 1 on any failure.

Rule, per file and per column of the OLD file (the same as fmu_runs.py):
  max |new - old| <= 1e-9 * max |old| over the rows; a column whose old values are all
  exactly 0 must stay within 1e-12 absolute; non-numeric cells (labels) must be equal; the row
  count and the column names must be the same (extra NEW columns are reported, not failed).
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

REL_TOL = 1e-9
ZERO_ABS_TOL = 1e-12


def _read(path: Path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def _num(s: str):
    try:
        return float(s)
    except ValueError:
        return None


def compare_files(old_path: Path, new_path: Path):
    """Returns (worst relative difference, worst column, failures, notes)."""
    old_names, old = _read(old_path)
    new_names, new = _read(new_path)
    failures, notes = [], []
    extra = [n for n in new_names if n not in old_names]
    if extra:
        notes.append(f"columns not in the baseline (not compared): {extra}")
    if len(old) != len(new):
        return math.inf, "-", [f"row count {len(new)} != baseline {len(old)}"], notes
    worst, worst_col = 0.0, "-"
    for j, name in enumerate(old_names):
        if name not in new_names:
            failures.append(f"{name}: missing")
            continue
        k = new_names.index(name)
        a = [r[k] for r in new]
        b = [r[j] for r in old]
        fa, fb = [_num(x) for x in a], [_num(x) for x in b]
        if any(x is None for x in fb):
            if a != b:
                failures.append(f"{name}: labels differ")
            continue
        if any(x is None for x in fa) or not all(map(math.isfinite, fa + fb)):
            failures.append(f"{name}: non-numeric or non-finite values")
            continue
        diff = max((abs(x - y) for x, y in zip(fa, fb)), default=0.0)
        peak = max((abs(y) for y in fb), default=0.0)
        if peak > 0.0:
            rel = diff / peak
            if not diff <= REL_TOL * peak:
                failures.append(f"{name}: max |new - old| = {diff:.3e} = {rel:.3e} of the peak "
                                f"{peak:.6g} (limit {REL_TOL:g})")
        else:
            rel = diff
            if not diff <= ZERO_ABS_TOL:
                failures.append(f"{name}: baseline exactly 0, max |new| = {diff:.3e}")
        if rel > worst:
            worst, worst_col = rel, name
    return worst, worst_col, failures, notes


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--glob", action="append", default=None)
    args = ap.parse_args(argv)
    if args.old.is_dir():
        globs = args.glob or ["fryba_*.csv", "physics_*.csv"]
        olds = sorted({p for g in globs for p in args.old.glob(g)})
        pairs = [(p, args.new / p.name) for p in olds]
    else:
        pairs = [(args.old, args.new)]
    n_fail = 0
    for old, new in pairs:
        if not new.is_file():
            print(f"{old.name}: FAIL missing in {new.parent}")
            n_fail += 1
            continue
        worst, col, failures, notes = compare_files(old, new)
        print(f"{old.name}: {'FAIL' if failures else 'ok'}, worst {col} {worst:.3e}")
        for n in notes:
            print(f"    note: {n}")
        for f in failures:
            print(f"    FAIL {f}")
        n_fail += bool(failures)
    print(f"compare_csv: {len(pairs) - n_fail} of {len(pairs)} files pass"
          + (f", {n_fail} FAIL" if n_fail else ""))
    return 1 if n_fail or not pairs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
