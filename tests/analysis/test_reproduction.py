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
variant = "paper"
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
    """runs_: list of (controller, steps, targets, seed, summary dict, gains or None)."""
    with h5py.File(path, "w") as f:
        g_runs = f.create_group("runs")
        for index, (controller, steps, targets, seed, s, gains) in enumerate(runs_):
            g = g_runs.create_group(f"{index:016x}")
            g.attrs.update(status="complete", index=index, controller=controller, wall_s=1.0)
            g.create_group("axes").attrs.update({"run.seed": str(seed)})
            g["config_toml"] = CONFIG.format(steps=steps, controller=controller, seed=seed,
                                             targets=targets).encode()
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
