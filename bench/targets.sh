#!/usr/bin/env bash
# Every measured performance target at once, the same way each time: runs the benchmark
# programs of one build and prints one Markdown table of what each target needs, what was
# measured and whether it is met, headed by the date, the machine and the commit, and under
# it the farm's rate as a ratio to the bare loop at the farm's own depth.
# docs/performance.md says what each program measures and how.
#
# Usage: bench/targets.sh [--quick] [BUILD_DIR]   (default build/perf)
#   --quick   tiny runs, to check that the programs and this script still agree; its figures
#             are not measurements
#
# The single-threaded programs run pinned to the second core, when there is one to pin to, so
# that their ratios and rates hold on a shared machine; the batch runs unpinned, on every core.
# The allocation and normal-quantile targets are not timed: tests hold them
# (tests/models/allocation/AllocationTest.cpp, tests/engine/QuantilesTest.cpp).
set -euo pipefail

quick=0
if [[ ${1:-} == --quick ]]; then
  quick=1
  shift
fi
build=${1:-build/perf}
here=$(cd "$(dirname "$0")/.." && pwd)
for program in bench/kernel_ratio bench/farm_scale bench/startup_cost bench/batch_ratio \
  cli/cropline; do
  if [[ ! -x $build/$program ]]; then
    echo "targets: $build/$program is not built (docs/performance.md says how)" >&2
    exit 2
  fi
done

if ((quick)); then
  kernel=(1 100) farm=(2000) startup_runs=5 batch=(1 1)
else
  kernel=(21) farm=() startup_runs=200 batch=(5)
fi
pin=()
if command -v taskset > /dev/null && (($(nproc) > 1)) && taskset -c 1 true 2> /dev/null; then
  pin=(taskset -c 1)
fi

# The first number after `label`, on the first line that holds it.
number_after() {
  awk -v label="$1" 'i = index($0, label) {
    rest = substr($0, i + length(label))
    if (match(rest, /[0-9]+(\.[0-9]+)?/)) { print substr(rest, RSTART, RLENGTH); exit }
  }' <<< "$2"
}
# "yes" when `value op threshold` holds, else "no".
met() { awk -v v="$1" -v t="$3" "BEGIN { print (v $2 t) ? \"yes\" : \"no\" }"; }
# The median with its range, from a line "... median M (min A, max B) over N pairs".
with_range() {
  local pattern='^.*median ([0-9.]+)[^(]*\(min ([0-9.]+), max ([0-9.]+)\) over ([0-9]+) pairs.*$'
  grep -F -- "$1" <<< "$2" | head -n 1 | sed -E "s/$pattern/\\1 (\\2 .. \\3, \\4 pairs)/"
}
# One row of the table: the target, what was measured, and whether `value op threshold` holds
# (the threshold as the row shows it, last).
row() { echo "| $1 | $2 | $6 | $(met "$3" "$4" "$5") |"; }

kernel_out=$("${pin[@]}" "$build/bench/kernel_ratio" "${kernel[@]}")
farm_out=$("${pin[@]}" "$build/bench/farm_scale" "${farm[@]}")
startup_out=$("$build/bench/startup_cost" --runs "$startup_runs" -- "$build/cli/cropline" --help)
batch_out=$("$build/bench/batch_ratio" "$here/experiments/sweeps/nightly.toml" "${batch[@]}")

raw=$(number_after "raw callbacks / bare" "$kernel_out")
coro=$(number_after "coroutines / bare" "$kernel_out")
farm_lines=$(grep -E '^[0-9]+ cells, [0-9]+ items:' <<< "$farm_out")
farm_small=$(sed -n 1p <<< "$farm_lines")
farm_large=$(sed -n 2p <<< "$farm_lines")
rate() { sed -E 's/^.* ([0-9.]+) M events and.*$/\1/' <<< "$1"; }
items() { sed -E 's/^[0-9]+ cells, ([0-9]+) items:.*$/\1/' <<< "$1"; }
rss_ratio=$(number_after "peak RSS at 10x the items over 1x:" "$farm_out")
startup=$(number_after "command   median" "$startup_out")
speedup=$(number_after "speed-up, 2 jobs over 1 (wall)" "$batch_out")
sqlite=$(number_after "SQLite share of CPU, 1 job" "$batch_out")

commit=$(git -C "$here" rev-parse --short HEAD 2> /dev/null || echo unknown)
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
echo "Performance targets, $(date -u +%F), $(nproc) cores ($cpu), commit $commit, $build"
((quick)) && echo "(quick: tiny runs that check the programs, not measurements)"
echo
echo "| target | measured | needed | met |"
echo "|---|---|---|---|"
row "PHOLD, 1000 pending: raw callbacks against the bare loop" \
  "$(with_range "raw callbacks / bare" "$kernel_out")" "$raw" ">=" 0.95 0.95
row "PHOLD, 1000 pending: coroutine processes against the bare loop" \
  "$(with_range "coroutines / bare" "$kernel_out")" "$coro" ">=" 0.90 0.90
for run in "$farm_small" "$farm_large"; do
  row "farm of 100 cells, $(items "$run") items: M events per CPU-second" \
    "$(rate "$run")" "$(rate "$run")" ">=" 20 20
done
row "farm: peak RSS at 10x the items over 1x" "$rss_ratio" "$rss_ratio" "<=" 1.10 "at most 1.10"
row "\`cropline --help\`: ms of CPU a process (median of $startup_runs)" \
  "$startup" "$startup" "<" 4 "under 4"
row "nightly batch: \`--jobs 2\` over \`--jobs 1\`, wall speed-up" \
  "$(with_range "speed-up, 2 jobs over 1 (wall)" "$batch_out")" "$speedup" ">=" 1.8 1.8
row "nightly batch: SQLite's share of the CPU, one job, %" \
  "$(with_range "SQLite share of CPU, 1 job" "$batch_out")" "$sqlite" "<" 5 "under 5"
echo
# Beside the farm's absolute rate, which moves with the machine's load: the farm against the
# limit at its own depth, in pairs run alternately (no target of its own).
depth=$(grep -F "mean pending events in the farm:" <<< "$farm_out" | head -n 1)
echo "The farm against PHOLD's bare loop at the farm's own depth: \
$(with_range "farm / bare loop at its depth" "$farm_out"); ${depth}"
