#!/usr/bin/env bash
# The learner parity study of docs/learners.md: the learners sweep (SB3's PPO and ours, 10 seeds,
# 20,480 and 204,800 steps; experiments/configs/learners.toml), our PPO and SB3's on our pendulum
# by one protocol (10 seeds each, RL-Zoo's config as it is), SB3 on Gymnasium's Pendulum-v1 (5
# seeds; one process per env kind) and, with VecNormalize, on both (5 seeds each), then the doc
# from the data.
# SB3 and Gymnasium come from PYDEPS (default ../shared/pydeps). Resumes where it stopped; about
# 35 minutes on two cores (the 5 more SB3 seeds on our pendulum: about 4 of them).
# Usage: scripts/learners_study.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/learners}
pydeps=${PYDEPS:-$(cd .. && pwd)/shared/pydeps}
mkdir -p "$out"
export PYTHONPATH="$pydeps"
build/bin/airpilot sweep experiments/configs/learners.toml --out "$out/learners.h5" --jobs 2 --resume
# RL-Zoo's config as it is (no normalisation), then with VecNormalize of observations and rewards.
for variant in plain normalized; do
  flag="" kinds="airpilot gymnasium"
  # With VecNormalize, also Gymnasium's pendulum started from our reset stream: env or seeds?
  if [ "$variant" = normalized ]; then flag="--normalize" kinds="$kinds gymnasium_our_starts"; fi
  pids=()
  for kind in $kinds; do
    # Our pendulum without normalisation is where our PPO and SB3's meet: 10 seeds there.
    seeds=5
    if [ "$variant" = plain ] && [ "$kind" = airpilot ]; then seeds=10; fi
    if [ ! -f "$out/pendulum_${variant}_$kind.json" ]; then
      PYTHONPATH="build/python:$pydeps" /usr/bin/python3 scripts/pendulum_parity.py \
        --seeds "$seeds" --kind "$kind" $flag --out "$out/pendulum_${variant}_$kind.json" &
      pids+=($!)
    fi
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
done
# Our PPO (`airpilot train`, seconds per seed) on our pendulum, scored by SB3's protocol.
if [ ! -f "$out/pendulum_plain_ours.json" ]; then
  PYTHONPATH="build/python:$pydeps" /usr/bin/python3 scripts/pendulum_parity.py --seeds 10 \
    --kind airpilot --learner ours --out "$out/pendulum_plain_ours.json"
fi
/usr/bin/python3 analysis/learners.py "$out/learners.h5" --pendulum "$out"/pendulum_*.json \
  --out docs/learners.md
echo "learners: docs/learners.md from $out"
