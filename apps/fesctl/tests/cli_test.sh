#!/usr/bin/env bash
# Command-line behaviour the library tests cannot see: exit codes and the messages a user
# gets. Usage: cli_test.sh FESCTL CASE (run from the source root; ctest does that).
set -uo pipefail
fesctl=$1
case_name=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# expect CODE REGEX -- COMMAND...: COMMAND exits with CODE and its stderr matches REGEX.
expect() {
  local code=$1 regex=$2
  shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: exit code $got, expected $code: $*"; cat "$work/out" "$work/err"; exit 1
  fi
  if ! grep -Eq -- "$regex" "$work/err"; then
    echo "FAIL: stderr does not match /$regex/: $*"; cat "$work/err"; exit 1
  fi
  echo "ok: $* -> $got, $(head -c 200 "$work/err")"
}

# summary_says FILE PYTHON-EXPRESSION: the expression over the summary document d is true.
summary_says() {
  if ! python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); sys.exit(0 if eval(sys.argv[2]) else 1)' "$1" "$2"; then
    echo "FAIL: $1 does not satisfy: $2"; head -c 3000 "$1"; exit 1
  fi
  echo "ok: $1: $2"
}

example=examples/isotonic_cadence.toml
case "$case_name" in
  prbs_stopped)
    # a trainer 25x too heavy: the crank stalls in Test PRBS, the session ends before design
    sed 's/^seed = 1 .*/seed = 1\nnominal_resistance = 10/' "$example" >"$work/heavy.toml"
    expect 3 'Test PRBS was stopped \(cadence_out_of_range\), nothing to identify' -- \
      "$fesctl" session isotonic-cadence "$work/heavy.toml" --out "$work/run" --no-plots --quiet
    test -s "$work/run/summary.json" || { echo "FAIL: no summary.json"; exit 1; }
    ;;
  unknown_key)
    printf 'subject = "S1"\nsubjekt = "S2"\n' >"$work/typo.toml"
    expect 1 'subjekt' -- "$fesctl" session isotonic-cadence "$work/typo.toml" --out "$work/run"
    ;;
  bad_devices)
    expect 1 'rehastim3' -- "$fesctl" session isotonic-cadence "$example" --out "$work/run" --devices rehastim3:/dev/null
    ;;
  hardware_needs_channels)
    expect 1 'stimulation.channel entries are required with hardware' -- \
      "$fesctl" session isotonic-cadence "$example" --out "$work/run" --devices rehastim2:/dev/nonexistent
    ;;
  motomed_spin_up_limit)
    sed -e 's/^# \(\[\[stimulation.channel\]\]\|muscle\|start_deg\|stop_deg\|current_mA\)/\1/' \
        -e 's/^initial_cadence_rpm = 50 .*/initial_cadence_rpm = 70/' "$example" >"$work/fast.toml"
    expect 1 'initial_cadence_rpm = 70: the MOTOmed' -- \
      "$fesctl" session isotonic-cadence "$work/fast.toml" --out "$work/run" --devices rehastim2:/dev/nonexistent
    ;;
  model_refused)
    # a validation fit threshold above what the virtual cyclist's model reaches (about 69 %):
    # exit 2 naming fit and threshold, no design, and the summary says what did not run
    sed 's/^num_coeffs = 1/num_coeffs = 1\nmin_fit_percent = 90/' "$example" >"$work/strict.toml"
    expect 2 'model refused.*validation data.*to [0-9.]+ %, below identification.min_fit_percent = 90 %' -- \
      "$fesctl" session isotonic-cadence "$work/strict.toml" --out "$work/run" --no-plots --quiet
    summary_says "$work/run/summary.json" 'd["model_accepted"] is False and d["all_tests_completed"] is False and "controller" not in d and [s["status"] for s in d["stages"]] == ["completed", "refused"] + ["not_run"] * 6'
    sed 's/^nk_max.*/&\nmin_fit_percent = 99/' examples/drop_foot.toml >"$work/strict_foot.toml"
    expect 2 'model refused, no learning.*identification record.*below identification.min_fit_percent = 99 %' -- \
      "$fesctl" session drop-foot-ilc "$work/strict_foot.toml" --out "$work/foot" --no-plots --quiet
    summary_says "$work/foot/summary.json" 'd["model_accepted"] is False and d["all_tests_completed"] is False and d["strides"] == []'
    ;;
  design_refused)
    # margins no design reaches: exit 2, only Test PRBS ran, and the summary does not claim all tests
    sed 's/^min_gain_margin = .*/min_gain_margin = 20/' "$example" >"$work/margins.toml"
    expect 2 'design failed its margins: gain margin .* < design.min_gain_margin = 20' -- \
      "$fesctl" session isotonic-cadence "$work/margins.toml" --out "$work/run" --no-plots --quiet
    summary_says "$work/run/summary.json" 'd["all_tests_completed"] is False and d["design_accepted"] is False and [(s["stage"], s["status"]) for s in d["stages"]] == [("prbs", "completed"), ("identification", "completed"), ("design", "refused"), ("design_without_sd", "refused"), ("ct", "not_run"), ("dr", "not_run"), ("ct_without_sd", "not_run"), ("dr_without_sd", "not_run")]'
    ;;
  *)
    echo "unknown case $case_name"; exit 2 ;;
esac
