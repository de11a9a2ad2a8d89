#!/bin/bash
# The command loads the C library and nothing else at start-up (plus the sanitizers' runtimes in a
# sanitizer build): no libstdc++, {fmt}, toml++, SQLite or Open MPI for the dynamic loader to map
# and relocate in every process. bench/StartupCost.cpp measures what that start-up costs.
set -euo pipefail
bin=$1
needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort | tr '\n' ' ')
for lib in $needed; do
  case $lib in
    libc.so.* | libm.so.* | ld-linux*.so.* | libasan.so.* | libubsan.so.*) ;;
    *) echo "FAIL: $bin needs $lib (needed: $needed)"; exit 1 ;;
  esac
done
echo "PASS: needs $needed"
