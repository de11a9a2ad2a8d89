#!/usr/bin/env bash
# Sets up, builds and runs every test of one preset (release by default; asan for the
# sanitizer build). Usage: scripts/test.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
bash scripts/build.sh "$preset"
ctest --preset "$preset"
