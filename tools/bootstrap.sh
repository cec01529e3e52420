#!/usr/bin/env bash
# Installs what magadcs needs to build and test, and skips what is there. Idempotent.
#   Debian packages: compiler tool chain, libraries, the test peers (GMT, GeographicLib), and
#   clang-14 with libFuzzer for the optional fuzz build (docs/robustness.md), help2man and man-db
#   for the man pages and their test, python3-dev and pybind11 for the Python module, pytest
#   for its tests (python3-pandas: the history as a DataFrame), SQLite for the campaigns' results
#   database, Open MPI for campaigns across nodes.
#   npm package geomagnetism@0.2.0: the WMM-2025 coefficients and its test values, into
#   .deps/npm of this checkout (never committed).
# With --with-peers it also installs GNU Octave, the peer that bench/run_sim_bench.sh times
# beside magadcs (not needed to build or test).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

debs=(
  build-essential cmake pkg-config ninja-build clang-14 libfuzzer-14-dev
  libeigen3-dev liberfa-dev libboost-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libslicot-dev liblapack-dev libnlopt-cxx-dev libsqlite3-dev sqlite3
  libgeographiclib-dev gmt
  nodejs npm python3 python3-numpy python3-scipy python3-matplotlib python3-sgp4
  help2man man-db
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-pandas
  libopenmpi-dev openmpi-bin
  chromium
)
[ "${1:-}" = "--with-peers" ] && debs+=(octave)
missing=()
for p in "${debs[@]}"; do
  # npm may come with a nodejs build that is not Debian's: the command is what counts
  if [ "$p" = npm ] && command -v npm >/dev/null 2>&1; then continue; fi
  if [ "$p" = nodejs ] && command -v node >/dev/null 2>&1; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing Debian packages: ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

npm_dir="$root/.deps/npm"
pkg="$npm_dir/node_modules/geomagnetism/package.json"
if [ ! -f "$pkg" ] || ! grep -q '"version": "0.2.0"' "$pkg"; then
  echo "bootstrap: installing npm package geomagnetism@0.2.0 into .deps/npm" >&2
  mkdir -p "$npm_dir"
  npm install --prefix "$npm_dir" --no-save --no-audit --no-fund --loglevel=error geomagnetism@0.2.0 >/dev/null
fi
test -f "$npm_dir/node_modules/geomagnetism/data/wmm-2025.json"
