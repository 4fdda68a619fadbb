"""analysis/reproduction.py: docs/reproduction.md from a reproduction sweep. On a hand-made results
file, each claim's change is the mean paired difference of the data, its verdict follows the paired
95 % interval (reproduced, not reproduced, reversed), "holds" names the budget from which it holds,
the Fig. 17 shape verdicts follow the stored gains, and the learning curve is one training chain
with each budget's evaluations as points."""
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "analysis", "reproduction.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import results as R  # noqa: E402

CONFIG = """[task]
velocity_norm = "vector"
[reward]
variant = "{reward}"
[disturbances]
wind_mode = "off"
wind_speed_max = 3.0
[ppo]
initial_action = [0.0, 0.0, 0.0]
[train]
learner = "ppo"
timesteps = {steps}
[run]
controller = "{controller}"
seed = {seed}
[evaluation]
targets = "{targets}"
"""
SEEDS = 4
EVAL_INTERVAL = 100


def chain_speed(seed, step):
    """The periodic evaluation of a seed's training at a step."""
    return 0.5 + 0.01 * seed + step / 10000


def summary(speed, overshoot=0.1, nav=0.05, settle=8.0):
    return dict(success_rate=1.0, effective_speed_mps=speed, overshoot_m=overshoot,
                nav_error_m=nav, settling_time_s=settle, energy_j=5000.0, max_tilt_deg=8.0)


def write(path, runs_):
    """runs_: list of (controller, steps, targets, seed, summary dict, gains or None[, reward
    variant, "paper" if absent])."""
    with h5py.File(path, "w") as f:
        g_runs = f.create_group("runs")
        for index, (controller, steps, targets, seed, s, gains, *reward) in enumerate(runs_):
            g = g_runs.create_group(f"{index:016x}")
            g.attrs.update(status="complete", index=index, controller=controller, wall_s=1.0)
            g.create_group("axes").attrs.update({"run.seed": str(seed)})
            g["config_toml"] = CONFIG.format(steps=steps, controller=controller, seed=seed,
                                             targets=targets,
                                             reward=reward[0] if reward else "paper").encode()
            g.create_group("evaluation/summary").attrs.update(s)
            if controller in ("airpilot", "steady-state"):
                # One training per seed: each budget's run holds its chain's evaluations up to it.
                e = g.create_group("training/evaluations")
                e["timestep"] = np.arange(EVAL_INTERVAL, steps + 1, EVAL_INTERVAL)
                e["effective_speed_mps"] = [chain_speed(seed, t) for t in e["timestep"][()]]
            if gains is not None:
                t = g.create_group("trajectories/leg_0")
                pe = np.array([5.0, 2.0, 0.5, 0.1])
                t["position"] = np.stack([np.zeros(4), np.zeros(4), np.zeros(4)], axis=1)
                t["target"] = np.stack([pe, np.zeros(4), np.zeros(4)], axis=1)
                t["gains"] = np.asarray(gains, dtype=float)


def study():
    rng = np.random.default_rng(0)
    runs_ = []
    airpilot_fast = [0.80, 0.82, 0.79, 0.81]
    for targets in ("fixed", "random"):
        for seed in range(SEEDS):
            noise = rng.normal(scale=0.01)
            # At 100 steps AirPilot equals its steady-state PID up to noise; at 1000 it is faster
            # (+~23 %) and overshoots more (reversed).
            runs_.append(("airpilot", 100, targets, seed, summary(0.65 + noise), None))
            runs_.append(("steady-state", 100, targets, seed, summary(0.65 - noise), None))
            gains = [[3.0, 0.1, 0.0], [3.0, 0.1, 0.2], [2.0, 0.1, 1.0],
                     [1.2 + 0.05 * seed, 0.1, 1.4]]
            runs_.append(("airpilot", 1000, targets, seed,
                          summary(airpilot_fast[seed], overshoot=0.3 + 0.01 * seed),
                          gains if targets == "fixed" else None))
            runs_.append(("steady-state", 1000, targets, seed, summary(0.65 + 0.005 * seed)))
            runs_.append(("px4-default", 20480, targets, seed, summary(1.2, nav=0.03)))
            runs_.append(("paper-pid", 20480, targets, seed, summary(0.5, nav=0.5 + 0.01 * seed)))
            runs_.append(("tuned-pid", 20480, targets, seed, summary(0.7)))
    return [r if len(r) == 6 else r + (None,) for r in runs_]


def build(tmp_path, *args):
    path = tmp_path / "study.h5"
    write(path, study())
    r = subprocess.run([sys.executable, SCRIPT, str(path), *args], capture_output=True,
                       text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_claim_cells_are_the_paired_changes_with_their_verdicts(tmp_path):
    table = build(tmp_path, "--claims")
    rows = study()
    fast = [r[4]["effective_speed_mps"] for r in rows
            if r[0] == "airpilot" and r[1] == 1000 and r[2] == "fixed"]
    slow = [r[4]["effective_speed_mps"] for r in rows
            if r[0] == "steady-state" and r[1] == 1000 and r[2] == "fixed"]
    change = 100 * np.mean(np.subtract(fast, slow)) / np.mean(slow)
    row = [line for line in table.splitlines()
           if line.startswith("| EffectiveSpeed vs the steady-state PID")
           and "fixed targets" in line][0]
    cells = [c.strip() for c in row.split("|")]
    assert cells[4].startswith("✗"), row  # 100 steps: equal up to noise
    assert cells[5] == f"✓ {change:+.0f} %", row
    assert cells[6] == "from 1,000"
    overshoot = [line for line in table.splitlines() if line.startswith("| overshoot vs")][0]
    assert "↺" in overshoot and "reversed at 1,000" in overshoot
    # AirPilot's navigation error is above PX4's (reversed), below the paper's PID (reproduced).
    px4 = [line for line in table.splitlines() if "default PX4 position" in line][0]
    assert px4.count("↺") == 2 and "at no budget" in px4
    paper_pid = [line for line in table.splitlines() if "paper's PID" in line][0]
    assert "✓ -90 %" in paper_pid and "at every budget (from 100)" in paper_pid


def test_the_document_has_every_section_and_the_gain_shape_follows_the_data(tmp_path):
    build(tmp_path, "--out", str(tmp_path / "doc.md"))
    doc = (tmp_path / "doc.md").read_text()
    for heading in ("## The claims", "### EffectiveSpeed vs the steady-state PID",
                    "## The gain schedule (paper Fig. 17)", "## Cost"):
        assert heading in doc
    kp = [line for line in doc.splitlines() if line.startswith("| ours, calm, fixed targets | Kp")]
    far_minus_near = [3.0 - (1.2 + 0.05 * s) for s in range(SEEDS)]
    mean, half, _ = R.mean_ci95(far_minus_near)
    assert kp and f"falls near the target: reproduced ({mean:+.2f} ± {half:.2f})" in kp[0]
    kd = [line for line in doc.splitlines() if line.startswith("| ours, calm, fixed targets | Kd")]
    assert kd and "rises near the target: reproduced (+1.40 ± 0.00)" in kd[0]
    assert not os.path.exists(tmp_path / "doc.md.tmp")


def test_the_learning_curve_is_one_chain_per_condition_with_each_budgets_evaluations_as_points(
        tmp_path):
    import reproduction
    path = tmp_path / "study.h5"
    write(path, study())
    rows = reproduction.load(str(path))
    panels = reproduction.curve_panels(rows)
    # Random targets are preferred: one condition, one panel.
    assert [p[0] for p in panels] == ["ours, calm, random targets"]
    name, steps, speeds, points, tuned = panels[0]
    np.testing.assert_array_equal(steps, np.arange(100, 1001, 100))
    np.testing.assert_allclose(speeds, [[chain_speed(s, t) for t in steps] for s in range(SEEDS)])
    fig = reproduction.curves_figure(panels, [100, 1000])
    ax = fig.axes[0]
    chains = [a for a in ax.get_children() if a.get_gid() == "chain"]
    assert len(chains) == 1
    np.testing.assert_allclose(chains[0].get_ydata(), speeds.mean(axis=0))
    marks = [a for a in ax.get_children() if a.get_gid() == "budgets"]
    assert len(marks) == 1
    np.testing.assert_array_equal(marks[0].get_xdata(), [100, 1000])
    np.testing.assert_allclose(marks[0].get_ydata(), speeds.mean(axis=0)[[0, 9]])
    drawn = [a for a in ax.get_children() if a.get_gid() == "points"]
    assert len(drawn) == 2
    for controller, line in zip(("airpilot", "steady-state"), drawn):
        expected = [np.mean([r[4]["effective_speed_mps"] for r in study() if r[0] == controller
                             and r[1] == b and r[2] == "random"]) for b in (100, 1000)]
        np.testing.assert_allclose(line.get_ydata(), expected)
        np.testing.assert_allclose(line.get_xdata(), [100, 1000], atol=20)
    labels = ax.get_legend_handles_labels()[1]
    assert set(labels) == {"AirPilot in training (4 seeds)", "budgets", "AirPilot at the budget",
                           "steady-state PID at the budget", "tuned PID"}
    build(tmp_path, "--out", str(tmp_path / "doc.md"))
    doc = (tmp_path / "doc.md").read_text()
    assert "![learning curves](reproduction_curves.png)" in doc
    assert (tmp_path / "reproduction_curves.png").stat().st_size > 5000
    top = [line for line in doc.splitlines() if line.startswith("| 1,000 |")][0]
    assert top.count("±") == 3, top  # the training evaluation, AirPilot and its PID at 1,000


# The rewards study: per seed a shared level (seeds differ far more than the variants do), and
# each variant's offset from the paper's reward at 20,480 steps.
REWARD_SEEDS = 5
LEVEL = [0.40, 0.58, 0.45, 0.62, 0.50]
JITTER = [0.004, -0.003, 0.002, -0.004, 0.001]


def rewards_study():
    """(reward, steps, seed, summary): at 20,480 steps precision is faster than the paper's reward
    (+0.10 m/s on every seed), energy slower and uses less energy, dense only tilts more; at
    204,800 steps no variant differs. Unpaired, the speeds' intervals overlap."""
    runs_ = []
    offsets = {"paper": (0.0, 0.0, 0.0), "dense": (0.0, 0.0, 0.5),
               "energy": (-0.08, -500.0, 0.0), "precision": (0.10, 0.0, 0.0)}
    for steps in (20480, 204800):
        for reward, (speed, energy, tilt) in offsets.items():
            for seed in range(REWARD_SEEDS):
                j = 0.0 if reward == "paper" else JITTER[(seed + len(reward)) % REWARD_SEEDS]
                if steps == 204800:
                    speed, energy, tilt = 0.0, 0.0, 0.0
                s = summary(LEVEL[seed] + speed + j, overshoot=0.05, nav=0.04)
                s.update(energy_j=6000.0 + 300 * seed + energy + 1000 * j,
                         max_tilt_deg=7.5 + seed / 10 + tilt + 10 * j)
                runs_.append((reward, steps, seed, s))
    # A seed that only precision flew: no pair, so it is left out of the comparison.
    runs_.append(("precision", 20480, REWARD_SEEDS, summary(5.0)))
    return runs_


def test_each_reward_is_compared_with_the_papers_by_paired_intervals_over_the_same_seeds(tmp_path):
    import reproduction
    path = tmp_path / "rewards.h5"
    # Written in reverse so that pairing by the order of the runs would pair the wrong seeds.
    write(path, [("airpilot", steps, "random", seed, s, None, reward)
                 for reward, steps, seed, s in reversed(rewards_study())])
    lines = reproduction.rewards_section(str(path))
    at = {b: [line for line in lines if line.startswith(f"- At {b:,} steps")] for b in
          (20480, 204800)}
    assert len(at[20480]) == 1 and len(at[204800]) == 1, lines
    line = at[20480][0]

    def diff(reward, metric):
        by = {(rw, seed): s[metric] for rw, steps, seed, s in rewards_study() if steps == 20480}
        return R.mean_ci95([by[(reward, seed)] - by[("paper", seed)]
                            for seed in range(REWARD_SEEDS)])

    speeds = {rw: [s["effective_speed_mps"] for r2, steps, seed, s in rewards_study()
                   if r2 == rw and steps == 20480 and seed < REWARD_SEEDS]
              for rw in ("paper", "precision")}
    (pm, ph, _), (qm, qh, _) = (R.mean_ci95(speeds[rw]) for rw in ("paper", "precision"))
    assert pm + ph > qm - qh  # unpaired, the intervals overlap: only the pairing shows it
    mean, half, n = diff("precision", "effective_speed_mps")
    assert n == REWARD_SEEDS and mean - half > 0
    prefix = ("- At 20,480 steps, each variant against the paper's reward on the same seeds "
              f"({REWARD_SEEDS} pairs; variant minus paper, mean [95 % CI]): ")
    assert line.startswith(prefix), line
    clauses = line[len(prefix):].split("; ")
    assert clauses[0] == f"`precision` is faster ({mean:+.3f} m/s [{mean - half:+.3f}, " \
                         f"{mean + half:+.3f}])", line
    mean, half, _ = diff("energy", "effective_speed_mps")
    assert clauses[1] == f"`energy` is slower ({mean:+.3f} m/s [{mean - half:+.3f}, " \
                         f"{mean + half:+.3f}])", line
    mean, half, _ = diff("energy", "energy_j")
    assert clauses[2] == f"`energy` uses less energy ({mean:+.0f} J [{mean - half:+.0f}, " \
                         f"{mean + half:+.0f}])", line
    mean, half, _ = diff("dense", "max_tilt_deg")
    assert clauses[3] == f"`dense` tilts more ({mean:+.1f} deg [{mean - half:+.1f}, " \
                         f"{mean + half:+.1f}])", line
    assert clauses[4:] == ["none differs in navigation error and overshoot."], line
    assert at[204800][0].endswith("none differs beyond the paired 95 % intervals in "
                                  "EffectiveSpeed, navigation error, overshoot, energy and max "
                                  "tilt."), at[204800][0]
    # With dense's runs as the paper's (it tilts more than all), the others each tilt less: one
    # clause names them all, each with its interval.
    rows = [dict(r, reward={"paper": "dense", "dense": "paper"}.get(r["reward"], r["reward"]))
            for r in reproduction.load(str(path))]
    swapped = reproduction.reward_sentence(rows, 20480)
    assert "; `dense`, `energy` and `precision` each tilt less (dense -0.5 deg [" in swapped, \
        swapped
