#!/usr/bin/env bash
# Criterion benches of the math crate at two revisions, run alternately in one session (the
# machine is shared and noisy: A B A B, so that drift shows as a difference between rounds).
#   scripts/bench_compare.sh BEFORE AFTER [ROUNDS]
# Builds each revision's `evaluate` and `build` benches in its own worktree and target folder
# under target/bench-compare/, then runs the default and paper benches (evaluation of 10⁶ sorted
# queries on one thread, build of 10⁴ keys on one thread) and prints criterion's estimates.
set -euo pipefail
cd "$(dirname "$0")/.."
before="$1"; after="$2"; rounds="${3:-2}"
root="$PWD/target/bench-compare"
mkdir -p "$root"
declare -A bin
for rev in "$before" "$after"; do
  wt="$root/wt-$rev"
  [ -d "$wt" ] || git worktree add -q --detach "$wt" "$rev"
  out=$(cd "$wt" && CARGO_TARGET_DIR="$root/target-$rev" cargo bench -p kinspline --bench evaluate --bench build --no-run 2>&1)
  bin[$rev-evaluate]=$(echo "$out" | sed -n 's/.*Executable benches\/evaluate.rs (\(.*\))/\1/p')
  bin[$rev-build]=$(echo "$out" | sed -n 's/.*Executable benches\/build.rs (\(.*\))/\1/p')
done
EVAL='(default \(c2\+cubic\)|paper) sorted 1 thread/'
BUILD='(paper|default \(with the automatic choice\)), 1 thread\(s\)/10000'
for r in $(seq "$rounds"); do
  for rev in "$before" "$after"; do
    echo "## round $r, $rev"
    (cd crates/kinspline && "${bin[$rev-evaluate]}" --bench --noplot --warm-up-time 2 --measurement-time 5 "$EVAL" 2>/dev/null \
      && "${bin[$rev-build]}" --bench --noplot --warm-up-time 2 --measurement-time 5 "$BUILD" 2>/dev/null) \
      | grep -E "time:|^[a-z].*/" | sed 's/  */ /g'
  done
done
