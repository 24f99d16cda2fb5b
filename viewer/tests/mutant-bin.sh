#!/usr/bin/env bash
# A test of the tests: a stand-in for the kinspline binary (KINSPLINE_BIN) that runs the real
# one ($KINSPLINE_REAL_BIN) and then alters every page `kinspline view` writes in two places:
# body names set with innerHTML instead of textContent, and body toggles ignored. The tests that
# must catch this (the hostile name, the toggles) then fail; the others pass.
#   KINSPLINE_REAL_BIN=$PWD/../../target/release/kinspline KINSPLINE_BIN=$PWD/mutant-bin.sh node --test firefox.test.mjs webkit.test.mjs
set -euo pipefail
"${KINSPLINE_REAL_BIN:?set KINSPLINE_REAL_BIN to the kinspline binary}" "$@"
[ "${1:-}" = view ] || exit 0
out="" prev=""
for a in "$@"; do [ "$prev" = "-o" ] && out="$a"; prev="$a"; done
[ -n "$out" ] || exit 0
grep -q 'name.textContent = text;' "$out" && grep -q '(on) => { b.visible = on; }' "$out" || { echo "mutant-bin.sh: the page's script no longer has the lines to alter" >&2; exit 3; }
sed -i 's/name.textContent = text;/name.innerHTML = text;/; s/(on) => { b.visible = on; }/(on) => { b.visible = true; }/' "$out"
