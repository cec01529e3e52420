#!/usr/bin/env bash
# The main job: install what is missing, build, and run. Until the orbit, simulator and
# control-design layers land, it evaluates the geomagnetic field along a sample of points under
# the HokieSat orbit at the thesis's epoch (examples/hokiesat_field_sample.csv).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/bootstrap.sh"
build="$root/build/release"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAGADCS_BUILD_TESTS=OFF \
      -DMAGADCS_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target magadcs_cli
echo "magadcs field --input examples/hokiesat_field_sample.csv   (model chosen by date: thesis-b1)" >&2
"$build/magadcs" field --input "$root/examples/hokiesat_field_sample.csv"
