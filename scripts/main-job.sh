#!/usr/bin/env bash
# Sets up, builds and runs the main job: the nightly batch of the reference lines into
# results/nightly.db (resuming if it was interrupted), its HTML report results/nightly.html,
# and CSV and JSON exports (per point, per run, and machine states by point).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
cropline=./build/release/cli/cropline
mkdir -p results
$cropline batch experiments/sweeps/nightly.toml --db results/nightly.db
$cropline report results/nightly.db -o results/nightly.html
$cropline export results/nightly.db --format csv -o results/nightly.csv
$cropline export results/nightly.db --format json -o results/nightly.json
$cropline export results/nightly.db --format csv --table runs -o results/nightly-runs.csv
$cropline export results/nightly.db --format csv --table states -o results/nightly-states.csv
echo
echo "report:  $(pwd)/results/nightly.html (self-contained: open it in any browser, offline)"
echo "results: $(pwd)/results/nightly.db (SQLite; see docs/results-store.md)"
echo "         $(pwd)/results/nightly.csv, nightly.json (per point: mean and 95 % interval of every KPI)"
echo "         $(pwd)/results/nightly-runs.csv (every KPI of every run)"
echo "         $(pwd)/results/nightly-states.csv (each machine's share of each state, by point)"
