#!/usr/bin/env python3
"""Bit-for-bit comparison of two results files of the same sweep.

Usage: compare_results.py A.h5 B.h5 [--ignore NAME ...]

Every dataset (values, dtype, shape) and every attribute of the sweep and of each run must be
equal, except those named by --ignore (matched against the last path component) and the ones that
describe the build or the clock: wall_s and git_commit. NaN equals NaN. Exits 0 when the files
agree, 1 with the first differences otherwise. Used to prove that a refactoring changed no
behaviour (docs/experiments.md).
"""

import argparse
import sys

import h5py
import numpy as np

ALWAYS_IGNORED = {"wall_s", "git_commit"}


def equal(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def walk(name, a, b, ignored, out):
    for key in sorted(set(a.attrs) | set(b.attrs)):
        if key in ignored:
            continue
        if key not in a.attrs or key not in b.attrs:
            out.append(f"{name} attribute {key}: only in {'B' if key not in a.attrs else 'A'}")
        elif not equal(a.attrs[key], b.attrs[key]):
            out.append(f"{name} attribute {key}: {a.attrs[key]!r} != {b.attrs[key]!r}")
    if isinstance(a, h5py.Dataset) or isinstance(b, h5py.Dataset):
        if not (isinstance(a, h5py.Dataset) and isinstance(b, h5py.Dataset)):
            out.append(f"{name}: a dataset in one file only")
        elif not equal(a[()], b[()]):
            out.append(f"{name}: values differ")
        return
    for key in sorted(set(a) | set(b)):
        if key in ignored:
            continue
        path = f"{name}/{key}"
        if key not in a or key not in b:
            out.append(f"{path}: only in {'B' if key not in a else 'A'}")
            continue
        walk(path, a[key], b[key], ignored, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--ignore", nargs="*", default=[])
    args = parser.parse_args()
    ignored = ALWAYS_IGNORED | set(args.ignore)
    out = []
    with h5py.File(args.a, "r") as a, h5py.File(args.b, "r") as b:
        walk("", a, b, ignored, out)
        runs = len(a["runs"]) if "runs" in a else 0
    if out:
        print(f"{len(out)} difference(s):", *out[:40], sep="\n  ")
        return 1
    print(f"identical: {runs} runs, every dataset and attribute (ignoring {sorted(ignored)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
