#!/usr/bin/env bash
# scripts/fetch-uplot.sh: fetches the pinned uPlot release from the npm registry and copies
# the files the live view embeds (apps/fesctl/live/) into third_party/uplot/. The build uses
# the copies in the repository and needs no network; run this only to change the version.
set -euo pipefail
cd "$(dirname "$0")/.."
version=1.6.32
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack --silent "uplot@${version}" >/dev/null && tar xzf "uplot-${version}.tgz")
mkdir -p third_party/uplot
cp "$tmp/package/dist/uPlot.iife.min.js" "$tmp/package/dist/uPlot.min.css" "$tmp/package/LICENSE" third_party/uplot/
echo "uPlot ${version} (npm package uplot, MIT)" > third_party/uplot/VERSION
echo "third_party/uplot: uPlot ${version}"
