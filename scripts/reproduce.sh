#!/usr/bin/env bash
# The reproduction study of docs/reproduction.md: experiments/configs/reproduction.toml (every
# controller, both learners, four budgets, fixed and random targets, calm and 2 m/s wind, 10
# seeds) and experiments/configs/rewards.toml (four rewards x two budgets, 10 seeds), then the
# document from the data (analysis/reproduction.py). Resumes where it stopped (--resume); each
# sweep's wall time is written beside its results and quoted by the document.
# SB3 comes from PYDEPS (default ../shared/pydeps). Usage: scripts/reproduce.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/reproduction}
pydeps=${PYDEPS:-$(cd .. && pwd)/shared/pydeps}
mkdir -p "$out"
export PYTHONPATH="$pydeps"
for study in reproduction rewards; do
  if [ ! -f "$out/$study.h5" ] || [ -d "$out/$study.h5.parts" ]; then
    start=$(date +%s)
    build/bin/airpilot sweep "experiments/configs/$study.toml" --out "$out/$study.h5" --jobs 2 \
      --resume
    # Seconds of this invocation (a resumed sweep adds its own to the earlier ones).
    echo "$(( $(date +%s) - start ))" >> "$out/$study.wall_s"
  fi
done
/usr/bin/python3 analysis/reproduction.py "$out/reproduction.h5" --rewards "$out/rewards.h5" \
  --wall "$out" --out docs/reproduction.md
echo "reproduce: docs/reproduction.md from $out"
