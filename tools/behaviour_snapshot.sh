#!/usr/bin/env bash
# A snapshot of what magadcs computes, for checking that a change of structure changes no
# result (docs/architecture.md, "Checking a redesign"):
#   tools/behaviour_snapshot.sh BUILD_DIR OUT_DIR
# writes, with BUILD_DIR/magadcs,
#   OUT_DIR/examples/NAME/{summary.json,history.csv}  every scenario of examples/ and
#                                                      examples/thesis/ (magadcs simulate)
#   OUT_DIR/design/NAME.json                           magadcs design --json of each of them (and its text)
#   OUT_DIR/reproduce/                                 magadcs reproduce (the thesis, 52 runs)
#   OUT_DIR/campaign.json                              a 200-run campaign of
#                                                      examples/cubesat_campaign.yaml, exported
# Then tools/behaviour_compare.py OLD_DIR NEW_DIR compares two snapshots value for value.
# Take the first snapshot with a build of the commit before the change (git worktree), the
# second with the change. About 6 minutes on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR OUT_DIR" >&2
  exit 2
fi
bin=$(cd "$1" && pwd)/magadcs
out=$2
[ -x "$bin" ] || { echo "$0: no magadcs in $1" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out/examples" "$out/design"
t0=$SECONDS

for f in "$root"/examples/*.yaml "$root"/examples/thesis/*.yaml; do
  name=$(basename "$f" .yaml)
  [ "$(dirname "$f")" = "$root/examples/thesis" ] && name="thesis_$name"
  # a campaign's scenario is flown as its nominal; its dispersions section is read by campaign
  "$bin" simulate "$f" -o "$out/examples/$name" >"$out/examples/$name.log" 2>&1 ||
    echo "simulate failed (kept as its log): $name" >>"$out/failures.txt"
  "$bin" design "$f" --json "$out/design/$name.json" >"$out/design/$name.txt" 2>&1 ||
    echo "design failed (kept as its message): $name" >>"$out/failures.txt"
done
echo "snapshot: examples in $((SECONDS - t0)) s" >&2

"$bin" reproduce -o "$out/reproduce" >"$out/reproduce.log" 2>&1 ||
  echo "reproduce failed" >>"$out/failures.txt"
echo "snapshot: reproduce done at $((SECONDS - t0)) s" >&2

"$bin" campaign "$root/examples/cubesat_campaign.yaml" -n 200 -o "$out/campaign" >"$out/campaign.log" 2>&1 ||
  echo "campaign failed" >>"$out/failures.txt"
"$bin" campaign export "$out/campaign" -o "$out/campaign.json" >>"$out/campaign.log" 2>&1 ||
  echo "campaign export failed" >>"$out/failures.txt"
rm -rf "$out/campaign"  # the database holds timings; its export is what is compared
echo "snapshot: campaign done at $((SECONDS - t0)) s: $out" >&2
