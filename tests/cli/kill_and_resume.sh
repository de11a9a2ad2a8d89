#!/usr/bin/env bash
# A batch killed with SIGKILL in the middle keeps every finished run, the store passes
# PRAGMA integrity_check, and a resume finishes with exactly one row per run.
set -euo pipefail
cropline="$1"
# The sweep that keeps a batch busy long enough (data/slow_sweep.toml, or its shorter twin
# under the sanitizers).
sweep="$2"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
db="$work/results.db"

"$cropline" batch "$sweep" --db "$db" --jobs 2 2>/dev/null &
pid=$!
# Wait until some runs, but not all, are stored.
for _ in $(seq 1 600); do
  n=$(sqlite3 "$db" "SELECT COUNT(*) FROM runs" 2>/dev/null || echo 0)
  if [[ "$n" -ge 10 ]]; then break; fi
  sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
before=$(sqlite3 "$db" "SELECT COUNT(*) FROM runs")
echo "killed with $before of 120 runs stored"
[[ "$before" -ge 10 && "$before" -lt 120 ]] || { echo "FAIL: the kill did not land mid-batch"; exit 1; }
[[ "$(sqlite3 "$db" "PRAGMA integrity_check")" == "ok" ]] || { echo "FAIL: integrity"; exit 1; }
# Every stored run is complete: its KPIs are there (five of the line, the items of its source
# and its sink, four of each of its two buffers).
partial=$(sqlite3 "$db" "SELECT COUNT(*) FROM runs r WHERE (SELECT COUNT(*) FROM kpis k WHERE k.run_id = r.id) != 15")
[[ "$partial" == 0 ]] || { echo "FAIL: $partial half-written runs"; exit 1; }

"$cropline" batch "$sweep" --db "$db" --jobs 2 2>/dev/null
after=$(sqlite3 "$db" "SELECT COUNT(*) FROM runs")
distinct=$(sqlite3 "$db" "SELECT COUNT(*) FROM (SELECT scenario_id, replication FROM runs GROUP BY 1, 2)")
echo "after resume: $after runs, $distinct distinct"
[[ "$after" == 120 && "$distinct" == 120 ]] || { echo "FAIL: expected exactly 120 runs"; exit 1; }
[[ "$(sqlite3 "$db" "PRAGMA integrity_check")" == "ok" ]] || { echo "FAIL: integrity"; exit 1; }
echo "PASS"
