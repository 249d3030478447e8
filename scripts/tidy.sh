#!/usr/bin/env bash
# scripts/tidy.sh BUILD_DIR [MODULE...]: clang-tidy (.clang-tidy) over the library sources
# of the given modules (default: every module), with the build's compile_commands.json.
# Fails on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
shift || true
modules=("$@")
if [ ${#modules[@]} -eq 0 ]; then
  mapfile -t modules < <(find src -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort)
fi
files=()
for m in "${modules[@]}"; do
  while IFS= read -r f; do files+=("$f"); done < <(find "src/$m" -name '*.cpp' ! -name '*_test.cpp' | sort)
done
echo "clang-tidy: ${#files[@]} files of ${#modules[@]} modules"
run-clang-tidy -quiet -p "$build_dir" -j "$(nproc)" "${files[@]}" > "$build_dir/clang-tidy.log" 2>&1 || {
  grep -E "(warning|error):" "$build_dir/clang-tidy.log" | sort -u | head -50
  echo "clang-tidy: findings above (full log: $build_dir/clang-tidy.log)" >&2
  exit 1
}
echo "clang-tidy: clean"
