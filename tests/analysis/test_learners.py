"""analysis/learners.py: docs/learners.md from a learners sweep and the pendulum runs. On a
hand-made results file and hand-made pendulum runs, the tables hold the means and 95 % intervals
of the data, and each plain sentence says what the intervals say (apart, or overlapping)."""
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "analysis", "learners.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import results as R  # noqa: E402


def write_sweep(path, speeds):
    """speeds: (learner, timesteps) -> per-seed EffectiveSpeed; the other metrics fixed."""
    with h5py.File(path, "w") as f:
        runs = f.create_group("runs")
        index = 0
        for (learner, steps), values in speeds.items():
            for seed, speed in enumerate(values):
                g = runs.create_group(f"{index:016x}")
                g.attrs.update(status="complete", index=index, controller="airpilot",
                               wall_s=1.0 + index)
                g.create_group("axes").attrs.update({"train.learner": learner,
                                                     "train.timesteps": str(steps),
                                                     "run.seed": str(seed)})
                g.create_group("evaluation/summary").attrs.update(
                    success_rate=1.0, effective_speed_mps=speed, settling_time_s=8.0 + seed,
                    overshoot_m=0.05)
                index += 1


def build(tmp_path, speeds, pendulum=None):
    sweep = tmp_path / "learners.h5"
    write_sweep(sweep, speeds)
    args = [sys.executable, SCRIPT, str(sweep), "--out", str(tmp_path / "learners.md")]
    if pendulum:
        paths = []
        for name, data in pendulum.items():
            p = tmp_path / f"{name}.json"
            p.write_text(json.dumps(data))
            paths.append(str(p))
        args[3:3] = ["--pendulum"] + paths
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return (tmp_path / "learners.md").read_text()


def test_the_table_holds_the_means_and_intervals_and_the_sentences_follow_them(tmp_path):
    ours, sb3 = [0.50, 0.52, 0.48, 0.51], [0.70, 0.72, 0.69, 0.71]
    doc = build(tmp_path, {("ppo", 100): ours, ("sb3", 100): sb3,
                           ("ppo", 1000): ours, ("sb3", 1000): [0.49, 0.53, 0.50, 0.47]})
    mean, half, _ = R.mean_ci95(ours)
    assert f"| ours (C++) | 100 | 4 | 100 ± 0 | {mean:.3f} ± {half:.3f} |" in doc
    assert ("At 100 steps the learners differ beyond the 95 % intervals in EffectiveSpeed "
            f"({np.mean(ours):.3f} ours vs {np.mean(sb3):.3f} SB3); the other metrics' intervals "
            "overlap.") in doc
    assert "At 1,000 steps our PPO and SB3's learn the task alike" in doc
    assert "Our learner learns as SB3 does" not in doc  # not at every budget


def test_agreement_at_every_budget_is_said_and_the_pendulum_verdicts_follow(tmp_path):
    same = [0.5, 0.6, 0.55]
    run = lambda returns: [{"seed": k, "mean_return": r, "train_wall_s": 40.0}
                           for k, r in enumerate(returns)]
    config = {"n_steps": 1024, "normalize": "none"}
    pendulum = {"ours": {"config": config, "runs": {"airpilot": run([-150, -160, -170])}},
                "gym": {"config": config, "runs": {"gymnasium": run([-500, -510, -520])}}}
    doc = build(tmp_path, {("ppo", 100): same, ("sb3", 100): same}, pendulum)
    assert "Our learner learns as SB3 does" in doc
    assert "| SB3 2.2.1 | our pendulum | 3 | -160 | -170 to -150 |" in doc
    assert "differs between the two pendulums beyond the 95 % intervals (-160 on ours vs -510" \
        in doc


def pendulum_runs(returns, wall=40.0, **extra):
    return [{"seed": k, "mean_return": r, "train_wall_s": wall, **extra}
            for k, r in enumerate(returns)]


def test_our_ppo_and_sb3_share_the_pendulum_table_and_the_verdict_follows_the_intervals(tmp_path):
    config = {"n_steps": 1024, "normalize": "none"}
    ours = [-150.0, -160.0, -170.0, -155.0]
    sb3 = [-152.0, -175.0, -165.0, -158.0]
    pendulum = {"ours": {"config": config, "learner": "ours",
                         "runs": {"airpilot": pendulum_runs(ours, 2.0, train_cpu_s=1.5)}},
                "sb3": {"config": config, "runs": {"airpilot": pendulum_runs(sb3)}}}
    doc = build(tmp_path, {("ppo", 100): [0.5], ("sb3", 100): [0.5]}, pendulum)
    mean, half, _ = R.mean_ci95(ours)
    title = "our pendulum"
    assert (f"| ours (C++) | {title} | 4 | -158 | -170 to -150 | {mean:.0f} ± {half:.0f} "
            "| 2.0 (2.0-2.0) |") in doc
    # A file without a learner is SB3's (the files from before our PPO had rows).
    assert f"| SB3 2.2.1 | {title} | 4 | -162 |" in doc
    assert doc.index("| ours (C++) |") < doc.index("| SB3 2.2.1 | our pendulum")
    assert ("our PPO learns as SB3's does: the 95 % intervals of the mean return overlap "
            f"({np.mean(ours):.0f} ours vs {np.mean(sb3):.0f} SB3), and our median -158 is at "
            "least SB3's -162. Ours trains in a median 2.0 s (1.5 s of CPU, its whole command), "
            "SB3 in 40 s: 20 x ours.") in doc

    # Ours far below: the sentence says it trails, and that its median is below SB3's.
    pendulum["ours"]["runs"]["airpilot"] = pendulum_runs([-400.0, -410.0, -420.0, -405.0], 2.0)
    doc = build(tmp_path, {("ppo", 100): [0.5], ("sb3", 100): [0.5]}, pendulum)
    assert ("our PPO trails SB3's beyond the 95 % intervals (-409 ours vs -162 SB3); our median "
            "-408 is below SB3's -162. Ours trains in a median 2.0 s, SB3") in doc


def test_without_a_learners_file_the_clover_section_of_the_doc_is_kept(tmp_path):
    config = {"n_steps": 1024, "normalize": "none"}
    first = build(tmp_path, {("ppo", 100): [0.50, 0.52], ("sb3", 100): [0.70, 0.72]},
                  {"sb3": {"config": config, "runs": {"airpilot": pendulum_runs([-150, -160])}}})
    clover = first[first.index("## The paper's task"):first.index("## The pendulum")]
    runs = tmp_path / "ours_only.json"
    runs.write_text(json.dumps({"config": config, "learner": "ours",
                                "runs": {"airpilot": pendulum_runs([-140, -145], 2.0)}}))
    out = tmp_path / "learners.md"
    r = subprocess.run([sys.executable, SCRIPT, "--pendulum", str(runs), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    doc = out.read_text()
    assert doc[doc.index("## The paper's task"):doc.index("## The pendulum")] == clover
    assert "| ours (C++) | our pendulum" in doc and "| SB3 2.2.1 | our pendulum" not in doc
    # No doc to keep it from: refused, naming the file, and nothing written.
    missing = tmp_path / "none.md"
    r = subprocess.run([sys.executable, SCRIPT, "--pendulum", str(runs), "--out", str(missing)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and str(missing) in r.stderr and not missing.exists()
