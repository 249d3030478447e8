#!/usr/bin/env bash
# scripts/threaded-test-targets.sh BUILD_DIR: the test programs whose CTest cases carry the
# label "threaded" (for the ThreadSanitizer build of .ci/run), one per line.
set -euo pipefail
build_dir=${1:-build}
ctest --test-dir "$build_dir" -L threaded --show-only=json-v1 |
  /usr/bin/env python3 -c '
import json, os, sys
targets = set()
for test in json.load(sys.stdin)["tests"]:
    exe = os.path.basename(test["command"][0]) if test.get("command") else ""
    if exe.startswith("fesctl_") and exe.endswith("_tests"):
        targets.add(exe)
print("\n".join(sorted(targets)))'
