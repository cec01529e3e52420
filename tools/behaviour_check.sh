#!/usr/bin/env bash
# Checks that a change of structure changes no result: builds the command line of commits BASE
# and NEW (default HEAD), each in a worktree of its own (the working tree stays free to edit),
# with the same deterministic flags, takes a snapshot of each (tools/behaviour_snapshot.sh:
# every example's summary and history, every design, the thesis's reproduction, a 200-run
# campaign) and compares them value for value (tools/behaviour_compare.py).
#   tools/behaviour_check.sh BASE [NEW]
# The flags: -ffp-contract=off and no link-time optimisation. The Release build contracts
# a * b + c into fused multiply-adds wherever its optimiser inlines, and with LTO the inlining
# of one function depends on the code around it: a change that moves code but no arithmetic
# then moves results in their last bit (seen here: 1e-16 relative, which the campaign's
# chaotic tumbling runs amplify). With contraction off both builds do the same IEEE operations
# in the same order, so any difference is one of logic.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
base=${1:?usage: $0 BASE_COMMIT [NEW_COMMIT]}
new=${2:-HEAD}
work=${MAGADCS_BEHAVIOUR_DIR:-$root/build/behaviour}
mkdir -p "$work"
flags=(-G Ninja -DCMAKE_BUILD_TYPE=Release -DMAGADCS_LTO=OFF -DCMAKE_CXX_FLAGS=-ffp-contract=off
       -DMAGADCS_BUILD_TESTS=OFF -DMAGADCS_BUILD_BENCH=OFF -DMAGADCS_PYTHON=OFF)
build() {  # SOURCE BUILD
  # a build folder configured for another source folder is made again
  if [ -f "$2/CMakeCache.txt" ] && ! grep -qx "CMAKE_HOME_DIRECTORY:INTERNAL=$1" "$2/CMakeCache.txt"; then rm -rf "$2"; fi
  cmake -S "$1" -B "$2" "${flags[@]}" >/dev/null
  cmake --build "$2" --target magadcs_cli >/dev/null
}
t0=$SECONDS
for side in base new; do
  commit=$base
  [ $side = new ] && commit=$new
  rm -rf "$work/$side-src"
  git -C "$root" worktree prune
  git -C "$root" worktree add --detach "$work/$side-src" "$commit" >/dev/null
  # the build finds the npm package where the working tree has it
  ln -sfn "$root/.deps" "$work/$side-src/.deps"
  build "$work/$side-src" "$work/$side-build"
done
echo "behaviour_check: built $base and $new in $((SECONDS - t0)) s" >&2
"$root/tools/behaviour_snapshot.sh" "$work/base-build" "$work/base-snap"
"$root/tools/behaviour_snapshot.sh" "$work/new-build" "$work/new-snap"
git -C "$root" worktree remove --force "$work/base-src"
git -C "$root" worktree remove --force "$work/new-src"
"$root/tools/behaviour_compare.py" "$work/base-snap" "$work/new-snap"
