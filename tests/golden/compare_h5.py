#!/usr/bin/python3
"""Compares the HDF5 results of two runs of the same spec: every dataset and every attribute
present in both, exactly (byte for byte) or, for floating-point data, to a tolerance relative to
the dataset's largest magnitude: max |a - b| / max(|a|, |b|) <= R.

Usage: compare_h5.py DIR_A DIR_B [--rtol R]
Prints one line per file and the largest relative difference of x and v; exit 1 on a difference.
Attributes or datasets present in only one file are listed but do not fail the comparison
(a newer build may record more); a file present in only one directory fails it."""
import argparse
import os
import sys

import h5py
import numpy as np


def items(group, prefix=""):
    out = {}
    for k, v in group.items():
        path = prefix + "/" + k
        if isinstance(v, h5py.Group):
            out.update(items(v, path))
        else:
            out[path] = v
    return out


def attrs(group, prefix=""):
    out = {(prefix or "/", k): group.attrs[k] for k in group.attrs}
    for k, v in group.items():
        if isinstance(v, h5py.Group):
            out.update(attrs(v, prefix + "/" + k))
    return out


def differs(a, b, rtol):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return True, float("inf")
    if a.dtype.kind != "f":
        return not np.array_equal(a, b), 0.0
    if a.tobytes() == b.tobytes():
        return False, 0.0
    if not np.array_equal(np.isnan(a), np.isnan(b)):
        return True, float("inf")
    # Relative to the dataset's largest magnitude (the field's max norm): an element at rounding
    # level, such as a velocity component zero by symmetry, has no relative precision of its own.
    finite = ~np.isnan(a)
    if not finite.any():
        return False, 0.0
    scale = float(max(np.max(np.abs(a[finite])), np.max(np.abs(b[finite]))))
    rel = float(np.max(np.abs(a[finite] - b[finite]))) / scale if scale > 0 else 0.0
    return rel > rtol, rel


def compare_file(fa, fb, rtol):
    problems, notes, worst = [], [], {}
    with h5py.File(fa, "r") as A, h5py.File(fb, "r") as B:
        da, db = items(A), items(B)
        for path in sorted(set(da) | set(db)):
            if path not in da or path not in db:
                notes.append(f"dataset {path} only in {'A' if path in da else 'B'}")
                continue
            bad, rel = differs(da[path][()], db[path][()], rtol)
            name = path.rsplit("/", 1)[-1]
            if name in ("position", "velocity", "x", "v"):
                worst[name] = max(worst.get(name, 0.0), rel)
            if bad:
                problems.append(f"dataset {path}: max rel diff {rel:.3e}")
        aa, ab = attrs(A), attrs(B)
        for key in sorted(set(aa) | set(ab), key=str):
            if key not in aa or key not in ab:
                notes.append(f"attribute {key[0]}:{key[1]} only in {'A' if key in aa else 'B'}")
                continue
            bad, rel = differs(aa[key], ab[key], rtol)
            if bad:
                problems.append(f"attribute {key[0]}:{key[1]}: {aa[key]!r} != {ab[key]!r}")
    return problems, notes, worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=0.0, help="0: bit-identical")
    o = ap.parse_args()
    fa = sorted(f for f in os.listdir(o.a) if f.endswith(".h5"))
    fb = sorted(f for f in os.listdir(o.b) if f.endswith(".h5"))
    failed = False
    if fa != fb:
        print(f"  files differ: {sorted(set(fa) ^ set(fb))}")
        failed = True
    worst_all = {}
    for f in sorted(set(fa) & set(fb)):
        problems, notes, worst = compare_file(os.path.join(o.a, f), os.path.join(o.b, f), o.rtol)
        for k, v in worst.items():
            worst_all[k] = max(worst_all.get(k, 0.0), v)
        for p in problems:
            print(f"  {f}: {p}")
        for n in notes:
            print(f"  {f}: note: {n}")
        failed |= bool(problems)
    print("  largest relative difference: " + ", ".join(f"{k} {v:.3e}" for k, v in sorted(worst_all.items())))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
