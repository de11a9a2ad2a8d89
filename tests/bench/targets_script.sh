#!/bin/bash
# bench/targets.sh still agrees with the programs it runs: a quick run prints its table with a
# number measured for each of the eight targets and a verdict, and the farm's ratio to the
# bare loop beside them; a build without the programs is refused with exit 2 and the program
# it lacks.
set -euo pipefail
script=$1 build=$2
out=$("$script" --quick "$build")
rows=$(grep -cE '^\| [^|]+ \| [0-9]+(\.[0-9]+)?[^|]* \| [^|]+ \| (yes|no) \|$' <<< "$out" || true)
if [[ $rows != 8 ]]; then
  echo "FAIL: expected 8 measured targets, found $rows in:"
  echo "$out"
  exit 1
fi
ratio="^The farm against PHOLD's bare loop at the farm's own depth: "
ratio+="[0-9.]+ \([0-9.]+ \.\. [0-9.]+, 11 pairs\); mean pending events in the farm: [0-9.]+;"
if ! grep -qE "$ratio" <<< "$out"; then
  echo "FAIL: no ratio of the farm to the bare loop in:"
  echo "$out"
  exit 1
fi
set +e
err=$("$script" /nonexistent 2>&1 > /dev/null)
status=$?
set -e
expected="targets: /nonexistent/bench/kernel_ratio is not built (docs/performance.md says how)"
if [[ $status != 2 || $err != "$expected" ]]; then
  echo "FAIL: a missing build gave exit $status and '$err'"
  exit 1
fi
echo "PASS: 8 targets measured"
