#!/usr/bin/env bash
# Regenerates the figures shown in README.md (docs/figures/) from the embedded demo motion.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p kinspline-cli
K=$PWD/target/release/kinspline
F=$PWD/docs/figures
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$F"
cd "$W"
$K demo --output demo > /dev/null
$K plot ham demo/keys.csv --gold demo/gold.csv --unit mm -o "$F/ham.png"
$K plot path demo/keys.csv --unit mm -o "$F/path.png"
$K plot velocity demo/keys.csv --preset paper -o "$F/velocity-paper.png"
$K plot velocity demo/keys.csv -o "$F/velocity-default.png"
$K validate demo/gold.csv --decimate 5 --plot validation --unit mm > /dev/null
cp validation/errors.png "$F/validation-errors.png"
cp validation/ham.png "$F/validation-ham.png"
