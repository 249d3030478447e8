#!/usr/bin/env bash
# scripts/run.sh: install what is missing, build (Release) and run the main job: the
# isotonic cadence-control session (Schauer et al. at 2002 §3-4, Schauer thesis §6.3) on the
# virtual subject S1 -- Test PRBS, identification, LQG design with S_d, Tests CT and DR,
# and the comparison without S_d. Prints where the report is.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
FESCTL_TARGETS=fesctl scripts/build.sh build  # only what the main job needs
out=${1:-runs/isotonic}
build/apps/fesctl/fesctl session isotonic-cadence examples/isotonic_cadence.toml --out "$out" --replace  # a previous run in $out is replaced
echo
echo "Report: $(cd "$out" && pwd)/report.html"
echo "Numbers: $(cd "$out" && pwd)/summary.json"
