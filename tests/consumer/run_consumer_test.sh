#!/usr/bin/env bash
# install.consumer: magadcs as an installed package (issue 15, acceptance 3).
#   run_consumer_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER
# 1. `cmake --install BUILD_DIR` into a fresh prefix outside both trees;
# 2. the installed CMake package files and programs name neither tree;
# 3. tests/consumer (find_package(magadcs), magadcs::magadcs) configures and builds against
#    the prefix alone;
# 4. with the source tree and the build tree hidden (an empty tmpfs mounted over each, in a
#    private mount namespace: the trees "moved away"), the consumer runs, its field value
#    equals the installed `magadcs field`'s, and the installed `magadcs run` writes the
#    HokieSat report (the report script and the field models are compiled in), and the
#    installed Python module imports and agrees with the installed `magadcs field`.
# Exit 77 (ctest: skipped, with the reason) where a mount namespace cannot be made.
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cxx=$3
work=$(mktemp -d /tmp/magadcs-consumer.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/magadcs include/magadcs/version.hpp include/magadcs/sim/simulator.hpp \
         share/magadcs/examples/thesis/6_3_gg_lqr.yaml; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done
libdir=$(find "$prefix" -name libmagadcs.a -printf '%h\n' | head -1)
[ -n "$libdir" ] || fail "the install has no libmagadcs.a"
config=$(find "$prefix" -name magadcsConfig.cmake | head -1)
[ -n "$config" ] || fail "the install has no magadcsConfig.cmake"
[ -e "$(dirname "$config")/magadcsConfigVersion.cmake" ] || fail "no magadcsConfigVersion.cmake"
# the package files and the programs must not point into the trees (the archive's LTO
# objects carry source file names for diagnostics; they are not read at run time)
for t in "$src" "$build"; do
  hits=$(grep -rlF -- "$t" "$(dirname "$config")" "$prefix/bin" || true)
  [ -z "$hits" ] || fail "installed files name $t: $hits"
done
echo "install: $(find "$prefix" -type f | wc -l) files under $prefix"

cmake -S "$src/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; fail "the consumer does not configure against the prefix"; }
cmake --build "$work/build" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "the consumer does not build"; }
echo "consumer: built against $prefix"

hidden() {
  # run "$@" with both trees hidden; the trees are mounted over, not touched
  unshare -m --propagation private /bin/sh -c '
    src=$1; build=$2; shift 2
    mount -t tmpfs -o ro,size=1m none "$src" || exit 90
    case "$build" in "$src"/*) ;; *) mount -t tmpfs -o ro,size=1m none "$build" || exit 90 ;; esac
    [ -z "$(ls -A "$src")" ] || exit 91
    cd /
    exec "$@"' sh "$src" "$build" "$@"
}
if ! unshare -m --propagation private /bin/true 2>/dev/null; then
  "$work/build/consumer" 45 -100 400 2026.5 >/dev/null || fail "the consumer fails"
  echo "SKIP: no mount namespace here (unshare -m): the trees could not be hidden" >&2
  exit 77
fi

hidden "$work/build/consumer" 45 -100 400 2026.5 >"$work/consumer.out" || fail "the consumer fails with the trees hidden"
read -r X Y Z <"$work/consumer.out"
tail -n +2 "$work/consumer.out" | /usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); assert s["duration_s"] == 600.0, s' ||
  fail "the consumer's summary is not the 600 s run: $(tail -n +2 "$work/consumer.out")"
hidden "$prefix/bin/magadcs" field --model wmm-2025 --lat 45 --lon -100 --alt-km 400 --year 2026.5 --format json \
  >"$work/field.json" || fail "the installed magadcs field fails with the trees hidden"
/usr/bin/python3 - "$work/field.json" "$X" "$Y" "$Z" <<'PY' || fail "consumer and magadcs field disagree"
import json, sys
doc = json.load(open(sys.argv[1]))
row = doc[0] if isinstance(doc, list) else doc
got = [float(v) for v in sys.argv[2:5]]
want = [row["X_nT"], row["Y_nT"], row["Z_nT"]]
# the same library call, both printed round-trip: equal to the last digit
assert got == want, (got, want)
print("field: consumer", got, "== magadcs field", want)
PY
# the installed Python module, where it was built: imported from the prefix alone
core=$(find "$prefix" -name '_core*.so' -path '*/magadcs/*' | head -1)
if [ -n "$core" ]; then
  pydir=$(dirname "$(dirname "$core")")
  hidden "$prefix/bin/magadcs" field --model igrf-14 --lat -33.9 --lon 18.4 --alt-km 550 --year 2015.25 --format json \
    >"$work/field2015.json" || fail "the installed magadcs field --model igrf-14 fails with the trees hidden"
  hidden /usr/bin/env PYTHONPATH="$pydir" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c '
import json, sys
import magadcs
assert magadcs.__file__.startswith(sys.argv[1]), magadcs.__file__
e = magadcs.field.Model("igrf-14").ned(-33.9, 18.4, 550e3, 2015.25)
want = json.load(open(sys.argv[2]))
got = [e.X_T * 1e9, e.Y_T * 1e9, e.Z_T * 1e9]
# the same library call; nT from T by the same product as the command line: to the last digit
assert got == [want["X_nT"], want["Y_nT"], want["Z_nT"]], (got, want)
print("python: the installed module, igrf-14 at 2015.25:", got)' "$pydir" "$work/field2015.json" ||
    fail "the installed Python module fails, or disagrees with magadcs field, with the trees hidden"
else
  echo "note: no Python module in the install (MAGADCS_PYTHON off)"
fi
hidden "$prefix/bin/magadcs" run -o "$work/out/hokiesat" >"$work/run.log" 2>&1 ||
  { cat "$work/run.log"; fail "the installed magadcs run fails with the trees hidden"; }
for f in report.html cases.json; do [ -s "$work/out/hokiesat/$f" ] || fail "magadcs run wrote no $f"; done
[ ! -e "$work/out/hokiesat/make_report.py" ] || fail "magadcs run left its report script in the output"
grep -q "<img" "$work/out/hokiesat/report.html" || fail "the report has no plots"
echo "run: the installed magadcs run wrote $(du -k "$work/out/hokiesat/report.html" | cut -f1) kB of report with both trees hidden"
echo "PASS"
