#!/usr/bin/env bash
# scripts/tidy.sh BUILD_DIR: clang-tidy (.clang-tidy) with the build's compile_commands.json
# over the real-time paths (the files listed in scripts/tidy-files.txt: controller, filter,
# EKF, pattern, loop, supervisor, codecs — the code that must not fail in a session) and
# over every library source changed since the format baseline (.clang-format-baseline).
# A whole-tree run costs about 30 s of CPU per Eigen-heavy file, too much for CI on two
# cores; run `scripts/tidy.sh BUILD_DIR --all` for it. Fails on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
mode=${2:-}
mapfile -t files < <(grep -v '^#' scripts/tidy-files.txt | sed '/^$/d')
if [ "$mode" = --all ]; then
  mapfile -t files < <(find src -name '*.cpp' ! -name '*_test.cpp' | sort)
else
  baseline=$(cat .clang-format-baseline)
  while IFS= read -r f; do
    [ -f "$f" ] && files+=("$f")
  done < <(git diff --name-only "$baseline" -- 'src/*.cpp' | grep -v '_test\.cpp$' || true)
fi
mapfile -t files < <(printf '%s\n' "${files[@]}" | sort -u)
echo "clang-tidy: ${#files[@]} files"
# run-clang-tidy takes regular expressions: anchor each path.
patterns=()
for f in "${files[@]}"; do patterns+=("$PWD/$f\$"); done
# -Wno-unknown-warning-option: the compile commands are GCC's (-Wno-stringop-overread).
if ! run-clang-tidy -quiet -p "$build_dir" -j "$(nproc)" -extra-arg=-Wno-unknown-warning-option "${patterns[@]}" \
       > "$build_dir/clang-tidy.log" 2>&1 ||
   grep -qE "(warning|error): " "$build_dir/clang-tidy.log"; then
  grep -E "(warning|error): " "$build_dir/clang-tidy.log" | sort -u | head -50
  echo "clang-tidy: findings above (full log: $build_dir/clang-tidy.log)" >&2
  exit 1
fi
echo "clang-tidy: clean"
