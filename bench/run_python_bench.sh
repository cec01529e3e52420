#!/usr/bin/env bash
# Runs bench_python (the Python module's batch field call and simulate beside their C++ peers,
# docs/PERFORMANCE.md, "The Python module") and prints the times and the ratios, all from the
# same run.
#
# Usage: bench/run_python_bench.sh [BUILD_DIR] [benchmark options...]
#        (default BUILD_DIR: build/release, then build; needs the module built there,
#        -DMAGADCS_PYTHON=ON, and /usr/bin/python3 with python3-numpy)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"
run_bench_program bench_python "$@"
/usr/bin/python3 - "$json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
t, bad = {}, 0
for x in doc["benchmarks"]:
    if x.get("error_occurred"):
        bad += 1
        print(f"SKIPPED {x['name']}: {x.get('error_message')}")
        continue
    n = x.get("run_name", x["name"]).split("/")[0]
    if x.get("run_type") == "aggregate":
        if x.get("aggregate_name") == "median":  # with --benchmark_repetitions: the medians
            t[n] = x["real_time"] * scale[x["time_unit"]]
        continue
    t.setdefault(n, x["real_time"] * scale[x["time_unit"]])
def ratio(a, b, goal):
    if a in t and b in t:
        r = t[a] / t[b]
        print(f"{a:28s} {t[a]*1e3:10.3f} ms / {b:24s} {t[b]*1e3:10.3f} ms = {r:6.3f}  (goal <= {goal})"
              f"  {'met' if r <= goal else 'NOT met'}")
ratio("BM_python_ecef_batch_1e5", "BM_cpp_ecef_batch_1e5", 1.10)
ratio("BM_python_simulate", "BM_cli_simulate", 1.05)
ratio("BM_python_simulate", "BM_cpp_simulate", 1.05)
sys.exit(1 if bad else 0)
PY
