#!/usr/bin/env bash
# The main job: build, then simulate the bundled default scene (3 mm Al 1100 sphere at
# 4117 m/s on a 2 mm Al 2024 plate, the paper's four sensors), analyse the gauge traces,
# pick the first-arrival S0 and locate the impact. Results in out/default (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-out/default}
build/release/bin/hvi run data/scenes/default.toml --out "$out"
echo "results in $out: summary.json (location, error_m), image.png, analysis/"
