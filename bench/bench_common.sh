# Sourced by the bench/run_*_bench.sh wrappers: finds the build folder of a benchmark program
# and runs it with its JSON output in a file.
#   run_bench_program NAME [BUILD_DIR] [benchmark options...]
# BUILD_DIR defaults to build/release, then build. Sets $json to the output file (kept where
# BENCH_JSON names it, removed at exit otherwise).
run_bench_program() {
  local name=$1 root build
  shift
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  build=${1:-}
  [[ $# -gt 0 ]] && shift
  if [[ -z $build ]]; then
    for d in "$root/build/release" "$root/build"; do
      [[ -x $d/bench/$name ]] && { build=$d; break; }
    done
  fi
  [[ -n $build && -x $build/bench/$name ]] || { echo "$(basename "$0"): build $name first" >&2; exit 2; }
  json=${BENCH_JSON:-$(mktemp "${TMPDIR:-/tmp}/$name.XXXXXX.json")}
  [[ -n ${BENCH_JSON:-} ]] || trap 'rm -f "$json"' EXIT
  "$build/bench/$name" --benchmark_out="$json" --benchmark_out_format=json "$@"
}
