#!/usr/bin/env bash
# The main job: install what is missing, build, and run the HokieSat scenario of the thesis
# (sec. 6.1, 6.3.2) end to end: LQR design, Floquet check, linear and nonlinear simulations,
# and the HTML report, whose location it prints (out/hokiesat/report.html).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/bootstrap.sh"
build="$root/build/release"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAGADCS_BUILD_TESTS=OFF \
      -DMAGADCS_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target magadcs_cli
mkdir -p "$root/out"
echo "magadcs run -o out/hokiesat   (the built-in HokieSat scenario)" >&2
"$build/magadcs" run -o "$root/out/hokiesat"
