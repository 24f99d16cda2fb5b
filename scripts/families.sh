#!/usr/bin/env bash
# The generated families of issue 12 (kinspline-validate::families): writes each as a pose
# table, records the Python peers' pooled errors into the committed ledger
# crates/kinspline-validate/tests/data/families_peers.csv, and prints the Markdown tables of
# docs/validation.md's "Data the default was not tuned to" (default, its choice, every fixed
# configuration, slerp + linear, the peers).
# Needs the peers' pinned packages in a venv:  python3 -m venv .venv && .venv/bin/pip install -r scripts/requirements.txt
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
LEDGER=crates/kinspline-validate/tests/data/families_peers.csv
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cargo run -q -p kinspline-validate --example families -- write "$W" > "$W/protocols.txt"
while read -r name args; do
  # shellcheck disable=SC2086 # args are the protocol's flags
  "$PY" scripts/peers.py "$W/$name.csv" $args --ledger "$LEDGER" --family "$name" > /dev/null
done < "$W/protocols.txt"
cargo run -q -p kinspline-validate --example families -- table "$LEDGER"
