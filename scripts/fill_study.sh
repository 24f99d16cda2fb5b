#!/usr/bin/env bash
# Regenerates the gap-filling tables of docs/validation.md ("Filling marker gaps", issue 15
# item 5): gaps of 5–80 frames hidden at seeded random places (five placements, pooled) in the
# shared recordings, filled by kinspline fill-markers' library function and by the per-marker
# and same-frame baselines, compared with the hidden truth. Needs ../shared/data. Prints Markdown to stdout.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -q -p kinspline-validate --example fill_study
