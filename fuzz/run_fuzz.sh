#!/usr/bin/env bash
# fuzz/run_fuzz.sh FUZZ_BUILD_DIR HARNESS SECONDS [SEED_DIR...]
# Runs one libFuzzer harness (built with -DMAGADCS_FUZZ=ON, docs/robustness.md) for SECONDS on
# one core: a single worker in fork mode that goes on after a crash, a timeout (10 s per input)
# or running out of memory, each saved under FUZZ_BUILD_DIR/fuzz/artifacts/HARNESS/. The working
# corpus is FUZZ_BUILD_DIR/fuzz/work/HARNESS, started from fuzz/corpus/HARNESS,
# fuzz/regressions/HARNESS and the SEED_DIRs; at the end it is merged (-merge=1 -use_counters=0:
# only the inputs that reach edges the corpus does not) into fuzz/corpus/HARNESS, the corpus the
# test suite replays. The log is FUZZ_BUILD_DIR/fuzz/HARNESS.log.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$1" && pwd)
h=$2
secs=$3
shift 3
bin="$build/fuzz/fuzz_$h"
work="$build/fuzz/work/$h"
art="$build/fuzz/artifacts/$h"
corpus="$root/fuzz/corpus/$h"
mkdir -p "$work" "$art" "$corpus"
for s in "$corpus" "$root/fuzz/regressions/$h" "$@"; do
  [ -d "$s" ] && cp -n "$s"/* "$work"/ 2>/dev/null || true
done
dict=()
[ -f "$root/fuzz/dict/$h.dict" ] && dict=(-dict="$root/fuzz/dict/$h.dict")
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
nice -n 15 "$bin" "${dict[@]}" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -timeout=10 -rss_limit_mb=2048 -max_len=16384 -max_total_time="$secs" -print_final_stats=1 \
  -artifact_prefix="$art/" "$work" 2>&1 | tee "$build/fuzz/$h.log" | grep -E "^#[0-9]+.*(DONE|pulse)|INFO: fuzzed|crash-|timeout-|oom-|leak-" || true
# the corpus kept in the repository: the inputs of the working corpus that add coverage
nice -n 15 "$bin" -merge=1 -use_counters=0 -max_len=16384 -timeout=10 "$corpus" "$work" >"$build/fuzz/$h.merge.log" 2>&1
echo "run_fuzz: $h: $(ls "$corpus" | wc -l) inputs in fuzz/corpus/$h ($(du -sk "$corpus" | cut -f1) kB);" \
  "artifacts: $(ls "$art" | wc -l)"
