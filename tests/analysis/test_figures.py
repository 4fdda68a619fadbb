"""analysis/figures.py on a small results file made by the real binary: every figure the data
allows is written as PNG and PDF, and bad input gets exit code 2."""
import os
import subprocess
import sys

import h5py
import matplotlib.image
import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIGURES = os.path.join(ROOT, "analysis", "figures.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import results as R  # noqa: E402


def run_figures(*args):
    return subprocess.run([sys.executable, FIGURES, *args], capture_output=True, text=True)


def test_writes_the_paper_figures(tiny_results, tmp_path):
    r = run_figures(tiny_results, "--out", str(tmp_path / "figs"))
    assert r.returncode == 0, r.stderr
    written = set(r.stdout.split())
    for name in ("fig11_trajectories", "fig12_position", "fig14_effective_speed",
                 "fig15_settling_time", "fig16_overshoot", "fig17_gains"):
        for ext in ("png", "pdf"):
            path = str(tmp_path / "figs" / f"{name}.{ext}")
            assert path in written
            assert os.path.getsize(path) > 5000
    image = matplotlib.image.imread(str(tmp_path / "figs" / "fig12_position.png"))
    # A plot, not a blank page: many distinct colours.
    assert len(np.unique(image.reshape(-1, image.shape[-1]), axis=0)) > 50
    # No reward or wind axis in this sweep: those figures are not made.
    assert not (tmp_path / "figs" / "rewards_comparison.png").exists()


def test_reward_and_wind_figures_appear_with_their_axes(tiny_results, tmp_path):
    # Relabel the tiny sweep's seeds as a reward axis and a wind axis, as a sweep over them writes.
    path = tmp_path / "axes.h5"
    with open(tiny_results, "rb") as src, open(path, "wb") as dst:
        dst.write(src.read())
    with h5py.File(path, "r+") as f:
        for _, g, axes in R.runs(f):
            seed = int(g.attrs["seed"])
            g["axes"].attrs["reward.variant"] = ["paper", "dense"][seed]
            g["axes"].attrs["disturbances.wind_speed_max"] = ["0.0", "4.0"][seed]
    r = run_figures(str(path), "--out", str(tmp_path / "figs"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "figs" / "rewards_comparison.pdf").stat().st_size > 5000
    assert (tmp_path / "figs" / "wind_robustness.png").stat().st_size > 5000


def test_bad_input(tmp_path):
    r = run_figures(str(tmp_path / "missing.h5"), "--out", str(tmp_path))
    assert r.returncode == 2 and "no such file" in r.stderr
    junk = tmp_path / "junk.h5"
    junk.write_text("not hdf5")
    r = run_figures(str(junk), "--out", str(tmp_path))
    assert r.returncode == 2 and "not a readable HDF5 file" in r.stderr
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = 1
    r = run_figures(str(other), "--out", str(tmp_path))
    assert r.returncode == 2 and "not an airpilot results file" in r.stderr


def test_ci_matches_the_t_distribution():
    mean, half, n = R.mean_ci95([1.0, 2.0, 3.0, float("inf")])
    assert n == 3 and mean == pytest.approx(2.0)
    assert half == pytest.approx(4.303 * 1.0 / np.sqrt(3), rel=1e-4)
