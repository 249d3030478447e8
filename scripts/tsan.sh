#!/usr/bin/env bash
# scripts/tsan.sh: ThreadSanitizer build of the test programs whose CTest cases carry the
# label "threaded" (devices, runtime, emulator; scripts/threaded-test-targets.sh reads them
# from the Release build in build/), then those tests. .ci/run calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR=true
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFESCTL_TSAN=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DFESCTL_WERROR=ON -DFESCTL_BUILD_BENCH=OFF \
  -DFESCTL_BUILD_PYTHON=OFF >/dev/null
threaded_targets=$(scripts/threaded-test-targets.sh build)
# shellcheck disable=SC2086  # a list of target names
cmake --build build-tsan -j "$(nproc)" --target fesctl $threaded_targets
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 FESCTL_SANITIZED=1 \
  ctest --test-dir build-tsan -L threaded --output-on-failure -j "$(nproc)" --timeout 600

