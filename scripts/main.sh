#!/usr/bin/env bash
# The main job: set up and build, then the small version of the paper's experiments
# (experiments/configs/quick.toml: PX4 default, tuned PID, steady-state PID and AirPilot, 3 seeds)
# into one HDF5 file, its report with the paper's comparisons, the paper's figures, and a video of
# PX4's default controller beside AirPilot flying to (5, 5, 1.5).
# Rerunning continues (--resume) rather than starting over; delete out/quick to start afresh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --main
out=out/quick
mkdir -p "$out"
build/bin/airpilot sweep experiments/configs/quick.toml --out "$out/quick.h5" --jobs "$(nproc)" --resume
build/bin/airpilot report "$out/quick.h5" | tee "$out/report.md"
/usr/bin/python3 analysis/figures.py "$out/quick.h5" --out "$out/figures"
build/bin/airpilot render "$out/quick.h5" --run controller=px4-default,seed=0,targets=fixed \
  --versus controller=airpilot,seed=0,targets=fixed --out "$out/px4_vs_airpilot.mp4"
echo "main: results in $out/quick.h5, report in $out/report.md, figures in $out/figures/," \
  "video $out/px4_vs_airpilot.mp4"
