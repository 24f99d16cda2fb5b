#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 600) each, two at a time, and prints a summary
# line per target (runs, crashes). Needs cargo-fuzz (`cargo install cargo-fuzz`); on a stable
# toolchain RUSTC_BOOTSTRAP=1 lets it use the sanitizer flags. Crashes land in
# fuzz/artifacts/<target>/; turn each into a regression test before fixing it.
set -uo pipefail
cd "$(dirname "$0")"
SECONDS_EACH=${1:-600}
export RUSTC_BOOTSTRAP=1
mkdir -p logs
[ -d corpus/pose_table ] || ./seed.sh
cargo fuzz build -O >/dev/null 2>&1 || { echo "cargo fuzz build failed"; exit 1; }
run() {
  local t=$1
  mkdir -p corpus/$t artifacts/$t
  cargo fuzz run -O $t corpus/$t -- -max_total_time=$SECONDS_EACH -rss_limit_mb=4096 -print_final_stats=1 > logs/$t.log 2>&1
  local rc=$?
  local runs=$(grep -E '^stat::number_of_executed_units' logs/$t.log | awk '{print $2}')
  local crashes=$(ls artifacts/$t 2>/dev/null | wc -l)
  echo "$t: ${SECONDS_EACH}s, ${runs:-?} executions, exit $rc, $crashes crash artifacts"
}
targets=(pose_table spline c3d trc bvh)
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  run ${targets[i]} &
  [ $((i + 1)) -lt ${#targets[@]} ] && run ${targets[i + 1]} &
  wait
done
