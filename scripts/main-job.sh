#!/usr/bin/env bash
# Sets up, builds and runs the main job: the reference lines and the examples, each as a KPI
# table with 95 % confidence intervals, and the calibration against the papers.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
cropline=./build/release/cli/cropline
$cropline calibrate
for scenario in scenarios/*.toml scenarios/examples/*.toml; do
  echo
  $cropline run "$scenario"
done
