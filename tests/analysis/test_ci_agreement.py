"""The 95 % confidence intervals of `airpilot report --json` (experiments/results/statistics.cc)
and of analysis/results.py's mean_ci95 agree on the same results file: one formula (two-sided
Student t on the mean, sample standard deviation with n - 1) in both languages. A change of
either side's formula (a rounded t table, a normal 1.96, ddof 0) fails here."""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import results as R  # noqa: E402

# Close to the bisection's tolerance (1e-12 relative on t), far below any formula change (the old
# Python table differed by 2e-5 relative at df = 1, ddof = 0 by 29 % at n = 2).
RTOL = 1e-9


def report(airpilot, path):
    r = subprocess.run([airpilot, "report", str(path), "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def python_groups(path):
    """Per group (the report's keys: controller and every swept key but the seed) and metric, the
    summary values of its runs, as analysis reads them."""
    groups = {}
    with h5py.File(path, "r") as f:
        for _, g, axes in R.runs(f):
            key = R.group_key(axes)
            for metric, value in R.summary(g).items():
                groups.setdefault(key, {}).setdefault(metric, []).append(value)
    return groups


def assert_agree(airpilot, path):
    cpp = report(airpilot, path)
    py = python_groups(path)
    assert len(cpp["groups"]) == len(py)
    compared = 0
    for group in cpp["groups"]:
        key = tuple(sorted(group["keys"].items()))
        for metric, stats in group["metrics"].items():
            mean, half, n = R.mean_ci95(py[key][metric])
            assert stats["n"] == int(n), (key, metric)
            if n == 0:
                assert stats["mean"] is None
                continue
            assert stats["mean"] == pytest.approx(float(mean), rel=RTOL, abs=1e-12), (key, metric)
            if n < 2:
                assert stats["ci95"] is None and math.isnan(half)
                continue
            assert stats["ci95"] == pytest.approx(float(half), rel=RTOL, abs=1e-12), (key, metric)
            compared += stats["ci95"] > 0
    return compared


def test_ci_agrees_on_a_real_sweep(airpilot, tiny_results):
    assert_agree(airpilot, tiny_results)


def test_ci_agrees_on_spread_values(airpilot, tiny_results, tmp_path):
    # One group of all six runs (df = 5) with spread values and an infinite settling time, which
    # both sides leave out.
    path = tmp_path / "spread.h5"
    shutil.copyfile(tiny_results, path)
    rng = np.random.default_rng(7)
    with h5py.File(path, "r+") as f:
        for i, (_, g, _) in enumerate(R.runs(f)):
            g.attrs["controller"] = "fixed-pid"
            summary = g["evaluation/summary"].attrs
            for metric in list(summary.keys()):
                summary[metric] = float(rng.normal(1.0, 0.5))
            if i == 0:
                summary["settling_time_s"] = float("inf")
    assert assert_agree(airpilot, path) > 5


def test_t_quantiles_match_the_tables():
    # Tabulated t_{0.975, df} (4 decimals): the Python port of the C++ quantile is a quantile.
    for df, t in ((1, 12.7062), (2, 4.3027), (5, 2.5706), (9, 2.2622), (30, 2.0423),
                  (1000, 1.9623)):
        assert R.t975(df) == pytest.approx(t, abs=1e-4)
    assert math.isnan(R.t975(0))
