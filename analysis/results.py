"""Reading airpilot results files (docs/hdf5.md) with h5py and numpy only.

Every function takes an open h5py.File; nothing here depends on the C++ code.
"""
import math
import warnings

import numpy as np

# Two-sided 95 % Student t quantiles t_{0.975, df}, df = 1..30; beyond, the normal's 1.96 plus
# the first correction term (error < 0.001 for df > 30).
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t975(df):
    if df < 1:
        return float("nan")
    if df <= 30:
        return _T975[df - 1]
    return 1.959964 + 2.3735 / df


def mean_ci95(values, axis=0):
    """Mean and 95 % CI half-width over `axis`, ignoring non-finite values."""
    a = np.asarray(values, dtype=float)
    a = np.where(np.isfinite(a), a, np.nan)
    n = np.sum(np.isfinite(a), axis=axis)
    # One seed has no spread: its half-width is NaN, said by the value rather than a warning.
    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(a, axis=axis) if a.size else np.nan
        sd = np.nanstd(a, axis=axis, ddof=1) if a.size else np.nan
        tq = np.vectorize(lambda k: t975(int(k) - 1) if k >= 2 else float("nan"))(n)
        half = tq * sd / np.sqrt(n)
    return mean, half, n


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def runs(f, status="complete"):
    """The run groups of a file, in the sweep's order, as (id, group, axes dict)."""
    out = []
    for run_id, g in f["runs"].items():
        if status and text(g.attrs["status"]) != status:
            continue
        axes = {k: text(v) for k, v in g["axes"].attrs.items()}
        axes["run.controller"] = text(g.attrs["controller"])
        out.append((int(g.attrs["index"]), run_id, g, axes))
    out.sort(key=lambda r: r[0])
    return [(run_id, g, axes) for _, run_id, g, axes in out]


def table(group):
    """A table group -> dict of column name -> numpy array (pandas.DataFrame(table(g)) works)."""
    columns = text(group.attrs["columns"]).split(",") if text(group.attrs["columns"]) else []
    return {c: group[c][()] for c in columns}


def summary(g):
    return {k: float(v) for k, v in g["evaluation/summary"].attrs.items()}


def group_key(axes, drop=("run.seed",)):
    return tuple(sorted((k, v) for k, v in axes.items() if k not in drop))


def label(key, drop=()):
    parts = [f"{k.split('.')[-1]}={v}" for k, v in key if k not in drop]
    return ", ".join(parts) if parts else "all"


def swept_keys(f):
    keys = set()
    for _, _, axes in runs(f):
        keys.update(k for k in axes if k != "run.seed")
    return keys


def axis_values(f, key):
    values = []
    for _, _, axes in runs(f):
        if key in axes and axes[key] not in values:
            values.append(axes[key])
    return values


def is_number(s):
    try:
        return math.isfinite(float(s))
    except ValueError:
        return False
