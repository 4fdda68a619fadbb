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


# A study whose runs share trainings (the training store): per wind speed one chain, its runs of
# budget T holding the chain's periodic evaluations up to T, each flown to fixed and random
# targets. Values are made so that every drawn number can be checked.
BUDGETS = (256, 512, 1024)
WINDS = ("0.0", "4.0")
TARGETS = ("fixed", "random")
STUDY_SEEDS = 3
INTERVAL = 256
SUMMARY = ("effective_speed_mps", "settling_time_s", "overshoot_m", "nav_error_m")


def chain_value(wind, seed, step):
    """A training evaluation: the same for every budget's run of the seed (one training)."""
    return 0.3 + float(wind) * 0.05 + 0.01 * seed + step / 4096


def final_value(wind, targets, seed, budget):
    return 0.5 + float(wind) * 0.05 + (0.1 if targets == "fixed" else 0.0) + 0.02 * seed + budget / 8192


def write_chain_study(path):
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "airpilot-results"
        runs = f.create_group("runs")
        index = 0
        for wind in WINDS:
            for targets in TARGETS:
                for budget in BUDGETS:
                    for seed in range(STUDY_SEEDS):
                        g = runs.create_group(f"{index:016x}")
                        g.attrs.update(status="complete", index=index, controller="airpilot", seed=seed,
                                       wall_s=1.0)
                        g.create_group("axes").attrs.update({
                            "disturbances.wind_speed_max": wind, "evaluation.targets": targets,
                            "train.timesteps": str(budget), "run.seed": str(seed)})
                        g["config_toml"] = (f"[train]\ntimesteps = {budget}\n[run]\nseed = {seed}\n"
                                            f"controller = \"airpilot\"\n").encode()
                        steps = np.arange(INTERVAL, budget + 1, INTERVAL, dtype=float)
                        e = g.create_group("training/evaluations")
                        e.attrs["columns"] = "timestep," + ",".join(SUMMARY)
                        e["timestep"] = steps
                        for m in SUMMARY:
                            e[m] = np.array([chain_value(wind, seed, s) for s in steps])
                        v = final_value(wind, targets, seed, budget)
                        g.create_group("evaluation/summary").attrs.update({m: v for m in SUMMARY})
                        index += 1


def by_gid(ax, gid):
    return [a for a in ax.get_children() if a.get_gid() == gid]


def test_a_chain_is_one_curve_with_its_budgets_marked_and_each_budgets_evaluations_as_points(tmp_path):
    import figures as F
    path = tmp_path / "chains.h5"
    write_chain_study(path)
    with h5py.File(path, "r") as f:
        drawn = F.training_figures(f)
    assert [name for name, _ in drawn] == ["fig14_effective_speed", "fig15_settling_time",
                                          "fig16_overshoot"]
    all_steps = np.arange(INTERVAL, BUDGETS[-1] + 1, INTERVAL)
    for name, fig in drawn:
        ax = fig.axes[0]
        chains = by_gid(ax, "chain")
        # One line per chain (wind speed), not one per budget; its band; its budgets on it.
        assert len(chains) == len(WINDS), name
        assert len(by_gid(ax, "band")) == len(WINDS)
        marks = by_gid(ax, "budgets")
        assert len(marks) == len(WINDS)
        points = by_gid(ax, "points")
        assert len(points) == len(WINDS) * len(TARGETS)
        for wind, line, mark in zip(WINDS, chains, marks):
            assert f"wind_speed_max={wind}" in line.get_label()
            np.testing.assert_array_equal(line.get_xdata(), all_steps)
            expected = [np.mean([chain_value(wind, s, t) for s in range(STUDY_SEEDS)]) for t in all_steps]
            np.testing.assert_allclose(line.get_ydata(), expected)
            np.testing.assert_array_equal(mark.get_xdata(), BUDGETS)
            np.testing.assert_allclose(mark.get_ydata(), np.interp(BUDGETS, all_steps, expected))
            assert mark.get_linestyle() == "None"
        for k, p in enumerate(points):
            wind, targets = WINDS[k // len(TARGETS)], TARGETS[k % len(TARGETS)]
            # At the budgets (set apart a little so that the series do not hide each other).
            np.testing.assert_allclose(p.get_xdata(), BUDGETS, atol=0.05 * BUDGETS[-1])
            assert p.get_linestyle() == "None"
            expected = [np.mean([final_value(wind, targets, s, b) for s in range(STUDY_SEEDS)])
                        for b in BUDGETS]
            np.testing.assert_allclose(p.get_ydata(), expected)
        labels = ax.get_legend_handles_labels()[1]
        assert any("targets=fixed" in label for label in labels)
        assert any("budgets" in label for label in labels)
        assert [t.get_text() for t in ax.get_xticklabels()] == [f"{b:,}" for b in BUDGETS]
        F.plt.close(fig)
