#!/bin/sh
# The main job's report, end to end: `magadcs run` (the built-in HokieSat scenario) writes a
# report that headless Chromium renders with every image loaded and every table filled
# (tools/report/check_report.py). Then the bad-input cases of `run` and `reproduce`: a missing
# scenario, a malformed one, an output path under a file or in a folder that is not writable: each
# exits non-zero with a message naming it, and leaves no report and no temporary folder behind.
#   run_main_job_test.sh MAGADCS SOURCE_DIR [ok|bad|hardware|determination]
set -u
magadcs=$1
src=$2
what=${3:-ok}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ "$what" = ok ]; then
  "$magadcs" run -o "$tmp/hokiesat" >"$tmp/out.txt" 2>"$tmp/err.txt" || { cat "$tmp/err.txt"; fail "magadcs run exited $?"; }
  grep -q "report: $tmp/hokiesat/report.html" "$tmp/out.txt" || fail "magadcs run did not print the report's location"
  [ -f "$tmp/hokiesat/report.html" ] && [ -f "$tmp/hokiesat/cases.json" ] || fail "no report.html / cases.json"
  grep -q '"verdict"' "$tmp/hokiesat/cases.json" || fail "cases.json has no verdicts"
  if ! command -v chromium >/dev/null 2>&1; then echo "SKIP: chromium absent (Debian package chromium)"; exit 77; fi
  "$py" "$src/tools/report/check_report.py" "$tmp/hokiesat/report.html" || fail "report check failed"
  exit 0
fi

# the flight hardware loop, end to end: a 3U CubeSat's tip-off through B-dot, the mode manager
# capture and P-D pointing (examples/cubesat_3u_detumble.yaml); the report carries the operator's plots, which
# check_report.py checks against the run's own history and summary
if [ "$what" = hardware ]; then
  "$magadcs" run "$src/examples/cubesat_3u_detumble.yaml" -o "$tmp/hw" >"$tmp/out.txt" 2>"$tmp/err.txt" ||
    { cat "$tmp/err.txt"; fail "magadcs run exited $?"; }
  page="$tmp/hw/report.html"
  for alt in "pointing error" "body rates" "mode timeline" "duty cycles and coil power" "measured and true field"; do
    grep -q "alt=\"$alt cubesat-3u-detumble\"" "$page" || fail "the report lacks the plot '$alt'"
  done
  grep -q '"detumble_time_s": [0-9]' "$tmp/hw/cases.json" || fail "cases.json has no detumble time"
  if ! command -v chromium >/dev/null 2>&1; then echo "SKIP: chromium absent (Debian package chromium)"; exit 77; fi
  "$py" "$src/tools/report/check_report.py" "$page" || fail "report check failed"
  exit 0
fi

# attitude determination in the loop: HokieSat's LQR on its filter's estimate
# (examples/hokiesat_determination.yaml); the report carries the estimate's plot
if [ "$what" = determination ]; then
  "$magadcs" run "$src/examples/hokiesat_determination.yaml" -o "$tmp/det" >"$tmp/out.txt" 2>"$tmp/err.txt" ||
    { cat "$tmp/err.txt"; fail "magadcs run exited $?"; }
  page="$tmp/det/report.html"
  for alt in "pointing error" "measured and true field" "attitude estimate"; do
    grep -q "alt=\"$alt hokiesat-determination\"" "$page" || fail "the report lacks the plot '$alt'"
  done
  head -1 "$tmp/det/cases/hokiesat-determination/nonlinear.csv" | grep -q "att_3sig1_deg" ||
    fail "the nonlinear run's history has no estimate columns"
  if ! command -v chromium >/dev/null 2>&1; then echo "SKIP: chromium absent (Debian package chromium)"; exit 77; fi
  "$py" "$src/tools/report/check_report.py" "$page" || fail "report check failed"
  exit 0
fi

# bad input: each must fail with the name in the message and leave nothing behind
expect_fail() {  # name pattern command...
  name=$1; pat=$2; shift 2
  if "$@" >"$tmp/o.txt" 2>"$tmp/e.txt"; then fail "$name: exited 0"; fi
  grep -q -- "$pat" "$tmp/e.txt" || { cat "$tmp/e.txt" >&2; fail "$name: message lacks '$pat'"; }
}
mkdir -p "$tmp/w"
expect_fail missing "nosuch.yaml" "$magadcs" run "$tmp/nosuch.yaml" -o "$tmp/w/r1"
printf 'name: x\nepoch: [1\n' >"$tmp/bad.yaml"
expect_fail malformed "bad.yaml:" "$magadcs" run "$tmp/bad.yaml" -o "$tmp/w/r2"
printf 'name: x\nepoch: 1999-07-27T02:51:34.6\norbit: {elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}}\nspacecraft: {inertia_kgm2: [1, 1.4, 0.6]}\nattitude: {q_bo: [0, 0, 0, 1]}\ncontroller: {type: lqr, Q: [1, 1, 1]}\nduration_s: 100\n' >"$tmp/badq.yaml"
expect_fail bad_Q "controller.Q" "$magadcs" run "$tmp/badq.yaml" -o "$tmp/w/r3"
: >"$tmp/afile"
expect_fail parent_is_file "is not a folder" "$magadcs" run -o "$tmp/afile/deeper/r4"
mkdir -p "$tmp/ro"; chmod a-w "$tmp/ro"
if [ "$(id -u)" != 0 ]; then
  expect_fail unwritable "not writable" "$magadcs" run -o "$tmp/ro/r5"
elif command -v setpriv >/dev/null 2>&1; then
  # root writes anywhere: run this case as nobody (the folders on the way must be searchable)
  chmod 755 "$tmp"
  expect_fail unwritable "not writable" setpriv --reuid=nobody --regid=nogroup --clear-groups \
    "$magadcs" run -o "$tmp/ro/r5"
else
  echo "note: the unwritable-folder case needs a non-root user or setpriv; not run"
fi
expect_fail unknown_case "unknown thesis case" "$magadcs" reproduce --case 9.9 -o "$tmp/w/r6"
expect_fail reproduce_parent_is_file "is not a folder" "$magadcs" reproduce --case 6.2-none-6deg --orbits 0.2 -o "$tmp/afile/r7"
: >"$tmp/w/r8"; expect_fail output_is_file "is not a folder" "$magadcs" run -o "$tmp/w/r8"; rm "$tmp/w/r8"
# a scenario name and an output path with quotes, spaces and a command substitution reach the
# report script unchanged (no shell in between): the report is written, nothing is executed
mkdir -p "$tmp/q"
cat >"$tmp/q/quoted.yaml" <<'YAML'
name: "it's $(touch PWNED) `touch PWNED2`"
epoch: 1999-07-27T02:51:34.6
orbit: {elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}}
spacecraft: {inertia_kgm2: [1, 1.4, 0.6]}
attitude: {q_bo: [0, 0, 0, 1]}
controller: {type: none}
duration_s: 600
YAML
(cd "$tmp/q" && "$magadcs" run quoted.yaml -o "$tmp/q/it's a \$(dir)" >"$tmp/o.txt" 2>"$tmp/e.txt") \
  || { cat "$tmp/e.txt" >&2; fail "quoted: magadcs run exited non-zero"; }
[ -f "$tmp/q/it's a \$(dir)/report.html" ] || fail "quoted: no report in the quoted folder"
grep -q "it&#x27;s \$(touch PWNED)" "$tmp/q/it's a \$(dir)/report.html" || fail "quoted: the title did not reach the report"
[ ! -e "$tmp/q/PWNED" ] && [ ! -e "$tmp/q/PWNED2" ] || fail "quoted: the scenario name was executed"
left=$(find "$tmp/w" "$tmp/ro" -mindepth 1)
[ -z "$left" ] || fail "left behind: $left"
exit 0
