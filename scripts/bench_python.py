"""The Python benchmarks of docs/performance.md, each beside its reference in the same run,
alternating, ROUNDS rounds, medians:

1. vecenv: airpilot.make_vec_env(8, threads=2) stepped through SB3's VecEnv.step (mid-range gains,
   auto-resets included) against `airpilot bench --envs 8 --threads 2` (the same env and actions,
   in C++) in env steps/s.
2. learners: one run of the paper's budget (20,480 steps, experiments/configs/paper.toml's [train],
   evaluations off but the final one) with SB3's PPO (train.learner = "sb3") against ours: the
   run's own wall_s (training + the final 10-episode evaluation) and the process's wall time
   (Python and torch start-up included).

  PYTHONPATH=build/python:../shared/pydeps /usr/bin/python3 scripts/bench_python.py --rounds 5
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import airpilot

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
AIRPILOT = os.path.join(ROOT, "build", "bin", "airpilot")


def cpp_bench(seconds):
    out = subprocess.run([AIRPILOT, "bench", "--envs", "8", "--threads", "2", "--seconds",
                          str(seconds), "--repeats", "1", "--json"], check=True,
                         capture_output=True, text=True).stdout
    return [r for r in json.loads(out)["results"] if r["threads"] == 2][0]["env_steps_per_s"]


def python_bench(seconds):
    vec = airpilot.make_vec_env(8, threads=2)
    vec.reset()
    actions = np.zeros((8, 3), np.float32)  # mid-range gains, as airpilot bench flies
    for _ in range(20):
        vec.step(actions)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        vec.step(actions)
        steps += 8
    return steps / (time.perf_counter() - start)


def timed_run(learner, folder, k):
    config = os.path.join(folder, f"{learner}.toml")
    with open(config, "w") as f:
        f.write(f'base = "{ROOT}/experiments/configs/paper.toml"\n[train]\nlearner = "{learner}"\n'
                "eval_interval = 0\ncheckpoint_interval = 0\n")
    out = os.path.join(folder, f"{learner}_{k}.h5")
    start = time.perf_counter()
    text = subprocess.run([AIRPILOT, "run", config, "--out", out, "--json"], check=True,
                          capture_output=True, text=True).stdout
    process = time.perf_counter() - start
    return json.loads(text)["wall_s"], process


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--seconds", type=float, default=1.5)
    p.add_argument("--skip", choices=["vecenv", "learners"], action="append", default=[])
    args = p.parse_args()
    result = {}
    if "vecenv" not in args.skip:
        rows = []
        for k in range(args.rounds):
            c = cpp_bench(args.seconds)
            py = python_bench(args.seconds)
            rows.append((c, py, py / c))
            print(f"vecenv round {k}: C++ {c:.0f} steps/s, Python {py:.0f} steps/s, "
                  f"ratio {py / c:.3f}", flush=True)
        result["vecenv"] = {"cpp_median": statistics.median(r[0] for r in rows),
                            "python_median": statistics.median(r[1] for r in rows),
                            "ratio_median": statistics.median(r[2] for r in rows),
                            "ratio_range": [min(r[2] for r in rows), max(r[2] for r in rows)]}
    if "learners" not in args.skip:
        with tempfile.TemporaryDirectory() as folder:
            rows = []
            for k in range(args.rounds):
                ours = timed_run("ppo", folder, k)
                sb3 = timed_run("sb3", folder, k)
                rows.append(ours + sb3)
                print(f"learners round {k}: ours {ours[0]:.2f} s (process {ours[1]:.2f} s), "
                      f"SB3 {sb3[0]:.2f} s (process {sb3[1]:.2f} s), ratio "
                      f"{sb3[0] / ours[0]:.1f}", flush=True)
        result["learners"] = {"ours_run_s": statistics.median(r[0] for r in rows),
                              "ours_process_s": statistics.median(r[1] for r in rows),
                              "sb3_run_s": statistics.median(r[2] for r in rows),
                              "sb3_process_s": statistics.median(r[3] for r in rows),
                              "ratio_median": statistics.median(r[2] / r[0] for r in rows)}
    print(json.dumps(result))


if __name__ == "__main__":
    sys.exit(main())
