#!/usr/bin/env bash
# Runs bench_field (magadcs vs GeographicLib, docs/PERFORMANCE.md) and prints the time per point
# of each case and the ratio magadcs / GeographicLib, both taken from the same run.
#
# Usage: bench/run_field_bench.sh [BUILD_DIR] [extra Google Benchmark arguments...]
#   BUILD_DIR defaults to the first of build-bench/, build/release/ (tools/test.sh) and build/
#   under the repository root that holds bench/bench_field.
#   BENCH_JSON=FILE keeps the raw Google Benchmark JSON in FILE.
# Defaults: 5 repetitions of at least 0.2 s each, randomly interleaved, medians reported
# (about 40 s on a 2-core machine). Later arguments override them.
# Exit status: 0 when every benchmark ran (whether or not the speed goals are met), 1 when some
# were skipped (missing reference data, or the two libraries disagreed), 2 on usage errors.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=""
if [[ $# -gt 0 && -d $1 ]]; then
  build=$1
  shift
else
  for d in "$root/build-bench" "$root/build/release" "$root/build"; do
    if [[ -x $d/bench/bench_field ]]; then
      build=$d
      break
    fi
  done
fi
exe=${build:+$build/bench/bench_field}
if [[ -z $exe || ! -x $exe ]]; then
  echo "run_field_bench.sh: bench_field not found; build it first:" >&2
  echo "  cmake -S $root -B $root/build-bench -G Ninja -DMAGADCS_BUILD_TESTS=OFF && cmake --build $root/build-bench" >&2
  exit 2
fi

json=${BENCH_JSON:-}
if [[ -z $json ]]; then
  json=$(mktemp "${TMPDIR:-/tmp}/bench_field.XXXXXX.json")
  trap 'rm -f "$json"' EXIT
fi

"$exe" --benchmark_min_time=0.2 --benchmark_repetitions=5 \
  --benchmark_enable_random_interleaving=true --benchmark_display_aggregates_only=true \
  --benchmark_out="$json" --benchmark_out_format=json "$@"

/usr/bin/python3 - "$json" <<'PY'
import json
import sys

with open(sys.argv[1]) as f:
    doc = json.load(f)

# Time per point [ns] of each benchmark: the median over repetitions where there are several,
# else the single run. items_per_second counts points (SetItemsProcessed).
medians = {}
singles = {}
errors = {}
for b in doc["benchmarks"]:
    name = b.get("run_name", b["name"])
    if b.get("error_occurred"):
        errors[name] = b.get("error_message", "error")
    elif b.get("run_type") == "aggregate":
        if b.get("aggregate_name") == "median":
            medians[name] = 1e9 / b["items_per_second"]
    else:
        singles.setdefault(name, []).append(1e9 / b["items_per_second"])
runs = dict(medians)
for name, vals in singles.items():
    if name not in runs:
        vals.sort()
        runs[name] = vals[len(vals) // 2]

ctx = doc.get("context", {})
print()
print("Host %s: %s CPUs at %s MHz; compiler %s; GeographicLib %s; t = %s" % (
    ctx.get("host_name", "?"), ctx.get("num_cpus", "?"), ctx.get("mhz_per_cpu", "?"),
    ctx.get("compiler", "?"), ctx.get("geographiclib", "?"), ctx.get("year", "?")))
for model in ("IGRF-14", "WMM-2025"):
    if model in ctx:
        print("  %s: %s" % (model, ctx[model]))
print()

# (case label, magadcs benchmark, GeographicLib benchmark, goal speed-up or None)
cases = [
    ("single point, geodetic -> NED", "single_geodetic/magadcs", "single_geodetic/GeographicLib", 3.0),
    ("single point, ECEF", "single_ecef/magadcs", "single_ecef/GeographicLib", 3.0),
    ("single point, ECEF + rate", "single_ecef_rate/magadcs", "single_ecef/GeographicLib", None),
    ("batch 1e5, ecef_batch", "batch_1e5/magadcs", "batch_1e5/GeographicLib", 8.0),
    ("batch 1e5, loop of ecef()", "batch_1e5/magadcs_ecef_loop", "batch_1e5/GeographicLib", None),
]
hdr = "%-9s %-30s %12s %12s %10s %9s  %s" % (
    "model", "case", "magadcs", "GeographicLib", "mag/GL", "speed-up", "goal")
print(hdr)
print("%-9s %-30s %12s %12s" % ("", "", "[ns/point]", "[ns/point]"))
print("-" * len(hdr))
all_met = True
missing = False
for model in ("IGRF-14", "WMM-2025"):
    for label, mag, geo, goal in cases:
        a, b = model + "/" + mag, model + "/" + geo
        if a not in runs or b not in runs:
            why = errors.get(a) or errors.get(b) or "not run"
            print("%-9s %-30s %s" % (model, label, "skipped: " + why))
            missing = missing or a in errors or b in errors
            continue
        ta, tb = runs[a], runs[b]
        if goal is None:
            verdict = "(for information)"
        else:
            met = tb / ta >= goal
            all_met = all_met and met
            verdict = ">= %gx: %s" % (goal, "met" if met else "NOT met")
        print("%-9s %-30s %12.1f %12.1f %10.3f %8.2fx  %s" % (model, label, ta, tb, ta / tb, tb / ta, verdict))
print()
print("Ratios are magadcs time / GeographicLib time (medians of the same run); speed-up = 1 / ratio.")
print("GeographicLib's FieldGeocentric and operator() always compute the secular rate as well.")
if not all_met:
    print("Speed goals: NOT all met")
elif missing:
    print("Speed goals: met where evaluated; some benchmarks were skipped")
else:
    print("Speed goals: all met")
sys.exit(1 if missing or errors else 0)
PY
