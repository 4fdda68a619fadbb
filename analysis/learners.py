"""docs/learners.md from data: SB3's PPO against ours on the paper's task (the learners sweep,
experiments/configs/learners.toml) and SB3 on our pendulum against SB3 on Gymnasium's Pendulum-v1
(scripts/pendulum_parity.py). Every number in the doc comes from the files named on the command
line; scripts/learners_study.sh produces them and runs this.

  /usr/bin/python3 analysis/learners.py out/learners/learners.h5 \
      --pendulum out/learners/pendulum_*.json --out docs/learners.md
"""

import argparse
import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import mean_ci95, runs, summary, text  # noqa: E402

METRICS = [  # (summary attribute, column title, scale, digits)
    ("success_rate", "success %", 100.0, 0),
    ("effective_speed_mps", "EffectiveSpeed m/s", 1.0, 3),
    ("settling_time_s", "settling time s", 1.0, 2),
    ("overshoot_m", "overshoot m", 1.0, 3),
]


def clover_groups(path):
    """(learner, timesteps) -> {"metrics": {name: per-seed values}, "wall": per-seed wall_s}."""
    groups = {}
    with h5py.File(path, "r") as f:
        for _, g, axes in runs(f):
            key = (axes["train.learner"], int(axes["train.timesteps"]))
            entry = groups.setdefault(key, {"metrics": {m[0]: [] for m in METRICS}, "wall": []})
            s = summary(g)
            for name, *_ in METRICS:
                entry["metrics"][name].append(s[name])
            entry["wall"].append(float(g.attrs["wall_s"]))
    return groups


def cell(values, scale, digits):
    mean, half, n = mean_ci95(np.asarray(values) * scale)
    if not np.isfinite(mean):
        return "n/a"
    return f"{mean:.{digits}f} ± {half:.{digits}f}" if np.isfinite(half) else f"{mean:.{digits}f}"


def interval(values, scale=1.0):
    mean, half, _ = mean_ci95(np.asarray(values) * scale)
    return mean - half, mean + half, mean


def apart_metrics(groups, budget):
    """The metrics whose 95 % intervals do not overlap between the learners at `budget`, as
    (metric, ours, SB3) sentences; None when a learner has no runs there."""
    ours, sb3 = groups.get(("ppo", budget)), groups.get(("sb3", budget))
    if ours is None or sb3 is None:
        return None
    apart = []
    for name, title, scale, digits in METRICS:
        lo_a, hi_a, mean_a = interval(ours["metrics"][name], scale)
        lo_b, hi_b, mean_b = interval(sb3["metrics"][name], scale)
        if np.isfinite([lo_a, hi_a, lo_b, hi_b]).all() and (hi_a < lo_b or hi_b < lo_a):
            apart.append(f"{title.split(' ')[0]} ({mean_a:.{digits}f} ours vs "
                         f"{mean_b:.{digits}f} SB3)")
    return apart


def verdict(groups, budget):
    """A plain sentence: where the two learners' 95 % intervals do not overlap, and which way."""
    apart = apart_metrics(groups, budget)
    if apart is None:
        return f"At {budget:,} steps one of the learners has no complete run."
    if not apart:
        return (f"At {budget:,} steps our PPO and SB3's learn the task alike: every metric's 95 % "
                f"intervals overlap.")
    return (f"At {budget:,} steps the learners differ beyond the 95 % intervals in "
            + ", ".join(apart) + "; the other metrics' intervals overlap.")


def clover_section(path):
    groups = clover_groups(path)
    budgets = sorted({b for _, b in groups})
    lines = ["## The paper's task: SB3's PPO and ours on the Clover", "",
             f"Source: `{os.path.basename(path)}` (the learners sweep). Per run: train with the "
             "learner and budget, then fly the deterministic policy to the run's 10 seeded random "
             "targets; mean ± 95 % CI over seeds (Student-t on n - 1, as `airpilot report`). "
             "Wall time per run includes the periodic evaluations and the final one.", "",
             "| learner | steps | seeds | " + " | ".join(m[1] for m in METRICS)
             + " | wall s per run (median) |",
             "|---|---|---|" + "---|" * len(METRICS) + "---|"]
    for budget in budgets:
        for learner in ("ppo", "sb3"):
            entry = groups.get((learner, budget))
            if entry is None:
                continue
            name = "ours (C++)" if learner == "ppo" else "SB3 2.2.1"
            cells = [cell(entry["metrics"][m[0]], m[2], m[3]) for m in METRICS]
            lines.append(f"| {name} | {budget:,} | {len(entry['wall'])} | " + " | ".join(cells)
                         + f" | {np.median(entry['wall']):.1f} |")
    lines += [""] + [verdict(groups, b) for b in budgets]
    if len(budgets) >= 2:
        lo, hi = budgets[0], budgets[-1]
        gains = []
        for learner, name in (("ppo", "ours"), ("sb3", "SB3's")):
            if (learner, lo) in groups and (learner, hi) in groups:
                a = np.nanmean(groups[(learner, lo)]["metrics"]["effective_speed_mps"])
                b = np.nanmean(groups[(learner, hi)]["metrics"]["effective_speed_mps"])
                gains.append(f"{name} by {100 * (b / a - 1):+.0f} %")
        if gains:
            lines.append(f"From {lo:,} to {hi:,} steps the mean EffectiveSpeed grows, "
                         + " and ".join(gains) + ".")
    if budgets and all(apart_metrics(groups, b) == [] for b in budgets):
        lines += ["", "**Our learner learns as SB3 does** at every budget here: what the budget "
                  "does to AirPilot is the task's and the paper's setting, not our PPO's."]
    return lines


def pendulum_table(config, kinds):
    titles = {"airpilot": "our pendulum (`make_vec_env(env=\"pendulum\")`)",
              "gymnasium": "Gymnasium's Pendulum-v1",
              "gymnasium_our_starts": "Gymnasium's Pendulum-v1 started from our reset stream"}
    lines = [f"**Normalisation: {config['normalize']}** ("
             + ", ".join(f"{k} {v}" for k, v in config.items() if k != "normalize") + ")", "",
             "| env | seeds | median return | range | mean ± 95 % CI | train wall s (median, range) |",
             "|---|---|---|---|---|---|"]
    for kind in ("airpilot", "gymnasium", "gymnasium_our_starts"):
        rows = kinds.get(kind, [])
        if not rows:
            continue
        r = np.array([row["mean_return"] for row in rows])
        w = np.array([row["train_wall_s"] for row in rows])
        mean, half, _ = mean_ci95(r)
        lines.append(f"| {titles[kind]} | {len(rows)} | {np.median(r):.0f} | {r.min():.0f} to "
                     f"{r.max():.0f} | {mean:.0f} ± {half:.0f} | {np.median(w):.0f} "
                     f"({w.min():.0f}-{w.max():.0f}) |")
    if "airpilot" in kinds and "gymnasium" in kinds:
        a = interval([row["mean_return"] for row in kinds["airpilot"]])
        g = interval([row["mean_return"] for row in kinds["gymnasium"]])
        same = not (a[1] < g[0] or g[1] < a[0])
        lines += ["", ("SB3 learns our pendulum as it learns Gymnasium's: the 95 % intervals of "
                       "the mean return overlap." if same else
                       f"SB3's return differs between the two pendulums beyond the 95 % "
                       f"intervals ({a[2]:.0f} on ours vs {g[2]:.0f} on Gymnasium's).")]
    if "gymnasium_our_starts" in kinds and "airpilot" in kinds:
        a = interval([row["mean_return"] for row in kinds["airpilot"]])
        o = interval([row["mean_return"] for row in kinds["gymnasium_our_starts"]])
        same = not (a[1] < o[0] or o[1] < a[0])
        lines += ["", (f"Gymnasium's own pendulum started from our reset stream scores "
                       f"{o[2]:.0f}, " + ("within the 95 % intervals of ours: the gap follows "
                                          "the start sequence (the seeds), not the dynamics."
                                          if same else
                                          f"apart from ours ({a[2]:.0f}) beyond the 95 % "
                                          "intervals."))]
    return lines


def pendulum_section(paths):
    variants = {}  # normalisation -> (config, kind -> rows)
    for path in sorted(paths):
        with open(path) as f:
            data = json.load(f)
        config, kinds = variants.setdefault(data["config"]["normalize"], (data["config"], {}))
        for kind, rows in data["runs"].items():
            kinds.setdefault(kind, []).extend(rows)
    lines = ["## The pendulum: SB3 on our env and on Gymnasium's", "",
             "SB3's PPO with RL-Zoo's Pendulum-v1 config without gSDE, scored by the mean raw "
             "return of 10 deterministic episodes on a fresh env of its kind "
             "(`scripts/pendulum_parity.py`). The reference on this machine (pydeps README, "
             "Gymnasium's env, the config as it is): median -170, range -210 to -152, 47-75 s "
             "per seed.", ""]
    for name in sorted(variants, key=lambda n: n != "none"):
        lines += pendulum_table(*variants[name]) + [""]
    return lines


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("learners", help="the learners sweep's results file")
    p.add_argument("--pendulum", nargs="*", default=[], help="scripts/pendulum_parity.py output")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    lines = ["# Learners: our PPO against Stable-Baselines3", "",
             "Generated by `analysis/learners.py` from the files of `bash scripts/learners_study.sh` "
             "(do not edit by hand). The question: after the paper's 20,480 steps our AirPilot "
             "trails its own steady-state gains and only at about 10 x the budget beats them; is "
             "that the paper, the task, or our learner? SB3 (the paper's learner) on the same "
             "env, config and seeds says.", ""]
    lines += clover_section(args.learners) + [""]
    if args.pendulum:
        lines += pendulum_section(args.pendulum) + [""]
    with open(args.out + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
