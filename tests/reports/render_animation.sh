#!/usr/bin/env bash
# Replays a kale line (an arm moving between its places, kale riding the belt) in headless
# Chromium and checks the drawing against the trace at two chosen moments, and that play
# advances the clock (check_animation.py). Saves a screenshot beside the test's build files.
set -euo pipefail
cropline="$1"
artifacts="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$cropline" animate "$root/scenarios/kale_pipeline.toml" -o "$work/kale.html" --to "120 s" > /dev/null
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$work/profile")
dom() { chromium "${flags[@]}" --virtual-time-budget="$2" --dump-dom "file://$work/kale.html#$1" 2>/dev/null; }
dom "t=43.3" 2000 > "$work/t1.html"
dom "t=77.85" 2000 > "$work/t2.html"
dom "play&speed=100" 3000 > "$work/played.html"
chromium "${flags[@]}" --virtual-time-budget=2000 --window-size=1300,520 \
  --screenshot="$artifacts/replay-screenshot.png" "file://$work/kale.html#t=43.3" 2>/dev/null || true
python3 "$here/check_animation.py" "$work/kale.html" "$work/t1.html" 43.3 "$work/t2.html" 77.85 "$work/played.html"
