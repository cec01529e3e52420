#!/usr/bin/env bash
# Runs bench_control (the Floquet monodromy and the whole Nelder-Mead Q optimisation beside
# bench/peers/floquet_scipy.py, docs/PERFORMANCE.md) and prints the times and the ratios to the
# peer, all from the same run.
#
# Usage: bench/run_control_bench.sh [BUILD_DIR] [benchmark options...]
#        (default BUILD_DIR: build/release, then build; the peer needs /usr/bin/python3 with
#        Debian's python3-numpy and python3-scipy)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/bench_common.sh"
run_bench_program bench_control "$@"
/usr/bin/python3 - "$json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
t, b = {}, {}
skipped = 0
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
for x in doc["benchmarks"]:
    n = x["name"].split("/")[0]
    if x.get("error_occurred"):
        print("skipped:", n, x.get("error_message", "")); skipped += 1; continue
    t[n] = x["real_time"] * scale[x["time_unit"]]
    b[n] = x
print("\n%-36s %14s" % ("case", "wall [s]"))
for k, v in t.items():
    extra = ""
    if "evaluations" in b[k]:
        extra = "  %d evaluations, %.3g s each, J %.6g -> %.6g" % (
            b[k]["evaluations"], v / b[k]["evaluations"], b[k]["cost0"], b[k]["cost"])
    print("%-36s %14.6g%s" % (k, v, extra))
def ratio(a, c, what):
    if a in t and c in t:
        print("%-58s %10.1fx" % (what, t[c] / t[a]))
print()
ratio("BM_magadcs_monodromy_sampled", "BM_scipy_monodromy", "monodromy: scipy (batched RK4) / magadcs")
ratio("BM_magadcs_monodromy_sampled", "BM_scipy_monodromy_rk4loop", "monodromy: scipy (RK4 step loop) / magadcs")
ratio("BM_magadcs_nelder_mead", "BM_scipy_nelder_mead", "whole Nelder-Mead: scipy / magadcs")
m, s = "BM_magadcs_nelder_mead", "BM_scipy_nelder_mead"
if m in t and s in t:
    pm = t[m] / b[m]["evaluations"]; ps = t[s] / b[s]["evaluations"]
    print("%-58s %10.1fx" % ("per evaluation: scipy / magadcs", ps / pm))
sys.exit(1 if skipped else 0)
PY
