#!/usr/bin/env bash
# All of the project's tests, in sections: the README's test command.
#   1. Rust: unit, integration and doc tests of the whole workspace.
#   2. Python: the kinspline package (crates/kinspline-py) built into a virtual environment
#      inside the clone (.venv-ci, pinned packages) and its pytest suite.
#   3. Browser: `kinspline view` pages in headless Chromium (viewer/tests, playwright-core from
#      viewer/tests/package-lock.json). Needs Chromium (/usr/bin/chromium, or set CHROMIUM) and
#      Node.js 20+. Smoke tests in Firefox (puppeteer-core, same lock file) when firefox-esr and
#      Xvfb are installed, and in WebKit (selenium-webdriver, same lock file) when
#      webkit2gtk-driver (WebKitWebDriver) and Xvfb are installed: that is WebKitGTK, Safari's
#      engine, not Safari itself. Each skipped with the reason otherwise; KINSPLINE_REQUIRE_FIREFOX=1
#      and KINSPLINE_REQUIRE_WEBKIT=1 make that an error.
# Usage: scripts/test-all.sh            (KINSPLINE_VENV=DIR to use another virtual environment)
set -euo pipefail
cd "$(dirname "$0")/.."

# ---- 1. Rust ---------------------------------------------------------------------------
cargo test --workspace

# ---- 2. Python (kinspline-py) ----------------------------------------------------------
VENV="${KINSPLINE_VENV:-.venv-ci}"
PY="${PYTHON:-python3}"
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
VENV="$(cd "$VENV" && pwd)"
# Pinned requirements; pip skips what is already installed at the pinned version.
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -r crates/kinspline-py/requirements-ci.txt
# The bit-for-bit tests compare with the command line at the extension's optimisation level.
cargo build --release -q -p kinspline-cli
# Build and install the package from this tree (maturin from the venv: its bin/ first on PATH),
# in the workspace's target directory so that it reuses the release build of kinspline above.
export PATH="$VENV/bin:$PATH"
CARGO_TARGET_DIR="$PWD/target" \
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps --no-build-isolation ./crates/kinspline-py
KINSPLINE_BIN="${KINSPLINE_BIN:-$PWD/target/release/kinspline}" \
  "$VENV/bin/python" -m pytest -q crates/kinspline-py/tests

# ---- 3. Browser (kinspline view) -------------------------------------------------------
# The release binary built for section 2 writes the pages.
(cd viewer/tests && { [ -d node_modules/playwright-core ] && [ -d node_modules/puppeteer-core ] && [ -d node_modules/selenium-webdriver ] || npm ci --no-audit --no-fund; } \
  && KINSPLINE_BIN="$PWD/../../target/release/kinspline" npm test)
