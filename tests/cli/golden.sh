#!/usr/bin/env bash
# Golden outputs of the reference scenarios: `cropline run --json` of every reference scenario
# with its own seed (and of every crop cell run deterministic), `cropline schedule --json` of
# every crop cell, and the per-point and machine-state exports of the nightly batch, compared
# byte for byte with tests/golden/. The kernel's event count is
# left out of the comparison: it measures the implementation, not the line.
# Usage: golden.sh CROPLINE [--update]
set -euo pipefail
cropline="$1"
update="${2:-}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
golden="$here/../golden"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

runs=(kale_pipeline kale_pipeline_k2 kale_pipeline_k4 kale_pipeline_two_arms broccoli_row
      seedling_transplanter examples/mm1 examples/three_station_line examples/unreliable_machine)
cells=(kale_pipeline kale_pipeline_k2 kale_pipeline_k4 kale_pipeline_two_arms broccoli_row
       seedling_transplanter)

mkdir -p "$work/run" "$work/schedule"
for s in "${runs[@]}"; do
  "$cropline" run "$root/scenarios/$s.toml" --json > "$work/run/$(basename "$s").json"
done
for s in "${cells[@]}"; do
  "$cropline" run "$root/scenarios/$s.toml" --json --deterministic --replications 2 \
    > "$work/run/$(basename "$s").deterministic.json"
  "$cropline" schedule "$root/scenarios/$s.toml" --json > "$work/schedule/$(basename "$s").json"
done
"$cropline" batch "$root/experiments/sweeps/nightly.toml" --db "$work/nightly.db" 2>/dev/null >/dev/null
"$cropline" export "$work/nightly.db" --format csv > "$work/nightly.csv"
"$cropline" export "$work/nightly.db" --table states > "$work/nightly-states.csv"

if [[ "$update" == --update ]]; then
  rm -rf "$golden/run" "$golden/schedule"
  cp -r "$work/run" "$work/schedule" "$work/nightly.csv" "$work/nightly-states.csv" "$golden/"
  echo "golden outputs written to $golden"
  exit 0
fi

strip() { grep -v '^  "events": [0-9]*,$' "$1"; }
failed=0
for f in "$work"/run/*.json "$work"/schedule/*.json "$work"/nightly*.csv; do
  rel="${f#"$work"/}"
  if [[ ! -f "$golden/$rel" ]]; then
    echo "FAIL: no golden output $rel"
    failed=1
  elif ! diff <(strip "$golden/$rel") <(strip "$f") > "$work/diff"; then
    echo "FAIL: $rel differs from tests/golden/$rel:"
    head -40 "$work/diff"
    failed=1
  fi
done
((failed == 0)) && echo "PASS"
