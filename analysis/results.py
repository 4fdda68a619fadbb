"""Reading airpilot results files (docs/hdf5.md) with h5py and numpy only.

Every function takes an open h5py.File; nothing here depends on the C++ code.
"""
import math
import warnings

import numpy as np

def _beta_continued_fraction(a, b, x):
    """Continued fraction of I_x(a, b) by the modified Lentz method."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) >= tiny else tiny)
    h = d
    for m in range(1, 301):
        m2 = 2.0 * m
        for aa in (m * (b - m) * x / ((a + m2 - 1.0) * (a + m2)),
                   -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0))):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) >= tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) >= tiny else tiny
            delta = d * c
            h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def incomplete_beta(a, b, x):
    """The regularised incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x)
                     + b * math.log1p(-x))
    # The continued fraction converges fast for x < (a + 1) / (a + b + 2); use symmetry otherwise.
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _beta_continued_fraction(a, b, x) / a
    return 1.0 - front * _beta_continued_fraction(b, a, 1.0 - x) / b


def student_t_quantile(p, df):
    """The p-quantile of Student's t with df degrees of freedom, by bisection on its CDF.

    The same algorithm as experiments/results/statistics.cc (StudentTQuantile), so that the
    report's and the figures' intervals agree; tests/analysis/test_ci_agreement.py checks it.
    """
    def cdf(t):
        tail = 0.5 * incomplete_beta(0.5 * df, 0.5, df / (df + t * t))
        return 1.0 - tail if t >= 0 else tail

    lo, hi = -1e7, 1e7
    for _ in range(200):
        if hi - lo <= 1e-12 * max(1.0, abs(hi)):
            break
        mid = 0.5 * (lo + hi)
        if cdf(mid) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def t975(df):
    """t_{0.975, df}: the factor of the two-sided 95 % interval; NaN for df < 1."""
    if df < 1:
        return float("nan")
    return student_t_quantile(0.975, df)


def mean_ci95(values, axis=0):
    """Mean and half-width of the two-sided 95 % Student-t interval of the mean over `axis`
    (sample standard deviation, n - 1), ignoring non-finite values: the formula of
    MeanWithCi95 in experiments/results/statistics.cc."""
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
