#!/usr/bin/env bash
# run_live_browser_test.sh FESCTL BUILD_DIR: the headless Chromium test of the live view
# (live_browser_test.mjs). Installs puppeteer-core from package-lock.json into
# BUILD_DIR/live-browser-test (npm ci, once) and uses Debian's /usr/bin/chromium.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
fesctl="$1"
work="$2/live-browser-test"
mkdir -p "$work"
cp "$here/package.json" "$here/package-lock.json" "$here/live_browser_test.mjs" "$work/"
if [ ! -d "$work/node_modules/puppeteer-core" ]; then
  (cd "$work" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
command -v "${CHROMIUM:-/usr/bin/chromium}" >/dev/null || { echo "FAIL: no chromium (scripts/install-deps.sh)"; exit 1; }
node "$work/live_browser_test.mjs" "$fesctl" "$work"
