#!/usr/bin/env python3
"""Compares two airpilot results files group by group, dataset by dataset, attribute by attribute.

    python3 analysis/compare.py a.h5 b.h5 [--ignore wall_s ...] [--runs-by-index]

Exit 0 if they hold the same data, 1 (listing the differences) if not. Attributes, datasets and
groups named by --ignore (default: wall_s, the only field that differs between identical runs)
are skipped. --runs-by-index pairs the runs of the two files by their `index` attribute (their
place in the sweep) instead of their group names, the run ids: for two builds whose id rule
differs (then --ignore id inputs sweep_id ... names the intended differences).
"""
import argparse
import sys

import h5py
import numpy as np


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def children(group, by_index):
    """A group's members by name; /runs' by their index attribute where by_index."""
    if by_index and group.name == "/runs":
        return {f"index {group[k].attrs['index']}": group[k] for k in group}
    return {k: group[k] for k in group}


def compare(a, b, ignore, path="/", out=None, by_index=False):
    out = [] if out is None else out
    for name in sorted(set(a.attrs) | set(b.attrs)):
        if name in ignore:
            continue
        if name not in a.attrs or name not in b.attrs:
            out.append(f"{path}@{name}: only in {'the first' if name in a.attrs else 'the second'}")
        elif not same_value(a.attrs[name], b.attrs[name]):
            out.append(f"{path}@{name}: {a.attrs[name]!r} != {b.attrs[name]!r}")
    if isinstance(a, h5py.Dataset) or isinstance(b, h5py.Dataset):
        if not (isinstance(a, h5py.Dataset) and isinstance(b, h5py.Dataset)):
            out.append(f"{path}: a dataset in one file only")
        elif not same_value(a[()], b[()]):
            out.append(f"{path}: values differ")
        return out
    ca, cb = children(a, by_index), children(b, by_index)
    for name in sorted(set(ca) | set(cb)):
        if name in ignore:
            continue
        child = f"{path.rstrip('/')}/{name}"
        if name not in ca or name not in cb:
            out.append(f"{child}: only in {'the first' if name in ca else 'the second'}")
            continue
        compare(ca[name], cb[name], ignore, child, out, by_index)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("first")
    p.add_argument("second")
    p.add_argument("--ignore", nargs="*", default=["wall_s"],
                   help="names of attributes, datasets and groups to skip")
    p.add_argument("--runs-by-index", action="store_true",
                   help="pair the runs by their index attribute, not their ids")
    args = p.parse_args(argv)
    with h5py.File(args.first, "r") as a, h5py.File(args.second, "r") as b:
        differences = compare(a, b, set(args.ignore), by_index=args.runs_by_index)
    for d in differences[:50]:
        print(d)
    if differences:
        print(f"{len(differences)} difference(s)")
        return 1
    print("same data")
    return 0


if __name__ == "__main__":
    sys.exit(main())
