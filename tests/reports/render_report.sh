#!/usr/bin/env bash
# Renders a report in headless Chromium and checks that every chart drew: vega-embed resolved
# for every chart (the page counts them in data-charts), nothing was reported as an error,
# and each chart holds a non-empty SVG. Saves a screenshot beside the test's build files.
set -euo pipefail
cropline="$1"
artifacts="$2"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$cropline" batch "$here/data/report_sweep.toml" --db "$work/r.db" 2>/dev/null
"$cropline" report "$work/r.db" -o "$work/report.html"
charts=$(grep -o 'class="chart"' "$work/report.html" | wc -l)
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$work/profile" --virtual-time-budget=30000)
chromium "${flags[@]}" --dump-dom "file://$work/report.html" > "$work/dom.html" 2>/dev/null
chromium "${flags[@]}" --window-size=1300,3000 --screenshot="$artifacts/report-screenshot.png" \
  "file://$work/report.html" 2>/dev/null || true
drawn=$(grep -o 'data-charts="[0-9]*"' "$work/dom.html" | grep -o '[0-9]*' || echo 0)
echo "charts in the page: $charts, drawn: $drawn"
[[ "$charts" -ge 10 && "$drawn" == "$charts" ]] || { echo "FAIL: not every chart drew"; exit 1; }
if grep -q 'data-errors=' "$work/dom.html"; then
  echo "FAIL: errors: $(grep -o '<div id="errors">[^<]*' "$work/dom.html")"
  exit 1
fi
# Every study's cycle is replayed beside its Gantt chart, and each replay drew.
replays=$(grep -o 'class="replay" data-replay="[0-9]*"' "$work/report.html" | wc -l)
drew=$(grep -o 'class="replay" data-replay="[0-9]*" data-time="[^"]*"' "$work/dom.html" | wc -l)
echo "replays in the page: $replays, drawn: $drew"
[[ "$replays" -ge 1 && "$drew" == "$replays" ]] || { echo "FAIL: not every replay drew"; exit 1; }
# Every chart div holds an SVG with marks in it.
python3 - "$work/dom.html" "$charts" <<'PY'
import re, sys
dom = open(sys.argv[1]).read()
charts = int(sys.argv[2])
blocks = re.findall(r'<div class="chart[^"]*" id="chart\d+"[^>]*>(.*?)</div>', dom, re.S)
empty = [i for i in range(charts) if not re.search(r'id="chart%d"[^>]*>.*?<svg.*?<path' % i, dom, re.S)]
if empty:
    print("FAIL: charts without drawn marks:", empty)
    sys.exit(1)
PY
# What the page says against what the store holds: the line's throughput in every row, the
# paired differences as the stored runs give them, values in numeric order.
python3 "$here/check_report.py" "$work/report.html" "$work/r.db"
[[ -s "$artifacts/report-screenshot.png" ]] || { echo "FAIL: no screenshot"; exit 1; }
echo "PASS"
