"""docs/learners.md from data: SB3's PPO against ours on the paper's task (the learners sweep,
experiments/configs/learners.toml) and SB3 on our pendulum against SB3 on Gymnasium's Pendulum-v1
(scripts/pendulum_parity.py), our PPO and SB3's on our pendulum by one protocol (the same
script). Every number in the doc comes from the files named on the command line;
scripts/learners_study.sh produces them and runs this. Without the learners file, the Clover
section of the existing --out is kept as it was generated (a rerun of the pendulum alone).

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


TITLES = {"airpilot": "our pendulum",
          "gymnasium": "Gymnasium's Pendulum-v1",
          "gymnasium_our_starts": "Gymnasium's Pendulum-v1 started from our reset stream"}
LEARNERS = {"ours": "ours (C++)", "sb3": "SB3 2.2.1"}


def returns_of(rows):
    return [row["mean_return"] for row in rows]


def overlap(a, b):
    return not (a[1] < b[0] or b[1] < a[0])


def learner_verdict(ours, sb3):
    """Our PPO against SB3's on our pendulum: medians, intervals, and which way they lean."""
    r_o, r_s = np.asarray(returns_of(ours)), np.asarray(returns_of(sb3))
    a, b = interval(r_o), interval(r_s)
    m_o, m_s = np.median(r_o), np.median(r_s)
    median = (f"our median {m_o:.0f} is at least SB3's {m_s:.0f}" if m_o >= m_s else
              f"our median {m_o:.0f} is below SB3's {m_s:.0f}")
    if overlap(a, b):
        head = ("On our pendulum, by one protocol, our PPO learns as SB3's does: the 95 % "
                f"intervals of the mean return overlap ({a[2]:.0f} ours vs {b[2]:.0f} SB3), and ")
    else:
        way = "trails" if a[2] < b[2] else "leads"
        head = (f"On our pendulum, by one protocol, our PPO {way} SB3's beyond the 95 % "
                f"intervals ({a[2]:.0f} ours vs {b[2]:.0f} SB3); ")
    w_o = np.median([row["train_wall_s"] for row in ours])
    w_s = np.median([row["train_wall_s"] for row in sb3])
    cpu = [row["train_cpu_s"] for row in ours if "train_cpu_s" in row]
    cpu = f" ({np.median(cpu):.1f} s of CPU, its whole command)" if len(cpu) == len(ours) else ""
    return (head + median + f". Ours trains in a median {w_o:.1f} s{cpu}, SB3 in {w_s:.0f} s: "
            f"{w_s / w_o:.0f} x ours.")


def pendulum_table(config, groups):
    """groups: (kind, learner) -> rows of one normalisation variant."""
    lines = [f"**Normalisation: {config['normalize']}** ("
             + ", ".join(f"{k} {v}" for k, v in config.items() if k != "normalize") + ")", "",
             "| learner | env | seeds | median return | range | mean ± 95 % CI "
             "| train wall s (median, range) |",
             "|---|---|---|---|---|---|---|"]
    for kind in TITLES:
        for learner in LEARNERS:
            rows = groups.get((kind, learner), [])
            if not rows:
                continue
            r = np.array(returns_of(rows))
            w = np.array([row["train_wall_s"] for row in rows])
            mean, half, _ = mean_ci95(r)
            digits = 1 if np.median(w) < 10 else 0
            lines.append(f"| {LEARNERS[learner]} | {TITLES[kind]} | {len(rows)} | "
                         f"{np.median(r):.0f} | {r.min():.0f} to {r.max():.0f} | {mean:.0f} ± "
                         f"{half:.0f} | {np.median(w):.{digits}f} ({w.min():.{digits}f}-"
                         f"{w.max():.{digits}f}) |")
    ours, sb3 = groups.get(("airpilot", "ours")), groups.get(("airpilot", "sb3"))
    if ours and sb3:
        lines += ["", learner_verdict(ours, sb3)]
    gym = groups.get(("gymnasium", "sb3"))
    if sb3 and gym:
        a, g = interval(returns_of(sb3)), interval(returns_of(gym))
        lines += ["", ("SB3 learns our pendulum as it learns Gymnasium's: the 95 % intervals of "
                       "the mean return overlap." if overlap(a, g) else
                       f"SB3's return differs between the two pendulums beyond the 95 % "
                       f"intervals ({a[2]:.0f} on ours vs {g[2]:.0f} on Gymnasium's).")]
    starts = groups.get(("gymnasium_our_starts", "sb3"))
    if sb3 and starts:
        a, o = interval(returns_of(sb3)), interval(returns_of(starts))
        lines += ["", (f"Gymnasium's own pendulum started from our reset stream scores "
                       f"{o[2]:.0f}, " + ("within the 95 % intervals of ours: the gap follows "
                                          "the start sequence (the seeds), not the dynamics."
                                          if overlap(a, o) else
                                          f"apart from ours ({a[2]:.0f}) beyond the 95 % "
                                          "intervals."))]
    return lines


def pendulum_section(paths):
    variants = {}  # normalisation -> (config, (kind, learner) -> rows)
    for path in sorted(paths):
        with open(path) as f:
            data = json.load(f)
        config, groups = variants.setdefault(data["config"]["normalize"], (data["config"], {}))
        learner = data.get("learner", "sb3")  # files from before our PPO's rows are SB3's
        for kind, rows in data["runs"].items():
            groups.setdefault((kind, learner), []).extend(rows)
    lines = ["## The pendulum: our PPO and SB3's by one protocol, and SB3 on Gymnasium's", "",
             "RL-Zoo's Pendulum-v1 config without gSDE (below) for both learners, and SB3's "
             "defaults for the rest given to ours too (batch 64, vf_coef 0.5, max_grad_norm 0.5, "
             "separate 64-64 tanh networks, log std 0, Adam eps 1e-5); seed s trains with the "
             "policy and the envs seeded s. Every policy is scored by one protocol "
             "(`scripts/pendulum_parity.py`), whichever learner trained it: the mean raw return "
             "of 10 deterministic episodes (the Gaussian means, clipped to the bounds) on a "
             "fresh env of the kind it trained on, episode k of seed s started by "
             "`reset(seed=10000 + 10 s + k)`. SB3 trains on our pendulum through "
             "`airpilot.make_vec_env(env=\"pendulum\")`; our PPO on the same C++ env by "
             "`airpilot train --config experiments/configs/pendulum.toml` with those values "
             "set, its wall time the command's `wall_s`, its CPU time the command's user + sys "
             "(single-threaded: its wall time on an idle core); SB3's wall time runs from the "
             "env's creation to the end of `learn` (one torch thread). Wall times are as "
             "measured, other work sharing the machine's two cores. The reference on this machine (pydeps README, "
             "Gymnasium's env, SB3, the config as it is): median -170, range -210 to -152, "
             "47-75 s per seed.", ""]
    for name in sorted(variants, key=lambda n: n != "none"):
        lines += pendulum_table(*variants[name]) + [""]
    return lines


CLOVER_HEADING = "## The paper's task: SB3's PPO and ours on the Clover"


def kept_clover_section(path):
    """The Clover section of an earlier doc, as it was generated from its sweep: for a rerun of
    the pendulum alone (no learners file on the command line)."""
    try:
        with open(path) as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise ValueError(f"{path}: no learners file given and no earlier doc to keep its Clover "
                         f"section from ({e.strerror})") from e
    if CLOVER_HEADING not in lines:
        raise ValueError(f"{path}: no learners file given and the doc has no section "
                         f"\"{CLOVER_HEADING}\" to keep")
    start = lines.index(CLOVER_HEADING)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")),
               len(lines))
    section = lines[start:end]
    while section and section[-1] == "":
        section.pop()
    return section


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("learners", nargs="?",
                   help="the learners sweep's results file; without it, the Clover section of "
                        "the existing --out is kept as it is")
    p.add_argument("--pendulum", nargs="*", default=[], help="scripts/pendulum_parity.py output")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    lines = ["# Learners: our PPO against Stable-Baselines3", "",
             "Generated by `analysis/learners.py` from the files of `bash scripts/learners_study.sh` "
             "(do not edit by hand). The question: after the paper's 20,480 steps our AirPilot "
             "trails its own steady-state gains and only at about 10 x the budget beats them; is "
             "that the paper, the task, or our learner? SB3 (the paper's learner) on the same "
             "env, config and seeds says.", ""]
    try:
        lines += (clover_section(args.learners) if args.learners
                  else kept_clover_section(args.out)) + [""]
    except ValueError as e:  # bad input: nothing to keep the Clover section from
        print(f"learners.py: {e}", file=sys.stderr)
        sys.exit(2)
    if args.pendulum:
        lines += pendulum_section(args.pendulum) + [""]
    with open(args.out + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
