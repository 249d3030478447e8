#!/usr/bin/env bash
# scripts/check-format.sh: the C++ lines changed since the format baseline must be formatted
# as .clang-format says (git clang-format checks changed lines only, so adopting the style
# does not rewrite the whole history of a file). Fails with the diff to apply.
set -euo pipefail
cd "$(dirname "$0")/.."
baseline=$(cat .clang-format-baseline)
if ! git cat-file -e "$baseline^{commit}" 2>/dev/null; then
  echo "check-format: baseline $baseline is not in this clone (a shallow clone?)" >&2
  exit 1
fi
out=$(git clang-format --diff --extensions cpp,hpp "$baseline" -- src apps bench fuzz tests examples python 2>&1 || true)
case "$out" in
  ""|*"no modified files to format"*|*"clang-format did not modify any files"*)
    echo "check-format: lines changed since ${baseline:0:10} are formatted"
    ;;
  *)
    echo "$out" | head -80
    echo "check-format: run 'git clang-format $baseline' to format the lines above" >&2
    exit 1
    ;;
esac
