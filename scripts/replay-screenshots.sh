#!/usr/bin/env bash
# Regenerates the replay screenshots in docs/: each reference line at a chosen moment, drawn
# by `cropline animate` in headless Chromium. Usage: scripts/replay-screenshots.sh [CROPLINE]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cropline="${1:-$root/build/release/cli/cropline}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
shots=("kale_pipeline_two_arms 30" "broccoli_row 40" "seedling_transplanter 45"
       "examples/transplanter_to_watering 95")
for shot in "${shots[@]}"; do
  read -r scenario at <<< "$shot"
  name="$(basename "$scenario")"
  "$cropline" animate "$root/scenarios/$scenario.toml" -o "$work/$name.html" --to "120 s" > /dev/null
  chromium --headless --no-sandbox --disable-gpu --user-data-dir="$work/profile" \
    --virtual-time-budget=2000 --window-size=1150,440 --hide-scrollbars \
    --screenshot="$root/docs/replay-$name.png" "file://$work/$name.html#t=$at" 2> /dev/null
  echo "docs/replay-$name.png: $scenario at $at s"
done
