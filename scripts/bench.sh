#!/usr/bin/env bash
# The flying core's benchmark, as recorded in docs/performance.md: per run, bare mujoco-testspeed
# on 1 and 2 threads, then `airpilot bench` (which measures bare mj_step in-process too), and the
# ratios. Usage: scripts/bench.sh [RUNS] [MODEL]. Run on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
model=${2:-models/airframes/clover4/scene.xml}
# With several threads testspeed prints the total on a line of its own (the other is thread 0's).
testspeed() {
  if [ "$1" = 1 ]; then mujoco-testspeed "$model" 200000 1 | awk '/ Steps per second/ {print $5}'
  else mujoco-testspeed "$model" 200000 "$1" | awk '/Total steps per second/ {print $6}'; fi
}
echo "run ts1 ts2 ts_scaling env1_physics raw1 ratio1 env2_physics raw2 ratio2 env_scaling scaling_vs_testspeed"
for run in $(seq "$runs"); do
  ts1=$(testspeed 1)
  ts2=$(testspeed 2)
  json=$(build/bin/airpilot bench --model "$model" --envs 8 --threads 2 --seconds 3 --repeats 3 --json)
  python3 - "$run" "$ts1" "$ts2" "$json" <<'PY'
import json, sys
run, ts1, ts2, data = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), json.loads(sys.argv[4])
one, two = data["results"][0], data["results"][1]
ts_scaling = ts2 / ts1
env_scaling = two["physics_steps_per_s"] / one["physics_steps_per_s"]
print(f"{run} {ts1:.0f} {ts2:.0f} {ts_scaling:.2f} {one['physics_steps_per_s']:.0f} "
      f"{one['raw_mj_step_per_s']:.0f} {one['ratio']:.3f} {two['physics_steps_per_s']:.0f} "
      f"{two['raw_mj_step_per_s']:.0f} {two['ratio']:.3f} {env_scaling:.2f} "
      f"{env_scaling / ts_scaling:.2f}")
PY
done
