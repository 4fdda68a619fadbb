#!/usr/bin/env python3
"""Regenerates the paper's figures, and the sweep comparisons, from an airpilot results file.

    python3 analysis/figures.py results.h5 --out DIR

Reads only the HDF5 file (docs/hdf5.md). Writes PNG and PDF of each figure the file has data
for, and prints what it wrote:
  fig11_trajectories     3D paths of PID baselines and AirPilot to the same target (Fig. 11-13)
  fig12_position         x, y, z against time on that leg (Fig. 11-13)
  fig14_effective_speed  EffectiveSpeed against training timesteps: one curve per training chain
                         (the runs that share a training, analysis/chains.py), mean and 95 % band
                         over seeds, its budgets marked, each budget's evaluation as points
  fig15_settling_time    settling time, the same way (Fig. 15)
  fig16_overshoot        overshoot, the same way (Fig. 16)
  fig17_gains            Kp, Ki, Kd against time on a leg, with the position error (Fig. 17)
  rewards_comparison     bars with 95 % CIs per reward variant and controller (a reward.variant axis)
  wind_robustness        metrics against mean wind speed per controller (a wind_speed_max axis)
"""
import argparse
import os
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chains as C  # noqa: E402
import results as R  # noqa: E402

CONTROLLER_COLOURS = {"px4-default": "tab:red", "fixed-pid": "tab:orange", "tuned-pid": "tab:purple",
                      "steady-state": "tab:green", "airpilot": "tab:blue", "pure-drl": "tab:gray"}
WIND_KEY = "disturbances.wind_speed_max"
REWARD_KEY = "reward.variant"


def save(fig, out_dir, name, written):
    for ext in ("png", "pdf"):
        path = os.path.join(out_dir, f"{name}.{ext}")
        fig.savefig(path, dpi=150, bbox_inches="tight")
        written.append(path)
    plt.close(fig)


TRAINING_FIGURES = (("fig14_effective_speed", "effective_speed_mps", "EffectiveSpeed", "m/s", 14),
                    ("fig15_settling_time", "settling_time_s", "settling time", "s", 15),
                    ("fig16_overshoot", "overshoot_m", "overshoot", "m", 16))


def training_chains(f):
    """The AirPilot runs by training chain (analysis/chains.py): chain key -> {"curves": {seed:
    [training/evaluations table of each run]}, "points": {evaluation key: {budget: [summary of
    each run]}}, "budgets": the runs' train.timesteps}."""
    out = {}
    for _, g, axes in R.runs(f):
        if axes["run.controller"] != "airpilot" or "training/evaluations" not in g:
            continue
        t = R.table(g["training/evaluations"])
        if len(t.get("timestep", [])) == 0:
            continue
        config = tomllib.loads(R.text(g["config_toml"][()]))
        budget = int(config["train"]["timesteps"])
        key = tuple(sorted((k, v) for k, v in axes.items() if C.trains(k)))
        evaluation = tuple(sorted((k, v) for k, v in axes.items() if k.startswith("evaluation.")))
        chain = out.setdefault(key, {"curves": {}, "points": {}, "budgets": set()})
        chain["curves"].setdefault(int(g.attrs["seed"]), []).append(t)
        chain["points"].setdefault(evaluation, {}).setdefault(budget, []).append(R.summary(g))
        chain["budgets"].add(budget)
    return out


def training_figures(f):
    """Fig. 14-16 as (name, figure): per training chain one curve of the periodic evaluations
    (mean and 95 % band over seeds) with its budgets marked, and each budget's evaluation of
    its runs as points with 95 % intervals, one series per evaluation setting."""
    chains = training_chains(f)
    if not chains:
        return []
    budgets = sorted({b for c in chains.values() for b in c["budgets"]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    out = []
    for name, metric, words, unit, fig_no in TRAINING_FIGURES:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        series = sum(len(c["points"]) for c in chains.values())
        offsets = iter(C.shifts(series, budgets))
        for i, (key, chain) in enumerate(chains.items()):
            colour = colours[i % len(colours)]
            name_ = R.label(key) if key else "AirPilot"
            steps, values = C.seed_curves({s: [(t["timestep"], t[metric]) for t in tables]
                                           for s, tables in chain["curves"].items()})
            C.draw_chain(ax, steps, values, sorted(chain["budgets"]), colour,
                         f"{name_}: periodic evaluations in training",
                         "the study's budgets" if i == 0 else None)
            for j, (evaluation, per_budget) in enumerate(chain["points"].items()):
                where = R.label(evaluation) if evaluation else "its evaluation"
                C.draw_points(ax, {b: [s[metric] for s in v] for b, v in per_budget.items()},
                              colour, f"{name_}: final evaluation at each budget, {where}",
                              C.POINT_MARKERS[j % len(C.POINT_MARKERS)], next(offsets))
        C.mark_budget_axis(ax, budgets)
        ax.set_xlabel("training timesteps (ticks at the study's budgets)")
        ax.set_ylabel(f"{words} ({unit})")
        ax.set_title(f"AirPilot during training (cf. paper Fig. {fig_no})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
        out.append((name, fig))
    return out


def training_curves(f, out_dir, written):
    for name, fig in training_figures(f):
        save(fig, out_dir, name, written)


def flights_to_one_target(f):
    """Leg 0 of each controller's run at the lowest seed, preferring the fixed-target runs."""
    chosen = {}
    for _, g, axes in R.runs(f):
        if "trajectories/leg_0" not in g:
            continue
        fixed = axes.get("evaluation.targets") == "fixed"
        seed = int(g.attrs["seed"])
        rank = (0 if fixed else 1, seed)
        c = axes["run.controller"]
        if c not in chosen or rank < chosen[c][0]:
            chosen[c] = (rank, g["trajectories/leg_0"])
    # Only flights that share the target compare.
    if not chosen:
        return {}
    by_target = {}
    for c, (rank, t) in chosen.items():
        by_target.setdefault((rank[0], rank[1], tuple(np.round(t["target"][0], 3))), {})[c] = t
    return max(by_target.values(), key=len)


def trajectories(f, out_dir, written):
    flights = flights_to_one_target(f)
    if not flights:
        return
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    for c, t in flights.items():
        p = t["position"][()]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=CONTROLLER_COLOURS.get(c), label=c)
    target = next(iter(flights.values()))["target"][0]
    ax.scatter([target[0]], [target[1]], [target[2]], color="k", marker="x", s=60, label="target")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("Flights to one target (cf. paper Fig. 11-13)")
    ax.legend(fontsize=7)
    save(fig, out_dir, "fig11_trajectories", written)

    fig, axes = plt.subplots(3, 1, figsize=(6, 6), sharex=True)
    for c, t in flights.items():
        time, p = t["time"][()], t["position"][()]
        for i, a in enumerate(axes):
            a.plot(time - time[0], p[:, i], color=CONTROLLER_COLOURS.get(c), label=c)
    for i, a in enumerate(axes):
        a.axhline(target[i], color="k", lw=0.8, ls="--")
        a.set_ylabel(f"{'xyz'[i]} (m)")
        a.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("Position against time (cf. paper Fig. 11-13)")
    save(fig, out_dir, "fig12_position", written)


def gains(f, out_dir, written):
    flights = flights_to_one_target(f)
    t = flights.get("airpilot")
    if t is None:
        return
    time = t["time"][()] - t["time"][0]
    k = t["gains"][()]
    pe = np.linalg.norm(t["target"][()] - t["position"][()], axis=1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for i, (name, colour) in enumerate((("Kp", "tab:blue"), ("Ki", "tab:orange"), ("Kd", "tab:green"))):
        a1.plot(time, k[:, i], label=name, color=colour)
    a1.set_ylabel("gain")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a1.set_title("AirPilot's gains on one leg (cf. paper Fig. 17)")
    a2.plot(time, pe, color="k")
    a2.set_ylabel("position error (m)")
    a2.set_xlabel("time (s)")
    a2.grid(alpha=0.3)
    save(fig, out_dir, "fig17_gains", written)


def grouped(f, key):
    """(value of key, controller) -> list of run summaries."""
    out = {}
    for _, g, axes in R.runs(f):
        if key in axes:
            out.setdefault((axes[key], axes["run.controller"]), []).append(R.summary(g))
    return out


METRICS = (("effective_speed_mps", "m/s"), ("nav_error_m", "m"), ("settling_time_s", "s"),
           ("overshoot_m", "m"))


def rewards(f, out_dir, written):
    if REWARD_KEY not in R.swept_keys(f):
        return
    data = grouped(f, REWARD_KEY)
    variants = R.axis_values(f, REWARD_KEY)
    controllers = sorted({c for _, c in data}, key=list(CONTROLLER_COLOURS).index)
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 4))
    width = 0.8 / max(1, len(controllers))
    for ax, (metric, unit) in zip(axes, METRICS):
        for j, c in enumerate(controllers):
            means, halves = [], []
            for v in variants:
                m, h, _ = R.mean_ci95([s[metric] for s in data.get((v, c), [])])
                means.append(m)
                halves.append(0 if not np.isfinite(h) else h)
            x = np.arange(len(variants)) + (j - (len(controllers) - 1) / 2) * width
            ax.bar(x, means, width, yerr=halves, capsize=3, color=CONTROLLER_COLOURS.get(c), label=c)
        ax.set_xticks(np.arange(len(variants)), variants)
        ax.set_ylabel(f"{metric} ({unit})")
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=7)
    fig.suptitle("Reward variants: mean and 95 % CI over seeds")
    save(fig, out_dir, "rewards_comparison", written)


def wind(f, out_dir, written):
    if WIND_KEY not in R.swept_keys(f):
        return
    data = grouped(f, WIND_KEY)
    speeds = sorted(R.axis_values(f, WIND_KEY), key=float)
    controllers = sorted({c for _, c in data}, key=list(CONTROLLER_COLOURS).index)
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 4))
    for ax, (metric, unit) in zip(axes, METRICS):
        for c in controllers:
            stats = [R.mean_ci95([s[metric] for s in data.get((v, c), [])]) for v in speeds]
            mean = np.array([s[0] for s in stats])
            half = np.nan_to_num(np.array([s[1] for s in stats]))
            x = np.array([float(v) for v in speeds])
            ax.plot(x, mean, marker="o", color=CONTROLLER_COLOURS.get(c), label=c)
            ax.fill_between(x, mean - half, mean + half, color=CONTROLLER_COLOURS.get(c), alpha=0.2)
        ax.set_xlabel("mean wind speed (m/s)")
        ax.set_ylabel(f"{metric} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Robustness to wind (with Dryden gusts): mean and 95 % CI over seeds")
    save(fig, out_dir, "wind_robustness", written)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results file (HDF5) written by airpilot sweep, run or merge")
    parser.add_argument("--out", required=True, help="folder for the figures (created if missing)")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.results):
        print(f"figures.py: {args.results}: no such file", file=sys.stderr)
        return 2
    try:
        f = h5py.File(args.results, "r")
    except OSError as e:
        print(f"figures.py: {args.results}: not a readable HDF5 file ({e})", file=sys.stderr)
        return 2
    with f:
        if R.text(f.attrs.get("format", b"")) != "airpilot-results":
            print(f"figures.py: {args.results} is not an airpilot results file", file=sys.stderr)
            return 2
        os.makedirs(args.out, exist_ok=True)
        written = []
        for figure in (trajectories, training_curves, gains, rewards, wind):
            figure(f, args.out, written)
    for path in written:
        print(path)
    if not written:
        print("figures.py: the file has no data for any figure (no complete runs?)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
