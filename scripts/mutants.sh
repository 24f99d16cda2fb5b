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
    # Each missed mutant's diff (cargo-mutants' DIR/mutants.out/diff/) applied by hand, the crate
    # rebuilt at opt-level 1 and the whole suite run (nextest's default profile: every test,
    # stopping at the first failure), the diff reverted. cargo-mutants' own -F selection is not
    # used: 27.1.0 lets every struct-field deletion of the crate through it (48 mutants listed
    # for 21 names). Results: OUT/recheck.tsv (mutant, outcome, build s, test s, the first test
    # that failed); a mutant already in it is not rerun, so a recheck can be resumed.
    # RECHECK_FILTER (a nextest filter expression) narrows the tests and RECHECK_OPT_LEVEL
    # changes the crate's opt-level: a quick way to confirm that a given test catches a mutant;
    # a mutant that such a run does not catch is "uncaught by FILTER", not "missed".
    # RECHECK_ONLY=FILE: only the mutants named by FILE's lines (to split a recheck).
    dir=${1:?the directory of a run}
    out=${OUT:-$dir-recheck}
    mkdir -p "$out"
    opt=${RECHECK_OPT_LEVEL:-1}
    filter=() nocatch=missed
    [ -z "${RECHECK_FILTER:-}" ] || { filter=(-E "$RECHECK_FILTER"); nocatch="uncaught by $RECHECK_FILTER"; }
    git diff --quiet -- crates || { echo "the tree has changes: recheck needs a clean one" >&2; exit 1; }
    [ -f "$out/recheck.tsv" ] || printf 'mutant\toutcome\tbuild_s\ttest_s\tfailed\n' > "$out/recheck.tsv"
    python3 -c 'import json, sys
for o in json.load(open(sys.argv[1]))["outcomes"]:
    if o["summary"] == "MissedMutant":
        print(o["scenario"]["Mutant"]["name"] + "\t" + o["diff_path"])' "$dir/mutants.out/outcomes.json" |
    while IFS=$'\t' read -r name diff; do
      cut -f1 "$out/recheck.tsv" | grep -qxF "$name" && continue
      [ -z "${RECHECK_ONLY:-}" ] || grep -qxF "$name" "$RECHECK_ONLY" || continue
      first=
      patch -s -p0 < "$dir/mutants.out/$diff"
      t0=$(date +%s.%N)
      if CARGO_PROFILE_MUTANTS_OPT_LEVEL=$opt cargo nextest run --no-run --cargo-profile mutants -p kinspline \
          > "$out/build.log" 2>&1 < /dev/null; then
        t1=$(date +%s.%N)
        rc=0
        CARGO_PROFILE_MUTANTS_OPT_LEVEL=$opt timeout 900 cargo nextest run --cargo-profile mutants -p kinspline \
          --profile default "${filter[@]}" > "$out/test.log" 2>&1 < /dev/null || rc=$?
        t2=$(date +%s.%N)
        case $rc in 0) r=$nocatch ;; 124) r=timeout ;; *) r=caught ;; esac
        first=$(grep -m1 -E '^ +(FAIL|SIGSEGV|SIGABRT|TIMEOUT) ' "$out/test.log" | sed 's/.*\] *([^)]*) *//' || true)
        [ -z "${RECHECK_FILTER:-}" ] || first="$first (run: $RECHECK_FILTER, opt-level $opt)"
      else
        t1=$(date +%s.%N); t2=$t1; r=unviable
      fi
      patch -s -R -p0 < "$dir/mutants.out/$diff"
      printf '%s\t%s\t%.1f\t%.1f\t%s\n' "$name" "$r" "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)" "$first" \
        | tee -a "$out/recheck.tsv"
    done
    git diff --quiet -- crates || { echo "a diff was not reverted" >&2; exit 1; }
    exit 0
    ;;
  *) echo "unknown run: $run" >&2; exit 2 ;;
esac
python3 - "$out/mutants.out/outcomes.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print({k: d[k] for k in ("total_mutants", "caught", "missed", "unviable", "timeout")})
PY
