#!/usr/bin/env bash
# The whole test suite: install what is missing, then build and run the GoogleTest suite and
# the command-line tests through ctest, in a Release build and again under AddressSanitizer +
# UndefinedBehaviorSanitizer. Tests that need ../shared skip with a message where it is absent.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
t0=$SECONDS
phase() { echo "== $1 took $((SECONDS - t0)) s (total so far)"; }
"$root/tools/bootstrap.sh"
phase "bootstrap"
jobs=$(nproc)

echo "== Release build: tests and benchmarks (benchmarks are built, not run: bench/run_field_bench.sh)"
# -DMAGADCS_WERROR=ON: a warning fails the build (the build is kept free of them)
cmake -S "$root" -B "$root/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAGADCS_BUILD_TESTS=ON \
      -DMAGADCS_BUILD_BENCH=ON -DMAGADCS_WERROR=ON >/dev/null
cmake --build "$root/build/release" -j "$jobs"
phase "Release build"
ctest --test-dir "$root/build/release" --output-on-failure --no-tests=error -j "$jobs"
phase "Release tests"

echo "== ASan + UBSan build"
# -O1 -g1: the sanitizers' checks at a third less compile time than -O2 -g (line tables are
# what their stack traces need). No Python module here: an extension under ASan needs the
# sanitizer runtime preloaded into the interpreter; the Release phase runs its pytest suite.
cmake -S "$root" -B "$root/build/asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAGADCS_SANITIZE=ON -DMAGADCS_BUILD_TESTS=ON -DMAGADCS_PYTHON=OFF \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DMAGADCS_BUILD_BENCH=OFF >/dev/null
cmake --build "$root/build/asan" -j "$jobs"
phase "ASan + UBSan build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build/asan" --output-on-failure --no-tests=error -j "$jobs" -LE long
phase "ASan + UBSan tests"
