#!/usr/bin/env bash
# The main job: set up and build, then the reproduction study in small
# (experiments/configs/reproduction_quick.toml: PX4 default, the paper's PID, the tuned PID, the
# steady-state PID and AirPilot at four budgets, fixed and random targets, 3 seeds, our PPO, calm
# air) into one HDF5 file; the claim table (each of the paper's claims per budget: where it holds,
# fails or reverses); the report; the paper's figures; and a video of PX4's default controller
# beside AirPilot (204,800 steps) flying to (5, 5, 1.5). The whole study, with SB3 and wind, is
# scripts/reproduce.sh (docs/reproduction.md).
# Rerunning continues (--resume) rather than starting over; delete out/quick to start afresh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --main
out=out/quick
mkdir -p "$out"
build/bin/airpilot sweep experiments/configs/reproduction_quick.toml --out "$out/quick.h5" \
  --jobs "$(nproc)" --resume
/usr/bin/python3 analysis/reproduction.py "$out/quick.h5" --claims | tee "$out/claims.md"
build/bin/airpilot report "$out/quick.h5" > "$out/report.md"
/usr/bin/python3 analysis/figures.py "$out/quick.h5" --out "$out/figures"
build/bin/airpilot render "$out/quick.h5" --run controller=px4-default,seed=0,targets=fixed \
  --versus controller=airpilot,seed=0,targets=fixed,timesteps=204800 \
  --out "$out/px4_vs_airpilot.mp4"
echo "main: results in $out/quick.h5, claims in $out/claims.md, report in $out/report.md," \
  "figures in $out/figures/, video $out/px4_vs_airpilot.mp4"
