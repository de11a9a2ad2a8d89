#!/usr/bin/env bash
# The same sweep stored four ways must give identical kpis tables, value for value:
# --jobs 1, --jobs 2, two shards merged, and (when built with MPI) mpirun -np 2.
set -euo pipefail
cropline="$1"
mpi="${2:-OFF}"
here="$(cd "$(dirname "$0")" && pwd)"
sweep="$here/../../experiments/sweeps/examples.toml"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rows() {
  sqlite3 "$1" "SELECT hash, replication, name, printf('%.17g', value) FROM run_kpis ORDER BY 1, 2, 3"
}
"$cropline" batch "$sweep" --db "$work/j1.db" --jobs 1 2>/dev/null
"$cropline" batch "$sweep" --db "$work/j2.db" --jobs 2 2>/dev/null
"$cropline" batch "$sweep" --db "$work/s1.db" --shard 1/2 2>/dev/null
"$cropline" batch "$sweep" --db "$work/s2.db" --shard 2/2 2>/dev/null
"$cropline" merge "$work/merged.db" "$work/s1.db" "$work/s2.db"
rows "$work/j1.db" > "$work/j1.txt"
# 12 runs of the three-station line (5 KPIs, the items of its source and sink, and 4 for each
# of its two buffers) and 12 of the unreliable machine (5, and its source's and sink's items).
[[ $(wc -l < "$work/j1.txt") == 264 ]] || { echo "FAIL: expected 264 KPI rows"; exit 1; }
for other in j2 merged; do
  rows "$work/$other.db" | diff -q "$work/j1.txt" - >/dev/null || { echo "FAIL: $other differs"; exit 1; }
done
if [[ "$mpi" == ON ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  mpirun --oversubscribe -np 2 "$cropline" batch "$sweep" --db "$work/mpi.db" --mpi 2>/dev/null
  rows "$work/mpi.db" | diff -q "$work/j1.txt" - >/dev/null || { echo "FAIL: mpi differs"; exit 1; }
  echo "mpirun -np 2: identical"
fi
echo "PASS"
