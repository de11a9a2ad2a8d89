#!/usr/bin/env bash
# Sets up, builds and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
for scenario in scenarios/examples/*.toml; do
  ./build/release/cli/cropline run "$scenario"
  echo
done
