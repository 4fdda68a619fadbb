"""Training chains: the runs of a study that share one training, drawn as one curve.

With the training store (docs/experiments.md) the runs of one seed that differ only in what the
training does not depend on ([run], [evaluation], [render], `train.timesteps`,
`train.checkpoint_interval`) are one training: the run of budget T holds the chain's periodic
evaluations (`training/evaluations`) up to T, a prefix of the largest budget's. So a chain is
drawn once: the mean over seeds of its periodic evaluations, the 95 % band, the budgets marked on
it, and each budget's own evaluation (`evaluation/summary`) as a point with its 95 % interval.
analysis/figures.py (Fig. 14-16) and analysis/reproduction.py (docs/reproduction_curves.png)
both draw through this module.
"""
import numpy as np

from results import mean_ci95

# Config keys (dotted, as in a run's axes) that the training does not depend on.
NOT_TRAINING = ("run.", "evaluation.", "render.", "train.timesteps", "train.checkpoint_interval")
POINT_MARKERS = ("D", "s", "^", "v", "P", "X")


def trains(key):
    """Whether the training depends on the dotted config key."""
    return not any(key == k or (k.endswith(".") and key.startswith(k)) for k in NOT_TRAINING)


def seed_curves(by_seed):
    """{seed: [(steps, values) of each run of that seed in the chain]} -> (steps, values): the
    union of the runs' evaluation steps and one row per seed (NaN where none of its runs
    evaluated). The runs of a seed hold prefixes of one training; where they overlap the longest
    run's value is taken."""
    steps = sorted({int(s) for curves in by_seed.values() for st, _ in curves for s in st})
    index = {s: i for i, s in enumerate(steps)}
    values = np.full((len(by_seed), len(steps)), np.nan)
    for row, seed in enumerate(sorted(by_seed)):
        for st, v in sorted(by_seed[seed], key=lambda c: len(c[0])):
            for s, x in zip(st, v):
                values[row, index[int(s)]] = float(x)
    return np.asarray(steps, dtype=float), values


def draw_chain(ax, steps, values, budgets, colour, label, mark_label="budgets"):
    """One chain on ax: the mean over seeds (rows of values) against steps, its 95 % band, and
    its budgets marked on the line (open circles). Returns the line."""
    mean, half, n = mean_ci95(values, axis=0)
    line, = ax.plot(steps, mean, color=colour, label=f"{label} ({values.shape[0]} seeds)", gid="chain")
    ax.fill_between(steps, mean - np.nan_to_num(half), mean + np.nan_to_num(half), color=colour,
                    alpha=0.2, lw=0, gid="band")
    finite = np.isfinite(mean)
    marked = [b for b in budgets if finite.any() and steps[finite][0] <= b <= steps[finite][-1]]
    if marked:
        ax.plot(marked, np.interp(marked, steps[finite], mean[finite]), ls="none", marker="o",
                ms=8, mfc="white", mec=colour, mew=1.5, zorder=3, label=mark_label or "_nolegend_",
                gid="budgets")
    return line


def draw_points(ax, per_budget, colour, label, marker="D", shift=0.0):
    """Each budget's own evaluation as a point: mean and 95 % interval over seeds of
    per_budget[budget] (a list of values), drawn at budget + shift (steps)."""
    bs = sorted(b for b, v in per_budget.items() if np.isfinite(mean_ci95(v)[0]))
    if not bs:
        return None
    stats = [mean_ci95(per_budget[b]) for b in bs]
    mean = np.array([s[0] for s in stats], dtype=float)
    half = np.nan_to_num(np.array([s[1] for s in stats], dtype=float))
    bars = ax.errorbar(np.asarray(bs, dtype=float) + shift, mean, yerr=half, fmt=marker, ms=5,
                       color=colour, capsize=2, lw=1, label=label, zorder=4)
    bars.lines[0].set_gid("points")
    return bars


def shifts(count, budgets):
    """x offsets (steps) that keep `count` point series at the same budgets apart."""
    width = 0.012 * (max(budgets) if budgets else 1)
    return [(i - (count - 1) / 2) * width for i in range(count)]


def mark_budget_axis(ax, budgets):
    """The budgets as the x ticks."""
    if budgets:
        ax.set_xticks(budgets, [f"{b:,}" for b in budgets], fontsize=7, rotation=30,
                      ha="right", rotation_mode="anchor")
        ax.set_xlim(0, max(budgets) * 1.04)
