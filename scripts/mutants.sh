#!/usr/bin/env bash
# Mutation testing of the math crate (issue 17), with cargo-mutants (cargo install cargo-mutants
# --locked; 27.1.0 here) and cargo-nextest.
#
#   scripts/mutants.sh sample       a round-robin shard (1/5: every fifth mutant, so spread over the
#                                   modules) of the eight core modules' mutants
#   scripts/mutants.sh full FILE…   every mutant of the given modules (e.g. slerp helical_axis)
#   scripts/mutants.sh recheck DIR  rerun a run's missed mutants against the whole test suite
#
# Runs in place (mutating the tree it is run in, restoring each file after its mutant), so run it
# in a worktree of its own: `git worktree add ../kinspline-mutants && cd ../kinspline-mutants`.
# Builds with the `mutants` cargo profile (Cargo.toml: the crate at opt-level 0, no debug info,
# the dependencies optimised) and tests with the `mutants` nextest profile (.config/nextest.toml:
# the ten tests that are long at opt-level 0 left out, fail-fast); `recheck` rebuilds the crate at
# opt-level 1 and runs the whole suite (nextest's default profile, which stops at the first
# failure too). Results: OUT (default target/mutants-RUN),
# mutants.out/{caught,missed,unviable,timeout}.txt and outcomes.json; counts are printed.
set -euo pipefail
cd "$(dirname "$0")/.."
MODULES=(slerp tangents bezier hermite helical_axis arc_length rotation_c2 selection)
run=${1:?usage: scripts/mutants.sh sample | full MODULE… | recheck DIR}
shift
common=(-p kinspline --test-tool nextest --profile mutants --in-place --timeout 120 --baseline skip)
files=()
case "$run" in
  sample)
    for m in "${MODULES[@]}"; do files+=(-f "crates/kinspline/src/$m.rs"); done
    out=${OUT:-target/mutants-sample}
    NEXTEST_PROFILE=mutants cargo mutants "${common[@]}" "${files[@]}" \
      --shard "${SHARD:-1/5}" --sharding round-robin -o "$out" "$@" || true
    ;;
  full)
    for m in "$@"; do files+=(-f "crates/kinspline/src/$m.rs"); done
    out=${OUT:-target/mutants-full}
    NEXTEST_PROFILE=mutants cargo mutants "${common[@]}" "${files[@]}" -o "$out" || true
    ;;
  recheck)
    dir=${1:?the directory of a run}
    out=${OUT:-$dir-recheck}
    res=()
    while IFS= read -r line; do
      res+=(-F "$(printf '%s' "$line" | sed 's/[][\.*^$(){}+?|/]/\\&/g')")
    done < "$dir/mutants.out/missed.txt"
    [ ${#res[@]} -gt 0 ] || { echo "nothing missed in $dir"; exit 0; }
    CARGO_PROFILE_MUTANTS_OPT_LEVEL=1 NEXTEST_PROFILE=default cargo mutants "${common[@]}" "${res[@]}" -o "$out" || true
    ;;
  *) echo "unknown run: $run" >&2; exit 2 ;;
esac
python3 - "$out/mutants.out/outcomes.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print({k: d[k] for k in ("total_mutants", "caught", "missed", "unviable", "timeout")})
PY
