#!/usr/bin/env bash
# Bounded libFuzzer run of every protocol decoder and file reader: scripts/fuzz.sh SECONDS
# [HARNESS...] (default: all; e.g. `scripts/fuzz.sh 60 dataset_mat` runs only that one).
# Configures a separate clang build (build-fuzz), builds only the fuzz targets, seeds each
# corpus from fuzz/seeds/<harness>/ (*.hex: byte vectors as hex text, converted here;
# anything else: a file copied as it is) and runs every harness for
# SECONDS / number-of-harnesses. Fails on any crash, sanitizer report or timeout; prints
# each harness's executions (stat::number_of_executed_units).
set -euo pipefail
cd "$(dirname "$0")/.."
total_s=${1:-30}
shift || true
all_harnesses=(sm2_stream sm2_message sm1_stream toml_reader dataset_csv dataset_mat)
all_seed_dirs=(sm2 sm2_message sm1 toml_reader dataset_csv dataset_mat)
all_max_lens=(512 512 512 4096 4096 4096)
harnesses=() seed_dirs=() max_lens=()
for i in "${!all_harnesses[@]}"; do
  if [ $# -eq 0 ] || [[ " $* " == *" ${all_harnesses[$i]} "* ]]; then
    harnesses+=("${all_harnesses[$i]}")
    seed_dirs+=("${all_seed_dirs[$i]}")
    max_lens+=("${all_max_lens[$i]}")
  fi
done
if [ ${#harnesses[@]} -eq 0 ]; then echo "fuzz: no harness named $*" >&2; exit 2; fi
per_s=$(( total_s / ${#harnesses[@]} ))
if [ "$per_s" -lt 1 ]; then per_s=1; fi

CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFESCTL_BUILD_FUZZ=ON -DFESCTL_BUILD_BENCH=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz -j2 --target "${targets[@]}"

mkdir -p build-fuzz/artifacts
for i in "${!harnesses[@]}"; do
  h=${harnesses[$i]}
  corpus=build-fuzz/corpus/$h
  mkdir -p "$corpus"
  for seed in fuzz/seeds/"${seed_dirs[$i]}"/*; do
    case "$seed" in
      *.hex) python3 -c 'import sys; sys.stdout.buffer.write(bytes.fromhex(open(sys.argv[1]).read()))' \
               "$seed" > "$corpus/seed_$(basename "$seed" .hex)" ;;
      *) cp "$seed" "$corpus/seed_$(basename "$seed")" ;;
    esac
  done
  echo "== fuzz: $h for ${per_s} s"
  set +e
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1 \
    build-fuzz/fuzz/fuzz_"$h" -max_total_time="$per_s" -max_len="${max_lens[$i]}" -timeout=5 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/"$h"- "$corpus" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss|==|SUMMARY|INFO: Running)|Done|crash|ERROR"
  status=${PIPESTATUS[0]}  # the fuzzer's exit status, not grep's
  set -e
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $h failed (exit $status); artifacts in build-fuzz/artifacts" >&2
    exit 1
  fi
done
echo "fuzz: all ${#harnesses[@]} harnesses clean"
