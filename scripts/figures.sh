#!/usr/bin/env bash
# Regenerates the figures shown in README.md (docs/figures/): one of each kind from the embedded
# demo motion, and one of each kind from a real recording with 700 keys (the right upper arm of
# the Optotrak wheelchair-racing trial in ../shared/data, which is never committed; skipped with
# a message when absent).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p kinspline-cli
K=$PWD/target/release/kinspline
F=$PWD/docs/figures
DATA=$PWD/../shared/data
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$F"
cd "$W"

# The demo (37 keys at 6 Hz, a 30 Hz truth).
$K demo --output demo > /dev/null
$K plot ham demo/keys.csv --gold demo/gold.csv --unit mm -o "$F/ham.png"
$K plot path demo/keys.csv --unit mm -o "$F/path.png"
$K plot velocity demo/keys.csv --preset paper -o "$F/velocity-paper.png"
$K plot velocity demo/keys.csv -o "$F/velocity-default.png"
$K validate demo/gold.csv --decimate 5 --plot validation --unit mm > /dev/null
cp validation/errors.png "$F/validation-errors.png"
cp validation/ham.png "$F/validation-ham.png"

# A real recording: 700 poses at 70 Hz (10 s, 14 propulsion strokes). The figures thin the
# marked keys automatically (every 12th); the path is also drawn for one stroke (--from/--to).
RACING=$DATA/kineticstoolkit/kinematics_racing_propulsion.c3d
if [ -f "$RACING" ]; then
    $K markers "$RACING" --cluster ArmR1,ArmR2,ArmR3 -o arm.csv 2> /dev/null
    $K plot ham arm.csv --unit m --title "Right upper arm, wheelchair racing (Optotrak, 700 keys)" -o "$F/real-ham.png"
    $K plot path arm.csv --unit m --title "Right upper arm, wheelchair racing (Optotrak, 700 keys)" -o "$F/real-path.png"
    $K plot path arm.csv --unit m --from 2 --to 2.7 --title "Right upper arm, one stroke (2–2.7 s, every key)" -o "$F/real-path-window.png"
    $K plot velocity arm.csv --title "Right upper arm, wheelchair racing (Optotrak, 700 keys)" -o "$F/real-velocity.png"
    $K validate arm.csv --decimate 5 --plot real-validation --unit m > /dev/null
    cp real-validation/errors.png "$F/real-validation-errors.png"
    cp real-validation/ham.png "$F/real-validation-ham.png"
else
    echo "figures.sh: $RACING is absent: the real-recording figures were not redrawn" >&2
fi
