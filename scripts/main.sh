#!/usr/bin/env bash
# The main job: build, then run hvi on the bundled default data into out/default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
hvi=build/release/bin/hvi
out=${1:-out/default}
mkdir -p "$out"
if $hvi run --help >/dev/null 2>&1 && [ -f data/scenes/default.toml ] && \
   ! $hvi run --help 2>&1 | grep -q "not yet implemented"; then
  $hvi run data/scenes/default.toml --out "$out"
else
  # Until the simulator lands: the analysis chain on the bundled example traces.
  ex=data/traces/example
  $hvi analyze $ex/traces.csv --material al2024 --thickness 0.002 --out "$out/analysis"
  $hvi pick $ex/traces.csv --method aic --out "$out/arrivals.csv"
  $hvi locate --sensors $ex/sensors.csv --arrivals "$out/arrivals.csv" --speed auto --out "$out/location"
fi
echo "results in $out"
