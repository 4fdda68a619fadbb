"""docs/reproduction.md from data: does AirPilot hold up? For each of the paper's claims, the
paper's number and ours per budget, learner, wind and target mode (mean change, 95 % CI, n seeds)
with a verdict in words; the learning curves with seed bands beside the steady-state and tuned-PID
levels; the gain schedule at the largest budget beside the paper's Fig. 17; the paper's other
readings (Eq. 7 per axis, a failing first policy); the reward variants, each against the paper's
reward by the same paired intervals. Every number comes from the results files named on the
command line; scripts/reproduce.sh produces them and runs this.

  /usr/bin/python3 analysis/reproduction.py out/reproduction/reproduction.h5 \\
      --rewards out/reproduction/rewards.h5 --wall out/reproduction --out docs/reproduction.md

With --claims it prints only the claim table (the main job's summary of a small study).

Verdicts: a claim compares AirPilot with a comparator flown by the same seeds to the same targets,
so each seed gives a paired difference; the 95 % Student-t interval of their mean decides.
"reproduced": the interval excludes 0 on the paper's side; "reversed": it excludes 0 on the other
side; "not reproduced": it holds 0 (no difference shown at this n).
"""

import argparse
import os
import sys
import tomllib

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from chains import draw_chain, draw_points, mark_budget_axis, seed_curves, shifts  # noqa: E402
from results import mean_ci95, runs, summary, text  # noqa: E402

# (id, metric, the paper's change in %, comparator, what the paper says)
CLAIMS = [
    ("nav-px4", "nav_error_m", -90.0, "px4-default",
     "navigation error vs the default PX4 position controller"),
    ("nav-paper-pid", "nav_error_m", -90.0, "paper-pid",
     "navigation error vs \"default PX4\" read as the paper's PID (Eq. 5, Fig. 11/12)"),
    ("speed", "effective_speed_mps", 21.0, "steady-state",
     "EffectiveSpeed vs the steady-state PID (its own settled gains)"),
    ("settling", "settling_time_s", -17.0, "steady-state", "settling time vs the steady-state PID"),
    ("overshoot", "overshoot_m", -16.0, "steady-state", "overshoot vs the steady-state PID"),
    ("speed-tuned", "effective_speed_mps", 21.0, "tuned-pid",
     "EffectiveSpeed vs a fine-tuned PID (the abstract's wording)"),
]
MARK = {"reproduced": "✓", "not reproduced": "✗", "reversed": "↺", "n/a": "·"}
LEARNER = {"ppo": "ours", "sb3": "SB3"}


def describe(config_toml):
    """A run's condition from its stored config: what the study varies besides the controller."""
    c = tomllib.loads(config_toml)
    d, task, ppo = c["disturbances"], c["task"], c["ppo"]
    wind = float(d["wind_speed_max"]) if d["wind_mode"] != "off" else 0.0
    if task.get("velocity_norm", "vector") == "per_axis":
        variant = "per_axis"
    elif any(float(x) != 0.0 for x in ppo.get("initial_action", [0.0, 0.0, 0.0])):
        variant = "failing_start"
    else:
        variant = "paper"
    return {"learner": c["train"]["learner"], "timesteps": int(c["train"]["timesteps"]),
            "wind": wind, "targets": c["evaluation"]["targets"], "variant": variant,
            "seed": int(c["run"]["seed"]), "reward": c["reward"]["variant"]}


def load(path):
    """Every complete run as a dict: controller, condition, summary, wall_s and its group."""
    out = []
    with h5py.File(path, "r") as f:
        for run_id, g, _ in runs(f):
            r = describe(text(g["config_toml"][()]))
            r.update(id=run_id, controller=text(g.attrs["controller"]), summary=summary(g),
                     wall_s=float(g.attrs["wall_s"]), curve=curve(g), gains=gain_samples(g))
            out.append(r)
    return out


def curve(g):
    """(timesteps, EffectiveSpeed) of the periodic evaluations, or None."""
    if "training/evaluations/timestep" not in g:
        return None
    return (g["training/evaluations/timestep"][()].astype(int),
            g["training/evaluations/effective_speed_mps"][()].astype(float))


def gain_samples(g):
    """(position error, gains (N, 3)) over the stored flights, or None."""
    if "trajectories" not in g or not len(g["trajectories"]):
        return None
    pe, k = [], []
    for t in g["trajectories"].values():
        pe.append(np.linalg.norm(t["target"][()] - t["position"][()], axis=1))
        k.append(t["gains"][()])
    return np.concatenate(pe), np.concatenate(k)


def paired(a, b, metric):
    """Per seed a - b of a metric over the seeds both have with finite values."""
    common = sorted(set(a) & set(b))
    d = [a[s][metric] - b[s][metric] for s in common
         if np.isfinite(a[s][metric]) and np.isfinite(b[s][metric])]
    base = [b[s][metric] for s in common if np.isfinite(a[s][metric]) and np.isfinite(b[s][metric])]
    return np.asarray(d), np.asarray(base)


def interval_side(mean, half):
    """Where the 95 % interval mean ± half lies: +1 above 0, -1 below 0, 0 when it holds 0, None
    without an interval (fewer than 2 seeds)."""
    if not (np.isfinite(mean) and np.isfinite(half)):
        return None
    if mean - half > 0:
        return 1
    if mean + half < 0:
        return -1
    return 0


def judge(diff, base, paper_sign):
    """(change %, CI half-width %, n, verdict) of the mean paired difference."""
    mean, half, n = mean_ci95(diff)
    if n == 0 or not np.isfinite(mean):
        return float("nan"), float("nan"), int(n), "n/a"
    ref = float(np.mean(base))
    scale = 100.0 / ref if ref != 0 else float("nan")
    side = interval_side(mean, half)
    if side is None:
        verdict = "n/a"
    elif side == 0:
        verdict = "not reproduced"
    else:
        verdict = "reproduced" if side == paper_sign else "reversed"
    return mean * scale, half * scale, int(n), verdict


def by_seed(rows, **match):
    return {r["seed"]: r["summary"] for r in rows
            if all(r[k] == v for k, v in match.items())}


def conditions(rows, variant="paper"):
    """(learner, wind, targets) of the AirPilot runs of a variant, in a fixed order."""
    keys = {(r["learner"], r["wind"], r["targets"]) for r in rows
            if r["controller"] == "airpilot" and r["variant"] == variant}
    return sorted(keys, key=lambda k: (k[0], k[1], k[2] != "fixed"))


def budgets(rows, variant="paper"):
    return sorted({r["timesteps"] for r in rows
                   if r["controller"] == "airpilot" and r["variant"] == variant})


def comparator(rows, name, learner, wind, targets, budget, variant):
    """The comparator's runs by seed: a policy controller of the same learner and budget, or a
    fixed controller (learner and budget change nothing it does)."""
    if name in ("steady-state", "airpilot"):
        return by_seed(rows, controller=name, learner=learner, timesteps=budget, wind=wind,
                       targets=targets, variant=variant)
    return by_seed(rows, controller=name, wind=wind, targets=targets, variant=variant)


def claim_results(rows, variant="paper"):
    """claim id -> condition -> budget -> (change %, half-width %, n, verdict, our mean, the
    comparator's mean) over the seeds both have."""
    out = {}
    for cid, metric, paper, versus, _ in CLAIMS:
        for cond in conditions(rows, variant):
            learner, wind, targets = cond
            for b in budgets(rows, variant):
                ours = by_seed(rows, controller="airpilot", learner=learner, timesteps=b,
                               wind=wind, targets=targets, variant=variant)
                theirs = comparator(rows, versus, learner, wind, targets, b, variant)
                if not ours or not theirs:
                    continue
                diff, base = paired(ours, theirs, metric)
                means = (float(np.mean(base + diff)) if len(diff) else float("nan"),
                         float(np.mean(base)) if len(base) else float("nan"))
                out.setdefault(cid, {}).setdefault(cond, {})[b] = (
                    judge(diff, base, np.sign(paper)) + means)
    return out


def condition_label(cond):
    learner, wind, targets = cond
    air = "calm" if wind == 0 else f"{wind:g} m/s wind"
    return f"{LEARNER.get(learner, learner)}, {air}, {targets} targets"


def holds_from(per_budget):
    """Where the claim holds, in words: from the budget after which every larger one reproduces
    it, or at which budgets it does; and where it reverses."""
    bs = sorted(per_budget)
    verdicts = [per_budget[b][3] for b in bs]
    if verdicts and all(v == "reproduced" for v in verdicts):
        return f"at every budget (from {bs[0]:,})"
    start = None
    for b, v in zip(reversed(bs), reversed(verdicts)):
        if v != "reproduced":
            break
        start = b
    held = [f"{b:,}" for b, v in zip(bs, verdicts) if v == "reproduced"]
    if start is not None:
        words = f"from {start:,}"
        earlier = [f"{b:,}" for b, v in zip(bs, verdicts) if v == "reproduced" and b < start]
        if earlier:
            words += " (also at " + ", ".join(earlier) + ")"
    elif held:
        words = "at " + ", ".join(held) + " only"
    else:
        words = "at no budget"
    reversed_at = [f"{b:,}" for b, v in zip(bs, verdicts) if v == "reversed"]
    if reversed_at:
        words += "; reversed at " + ", ".join(reversed_at)
    return words


def claim_table(results, bs):
    lines = ["| claim | paper | condition | " + " | ".join(f"{b:,}" for b in bs)
             + " | holds |", "|---|---|---|" + "---|" * len(bs) + "---|"]
    for cid, metric, paper, versus, words in CLAIMS:
        for cond, per_budget in results.get(cid, {}).items():
            cells = []
            for b in bs:
                if b not in per_budget:
                    cells.append("")
                    continue
                change, half, n, verdict = per_budget[b][:4]
                cells.append(f"{MARK[verdict]} {change:+.0f} %" if np.isfinite(change) else "·")
            lines.append(f"| {words} | {paper:+.0f} % | {condition_label(cond)} | "
                         + " | ".join(cells) + f" | {holds_from(per_budget)} |")
    lines += ["", "Each cell: our change of the mean against the comparator, flown by the same "
              "seeds to the same targets, and the verdict of its paired 95 % interval: "
              "✓ reproduced (the paper's sign, the interval excludes 0), ✗ not reproduced (the "
              "interval holds 0), ↺ reversed (the other sign, the interval excludes 0). A ✓ says "
              "the direction holds beyond the seeds' noise; the size is the cell's, beside the "
              "paper's. Budgets in env steps; the paper's is 20,000."]
    return lines


def claim_sentences(results, bs):
    """Per claim, the verdicts at the paper's budget (the smallest) and at the largest, counted
    over the conditions: the table in words."""
    lines = []
    for cid, metric, paper, versus, words in CLAIMS:
        per_cond = results.get(cid, {})
        if not per_cond or not bs:
            continue
        parts = []
        for b in sorted({bs[0], bs[-1]}):
            counts = {}
            for per_budget in per_cond.values():
                if b in per_budget:
                    counts[per_budget[b][3]] = counts.get(per_budget[b][3], 0) + 1
            total = sum(counts.values())
            said = ", ".join(f"{v} in {n} of {total}" for v, n in sorted(
                counts.items(), key=lambda kv: -kv[1]))
            parts.append(f"at {b:,} steps {said}")
        lines.append(f"- **{words[0].upper() + words[1:]}** (paper {paper:+.0f} %): "
                     + "; ".join(parts) + " conditions.")
    return lines


def detail_tables(results, bs):
    lines = []
    for cid, metric, paper, versus, words in CLAIMS:
        if cid not in results:
            continue
        lines += [f"### {words[0].upper() + words[1:]} (paper: {paper:+.0f} %)", "",
                  f"| condition | budget | AirPilot | {versus} | change (95 % CI) | n | verdict |",
                  "|---|---|---|---|---|---|---|"]
        for cond, per_budget in results[cid].items():
            for b in bs:
                if b in per_budget:
                    change, half, n, verdict, ours, theirs = per_budget[b]
                    ci = f"{change:+.1f} ± {half:.1f} %" if np.isfinite(half) else f"{change:+.1f} %"
                    lines.append(f"| {condition_label(cond)} | {b:,} | {ours:.3f} | {theirs:.3f} "
                                 f"| {ci} | {n} | {verdict} |")
        lines.append("")
    return lines


def metric_cell(values, digits=3):
    mean, half, n = mean_ci95(values)
    if not np.isfinite(mean):
        return "n/a"
    return f"{mean:.{digits}f} ± {half:.{digits}f}" if np.isfinite(half) else f"{mean:.{digits}f}"


def curve_panels(rows):
    """The learning curves' panels, one per condition (random targets unless absent): (name,
    steps, EffectiveSpeed per seed and step of the training chain that its AirPilot runs share
    (analysis/chains.py: every budget of a seed is one training), {"airpilot", "steady-state"}:
    {budget: EffectiveSpeed per seed of that budget's runs}, the tuned PID's per seed)."""
    bs = budgets(rows)
    if not bs:
        return []
    top = bs[-1]
    panels = []
    for learner, wind, targets in conditions(rows):
        if targets != "random" and any(c[2] == "random" for c in conditions(rows)):
            continue
        ours = [r for r in rows if r["controller"] == "airpilot" and r["learner"] == learner
                and r["wind"] == wind and r["targets"] == targets and r["variant"] == "paper"
                and r["curve"] is not None]
        if not ours:
            continue
        by_seed_curves = {}
        for r in ours:
            by_seed_curves.setdefault(r["seed"], []).append(r["curve"])
        steps, speeds = seed_curves(by_seed_curves)
        points = {name: {b: [s["effective_speed_mps"] for s in comparator(
            rows, name, learner, wind, targets, b, "paper").values()] for b in bs}
            for name in ("airpilot", "steady-state")}
        tuned = [s["effective_speed_mps"] for s in comparator(
            rows, "tuned-pid", learner, wind, targets, top, "paper").values()]
        panels.append((condition_label((learner, wind, targets)), steps, speeds, points, tuned))
    return panels


def curves_section(rows, figure):
    """Learning curves: per condition the training chain of its AirPilot runs, beside each
    budget's evaluation of AirPilot and of its steady-state PID, and the tuned PID."""
    lines = []
    panels = curve_panels(rows)
    if not panels:
        return lines
    lines += ["## Learning curves", "",
              "EffectiveSpeed of the deterministic policy during training (the periodic "
              "evaluations, `train.eval_episodes` random targets, of the one training chain that "
              "the budgets of a seed share), mean ± 95 % CI over seeds, beside each budget's "
              "evaluation of AirPilot and of the steady-state PID of the same policy, and the "
              "tuned PID.", ""]
    for name, steps, speeds, points, tuned in panels:
        lines += [f"**{name}** (n = {len(speeds)} seeds)", "",
                  "| steps | AirPilot (training evaluation) | AirPilot at this budget "
                  "| steady-state PID at this budget |", "|---|---|---|---|"]
        for k, s in enumerate(steps):
            at = [metric_cell(points[c][int(s)]) if points[c].get(int(s)) else ""
                  for c in ("airpilot", "steady-state")]
            lines.append(f"| {int(s):,} | {metric_cell(speeds[:, k])} | {at[0]} | {at[1]} |")
        lines += ["", f"Tuned PID: {metric_cell(tuned)} m/s.", ""]
    if figure:
        fig = curves_figure(panels, budgets(rows))
        fig.savefig(figure, dpi=110)
        lines += [f"![learning curves]({os.path.basename(figure)})", ""]
    return lines


def curves_figure(panels, bs):
    """The panels drawn by analysis/chains.py, as a matplotlib figure."""
    from matplotlib.figure import Figure
    # The legend below the panels: one row under four panels, more under fewer.
    ncol = 5 if len(panels) >= 3 else 2 * len(panels)
    rows = -(-5 // ncol)
    height = 3.4 + 0.22 * rows
    fig = Figure(figsize=(4.5 * len(panels), height))
    axes = fig.subplots(1, len(panels), squeeze=False)
    offsets = shifts(2, bs)
    for ax, (name, steps, speeds, points, tuned) in zip(axes[0], panels):
        draw_chain(ax, steps, speeds, bs, "tab:blue", "AirPilot in training", "budgets")
        draw_points(ax, points["airpilot"], "tab:blue", "AirPilot at the budget", "D", offsets[0])
        draw_points(ax, points["steady-state"], "tab:orange", "steady-state PID at the budget",
                    "s", offsets[1])
        if tuned:
            ax.axhline(np.mean(tuned), color="tab:green", ls="--", label="tuned PID")
        mark_budget_axis(ax, bs)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("training steps (ticks at the budgets)")
        ax.set_ylabel("EffectiveSpeed (m/s)")
        ax.grid(alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8)
    fig.tight_layout(rect=(0, (0.2 * rows + 0.05) / height, 1, 1))
    return fig


# Position-error bands of the gain schedule (m): far from the target, on the way, near it.
BANDS = [(3.0, np.inf, "PE > 3 m"), (1.0, 3.0, "1-3 m"), (0.3, 1.0, "0.3-1 m"), (0.0, 0.3, "< 0.3 m")]


def gains_section(rows):
    bs = budgets(rows)
    if not bs:
        return []
    top = bs[-1]
    lines = ["## The gain schedule (paper Fig. 17)", "",
             f"Mean gains flown by AirPilot at {top:,} steps on the first stored flight of each "
             "seed to the fixed target (5, 5, 1.5), by position error; mean ± 95 % CI over "
             "seeds. The paper: \"for large position errors, Kp is increased ... as the system "
             "nears the setpoint, reducing Kp can prevent overshoot ... Kd is increased ... Ki is "
             "set to be a small constant\" (Kp first rises, then falls; Kd keeps rising).", "",
             "| condition | gain | " + " | ".join(b[2] for b in BANDS) + " | shape |",
             "|---|---|" + "---|" * len(BANDS) + "---|"]
    for learner, wind, targets in conditions(rows):
        if targets != "fixed":
            continue
        flown = [r["gains"] for r in rows if r["controller"] == "airpilot"
                 and r["learner"] == learner and r["wind"] == wind and r["targets"] == "fixed"
                 and r["timesteps"] == top and r["variant"] == "paper" and r["gains"] is not None]
        if not flown:
            continue
        per_seed = np.full((len(flown), len(BANDS), 3), np.nan)
        for i, (pe, k) in enumerate(flown):
            for j, (lo, hi, _) in enumerate(BANDS):
                m = (pe >= lo) & (pe < hi)
                if m.any():
                    per_seed[i, j] = k[m].mean(axis=0)
        far, near = per_seed[:, 0], per_seed[:, -1]
        kp_falls = mean_ci95(far[:, 0] - near[:, 0])
        kd_rises = mean_ci95(near[:, 2] - far[:, 2])
        for g, name in enumerate(("Kp", "Ki", "Kd")):
            cells = [metric_cell(per_seed[:, j, g], 2) for j in range(len(BANDS))]
            if name == "Kp":
                shape = "falls near the target: " + shape_verdict(kp_falls)
            elif name == "Kd":
                shape = "rises near the target: " + shape_verdict(kd_rises)
            else:
                spread = np.nanmax(per_seed[:, :, 1]) - np.nanmin(per_seed[:, :, 1])
                shape = f"range over bands and seeds {spread:.3f}"
            lines.append(f"| {condition_label((learner, wind, 'fixed'))} | {name} | "
                         + " | ".join(cells) + f" | {shape} |")
    lines += ["", "A shape verdict is the paired 95 % interval over seeds of the far-minus-near "
              "(Kp) or near-minus-far (Kd) difference: reproduced when it excludes 0 on the "
              "paper's side.", ""]
    return lines


def shape_verdict(stats):
    mean, half, n = stats
    if n < 2 or not np.isfinite(half):
        return "n/a"
    if mean - half > 0:
        return f"reproduced ({mean:+.2f} ± {half:.2f})"
    if mean + half < 0:
        return f"reversed ({mean:+.2f} ± {half:.2f})"
    return f"not reproduced ({mean:+.2f} ± {half:.2f})"


def variant_section(rows, variant, title, intro):
    if not any(r["variant"] == variant for r in rows):
        return []
    lines = [f"## {title}", "", intro, ""]
    bs = budgets(rows, variant)
    conds = conditions(rows, variant)
    lines += ["| condition | controller | " + " | ".join(f"{b:,}" for b in bs) + " |",
              "|---|---|" + "---|" * len(bs)]
    for learner, wind, targets in conds:
        for name in ("airpilot", "steady-state", "tuned-pid"):
            cells = []
            for b in bs:
                s = (by_seed(rows, controller=name, learner=learner, timesteps=b, wind=wind,
                             targets=targets, variant=variant) if name != "tuned-pid" else
                     by_seed(rows, controller=name, wind=wind, targets=targets, variant=variant))
                cells.append(metric_cell([v["effective_speed_mps"] for v in s.values()])
                             if s else "")
            if any(cells):
                lines.append(f"| {condition_label((learner, wind, targets))} | {name} | "
                             + " | ".join(cells) + " |")
    lines += ["", "EffectiveSpeed (m/s), mean ± 95 % CI over seeds; the tuned PID has no budget.",
              ""]
    if variant == "per_axis" and bs:
        top = by_seed(rows, controller="airpilot", timesteps=bs[-1], targets="fixed",
                      variant=variant)
        if top:
            lines += [f"At {bs[-1]:,} steps AirPilot flies to (5, 5, 1.5) at "
                      f"{metric_cell([v['effective_speed_mps'] for v in top.values()])} m/s "
                      "under this reading; the paper's AirPilot: 1.11 m/s.", ""]
    if variant == "failing_start":
        lines += training_start(rows, variant)
    results = claim_results(rows, variant)
    speed = results.get("speed", {})
    for cond, per_budget in speed.items():
        lines.append(f"- AirPilot vs its steady-state PID, {condition_label(cond)}: EffectiveSpeed "
                     + "; ".join(f"{b:,}: {per_budget[b][0]:+.0f} % ({per_budget[b][3]})"
                                 for b in sorted(per_budget)) + ".")
    lines.append("")
    return lines


def training_start(rows, variant):
    """The periodic evaluations of a variant's largest-budget runs: where EffectiveSpeed leaves 0
    (the paper: after about 6k steps)."""
    bs = budgets(rows, variant)
    curves = [r["curve"] for r in rows if r["controller"] == "airpilot" and r["variant"] == variant
              and r["timesteps"] == bs[-1] and r["targets"] == "random" and r["curve"] is not None]
    if not curves:
        return []
    steps = curves[0][0]
    speeds = np.array([c[1] for c in curves if len(c[1]) == len(steps)])
    cells = [f"{int(s):,}: {metric_cell(speeds[:, k])}" for k, s in enumerate(steps)]
    moving = [int(s) for k, s in enumerate(steps) if np.mean(speeds[:, k] > 0) >= 0.5]
    first = (f"at least half the seeds settle some evaluation target from {moving[0]:,} steps"
             if moving else "fewer than half the seeds settle any target at any point")
    return [f"During training (periodic evaluations, n = {len(speeds)} seeds): "
            + "; ".join(cells) + f" m/s: {first} (the paper: after about 6,000).", ""]


REWARDS = ("paper", "dense", "energy", "precision")
# The rewards table's metrics: (key, column, digits, unit, noun, what a variant does where its
# paired interval against the paper's reward lies above 0 and below 0, said of one variant and of
# several).
REWARD_METRICS = [
    ("effective_speed_mps", "EffectiveSpeed m/s", 3, "m/s", "EffectiveSpeed",
     ("is faster", "are each faster"), ("is slower", "are each slower")),
    ("nav_error_m", "nav error m", 3, "m", "navigation error",
     ("has a larger navigation error", "each have a larger navigation error"),
     ("has a smaller navigation error", "each have a smaller navigation error")),
    ("overshoot_m", "overshoot m", 3, "m", "overshoot",
     ("overshoots more", "each overshoot more"), ("overshoots less", "each overshoot less")),
    ("energy_j", "energy J", 0, "J", "energy",
     ("uses more energy", "each use more energy"), ("uses less energy", "each use less energy")),
    ("max_tilt_deg", "max tilt deg", 1, "deg", "max tilt",
     ("tilts more", "each tilt more"), ("tilts less", "each tilt less")),
]


def words_list(names):
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def reward_differences(rows, budget):
    """variant -> metric -> (mean, half-width, n) of the variant minus the paper's reward, per
    seed over the seeds both have at the budget: the claims' paired interval."""
    paper = by_seed(rows, reward="paper", timesteps=budget)
    out = {}
    for reward in REWARDS[1:]:
        ours = by_seed(rows, reward=reward, timesteps=budget)
        if not ours or not paper:
            continue
        out[reward] = {m: mean_ci95(paired(ours, paper, m)[0]) for m, *_ in REWARD_METRICS}
    return out


def reward_sentence(rows, budget):
    """At a budget, in words: which variants differ from the paper's reward by the paired 95 %
    interval over the same seeds, in which direction and by how much, metric by metric."""
    diffs = reward_differences(rows, budget)
    if not diffs:
        return (f"- At {budget:,} steps: no variant and the paper's reward to compare on the same "
                "seeds.")
    ns = sorted({int(d[2]) for per in diffs.values() for d in per.values()})
    pairs = f"{ns[0]}" if len(ns) == 1 else f"{ns[0]}-{ns[-1]}"
    clauses, same, unjudged = [], [], set()
    for m, _, digits, unit, noun, above, below in REWARD_METRICS:
        sides = {}
        for reward, per in diffs.items():
            side = interval_side(per[m][0], per[m][1])
            if side is None:
                unjudged.add(reward)
            else:
                sides.setdefault(side, []).append(reward)
        for side, (one, several) in ((1, above), (-1, below)):
            names = sides.get(side, [])
            if not names:
                continue
            said = []
            for reward in names:
                mean, half, _ = diffs[reward][m]
                said.append((f"{reward} " if len(names) > 1 else "")
                            + f"{mean:+.{digits}f} {unit} [{mean - half:+.{digits}f}, "
                            f"{mean + half:+.{digits}f}]")
            clauses.append(f"{words_list(f'`{r}`' for r in names)} "
                           f"{one if len(names) == 1 else several} ({', '.join(said)})")
        if sides.get(0) and not sides.get(1) and not sides.get(-1):
            same.append(noun)
    intro = (f"- At {budget:,} steps, each variant against the paper's reward on the same seeds "
             f"({pairs} pairs; variant minus paper, mean [95 % CI]): ")
    if not clauses:
        text_ = ("none differs beyond the paired 95 % intervals in " + words_list(same)
                 if same else "no paired interval")
    else:
        text_ = "; ".join(clauses)
        if same:
            text_ += "; none differs in " + words_list(same)
    if unjudged:
        text_ += (f" ({words_list(f'`{r}`' for r in sorted(unjudged))}: fewer than 2 paired "
                  "seeds for some metric, not judged there)")
    return intro + text_ + "."


def rewards_section(path):
    rows = load(path)
    if not rows:
        return []
    lines = ["## Reward variants", "",
             f"`{os.path.basename(path)}`: AirPilot trained with each reward of docs/rewards.md, "
             "flown to random targets; mean ± 95 % CI over seeds.", "",
             "| reward | steps | n | " + " | ".join(m[1] for m in REWARD_METRICS) + " |",
             "|---|---|---|" + "---|" * len(REWARD_METRICS)]
    bs = sorted({r["timesteps"] for r in rows})
    for b in bs:
        for reward in REWARDS:
            group = [r["summary"] for r in rows if r["reward"] == reward and r["timesteps"] == b]
            if not group:
                continue
            cells = [metric_cell([s[m] for s in group], d) for m, _, d, *_ in REWARD_METRICS]
            lines.append(f"| {reward} | {b:,} | {len(group)} | " + " | ".join(cells) + " |")
    lines += ["", "Each variant is trained and flown with the paper's reward's seeds (the same "
              "evaluation targets), so each seed gives a paired difference, variant minus paper "
              "(docs/experiments.md); a variant differs from the paper's reward where "
              "the Student-t 95 % interval of the mean difference (n - 1 degrees of freedom, the "
              "claims' interval) excludes 0. The table's ± are each reward's own interval over "
              "seeds, not the interval of a difference.", ""]
    lines += [reward_sentence(rows, b) for b in bs]
    lines.append("")
    return lines


def cost_section(rows, wall_dir, names):
    lines = ["## Cost", ""]
    for name in names:
        path = os.path.join(wall_dir, f"{name}.wall_s") if wall_dir else ""
        if path and os.path.exists(path):
            seconds = sum(int(x) for x in open(path).read().split())
            lines.append(f"- `{name}.toml`: {seconds / 60:.1f} minutes of wall time in all "
                         "(`airpilot sweep --jobs 2`, `scripts/reproduce.sh`, on the machine "
                         "that wrote the files).")
    for learner in ("ppo", "sb3"):
        w = [r["wall_s"] for r in rows if r["learner"] == learner and r["controller"] in
             ("airpilot", "steady-state")]
        if w:
            lines.append(f"- {LEARNER[learner]} runs: {len(w)}, median {np.median(w):.1f} s, "
                         f"longest {max(w):.1f} s each (a run that found its training in the "
                         "store counts only its evaluation).")
    lines.append("")
    return lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", help="the reproduction sweep's results file")
    p.add_argument("--rewards", help="the rewards sweep's results file")
    p.add_argument("--wall", help="folder of <study>.wall_s files (seconds per invocation)")
    p.add_argument("--out", help="the document to write (default: stdout)")
    p.add_argument("--claims", action="store_true", help="print the claim table only")
    args = p.parse_args(argv)
    rows = load(args.results)
    results = claim_results(rows)
    bs = budgets(rows)
    if args.claims:
        print("\n".join(claim_table(results, bs)))
        return 0
    n_seeds = len({r["seed"] for r in rows})
    lines = ["# Does AirPilot hold up? The reproduction study", "",
             "Generated by `analysis/reproduction.py` from the files of `bash scripts/reproduce.sh` "
             "(do not edit by hand). Study: `experiments/configs/reproduction.toml`, "
             f"{len(rows)} runs, {n_seeds} seeds; each run trains its policy (or takes it from the "
             "study's training store) and flies it to the run's seeded evaluation targets, the "
             "fixed target (5, 5, 1.5) or random ones. The paper's readings are the defaults "
             "(docs/baselines.md); its other readings have sections of their own below.", "",
             "## The claims", ""]
    lines += claim_table(results, bs) + [""]
    lines += claim_sentences(results, bs) + [""]
    lines += detail_tables(results, bs)
    figure = os.path.join(os.path.dirname(args.out), "reproduction_curves.png") if args.out else ""
    lines += curves_section(rows, figure)
    lines += gains_section(rows)
    lines += variant_section(
        rows, "per_axis", "Eq. 7 per axis (`task.velocity_norm = \"per_axis\"`)",
        "The paper's `Velocity / (abs(Velocity) + 1)` read per component: up to sqrt(2) m/s on "
        "the (5, 5) diagonal. The paper's AirPilot flew 0.92 m/s x 1.21 = 1.11 m/s, which only "
        "this reading allows. Our PPO, calm air.")
    lines += variant_section(
        rows, "failing_start", "A first policy that fails (`ppo.initial_action = [-1, -1, 1]`)",
        "The paper's Fig. 14-16 start at EffectiveSpeed 0: here the first policy flies Kp 0.1, "
        "Ki 0, Kd 2, which never settles in an episode. Our PPO, calm air.")
    if args.rewards and os.path.exists(args.rewards):
        lines += rewards_section(args.rewards)
    lines += cost_section(rows, args.wall, ["reproduction", "rewards"])
    doc = "\n".join(lines).rstrip() + "\n"
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            f.write(doc)
        os.replace(args.out + ".tmp", args.out)
    else:
        sys.stdout.write(doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
