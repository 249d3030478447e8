#!/usr/bin/env bash
# check_include.sh CXX "INCLUDE_DIRS;..." HEADER expect(ok|fail) SOURCE_DIR
# Compiles a one-line file that includes HEADER with the include directories a module's
# sources get; fails the test when the outcome differs from the expectation. This is how
# the build's layering is proven: a module cannot include a module above it.
set -uo pipefail
cxx=$1
dirs=$2
header=$3
expect=$4
source_dir=$5
# The header must exist (src/<module>/<file>), so that "fail" means "not visible".
if [ ! -f "$source_dir/src/${header#fesctl/}" ]; then
  echo "no such header in the tree: src/${header#fesctl/} (update tests/layering/CMakeLists.txt)"
  exit 1
fi
flags=(-std=c++20 -fsyntax-only -x c++)
IFS=';' read -r -a dir_list <<< "$dirs"
for d in "${dir_list[@]}"; do
  [ -n "$d" ] && flags+=("-I$d")
done
output=$(printf '#include "%s"\n' "$header" | "$cxx" "${flags[@]}" - 2>&1)
status=$?
if [ "$expect" = ok ] && [ $status -ne 0 ]; then
  echo "expected \"$header\" to compile with these include directories, it did not:"
  echo "$output" | head -5
  exit 1
fi
if [ "$expect" = fail ]; then
  if [ $status -eq 0 ]; then
    echo "\"$header\" compiled although it belongs to a module above this one"
    exit 1
  fi
  if ! grep -q "No such file or directory" <<< "$output"; then
    echo "\"$header\" failed for another reason than an invisible header:"
    echo "$output" | head -5
    exit 1
  fi
fi
echo "\"$header\": $expect as expected"
