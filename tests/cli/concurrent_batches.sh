#!/usr/bin/env bash
# Two batches writing to one store at once both finish, and nothing is lost or doubled.
set -euo pipefail
cropline="$1"
# The sweep that keeps a batch busy long enough (data/slow_sweep.toml, or its shorter twin
# under the sanitizers).
sweep="$2"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
db="$work/results.db"

"$cropline" batch "$sweep" --db "$db" --jobs 1 2>"$work/a.err" &
a=$!
"$cropline" batch "$here/../../experiments/sweeps/examples.toml" --db "$db" --jobs 1 2>"$work/b.err" &
b=$!
# The same sweep twice at once: the second stores only what the first has not.
"$cropline" batch "$here/../../experiments/sweeps/examples.toml" --db "$db" --jobs 1 2>"$work/c.err" &
c=$!
# A batch that fails says why: its exit status and the end of what it wrote to stderr.
for p in a b c; do
  wait "${!p}" || {
    rc=$?
    echo "FAIL: batch $p exited with $rc"
    tail -5 "$work/$p.err"
    exit 1
  }
done
runs=$(sqlite3 "$db" "SELECT COUNT(*) FROM runs")
distinct=$(sqlite3 "$db" "SELECT COUNT(*) FROM (SELECT scenario_id, replication FROM runs GROUP BY 1, 2)")
finished=$(sqlite3 "$db" "SELECT COUNT(*) FROM batches WHERE finished IS NOT NULL")
echo "runs $runs, distinct $distinct, finished batches $finished"
# The two runs of examples.toml are one batch: the same sweep by the same software.
[[ "$runs" == 144 && "$distinct" == 144 && "$finished" == 2 ]] || { echo "FAIL"; exit 1; }
[[ "$(sqlite3 "$db" "PRAGMA integrity_check")" == "ok" ]] || { echo "FAIL: integrity"; exit 1; }
echo "PASS"
