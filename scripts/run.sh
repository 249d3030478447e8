#!/usr/bin/env bash
# scripts/run.sh: install what is missing, build (Release) and run the main job.
# Until the isotonic cadence session lands, the main job analyses the seed models M1 and
# M2 (seed 000 Table 2).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
for model in "M1 0.0035 1,-0.985" "M2 0.0039 1,-0.968"; do
  set -- $model
  echo "== model $1: q^-3 $2 / (${3/,/ })"
  build/apps/fesctl/fesctl model info --num "$2" --den "${3/,/ }" --nk 3 --Ts 0.05
done
