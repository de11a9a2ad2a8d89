#!/usr/bin/env bash
# Installs every Debian package cropline needs to build, test, benchmark and report.
# Idempotent: packages already present are skipped by apt, and the package lists are
# refreshed only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libboost-graph-dev libboost-math-dev
  libsqlite3-dev libsqlitecpp-dev sqlite3
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libpcg-cpp-dev libfmt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libopenmpi-dev openmpi-bin
  clang-format clang-tidy ccache python3
)
# The report's charting libraries come from the npm registry; Node.js from Debian if absent.
if ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi
# The report test renders the HTML report in a real browser.
if [[ "${CROPLINE_WITH_BROWSER:-1}" == 1 ]]; then
  packages+=(chromium)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Vega, Vega-Lite and vega-embed at the versions of the committed lock file, installed again
# only when the lock file changed.
web="$(cd "$(dirname "$0")/.." && pwd)/reports/web"
stamp="$web/node_modules/.cropline-lock"
if ! cmp -s "$web/package-lock.json" "$stamp" 2>/dev/null; then
  echo "setup: installing the report's charting libraries (npm ci)"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$web/package-lock.json" "$stamp"
fi
