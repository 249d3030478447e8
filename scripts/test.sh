#!/usr/bin/env bash
# scripts/test.sh: install what is missing, build (Release) and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build "$@"
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 300
