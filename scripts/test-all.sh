#!/usr/bin/env bash
# Every test of the project: the Rust workspace, then each section below on its own.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace

# ---- browser: `kinspline view` pages in headless Chromium (viewer/tests) ----
# Needs Chromium (/usr/bin/chromium, or set CHROMIUM) and Node.js 20+; playwright-core comes
# from viewer/tests/package-lock.json.
cargo build -p kinspline-cli
(cd viewer/tests && { [ -d node_modules/playwright-core ] || npm ci --no-audit --no-fund; } && npm test)
# ---- end browser ----
