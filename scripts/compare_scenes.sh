#!/usr/bin/env bash
# Runs every bundled scene (data/scenes/*.toml) through two hvi binaries and checks that their
# summary.json (less timings) and gauges.h5 are bit-identical (scripts/scene_digest.py).
# A refactor of sim/ is done when this prints "identical" for the full scenes.
#
# Usage: scripts/compare_scenes.sh BASE_HVI NEW_HVI [--set key=value ...]
#   e.g. scripts/compare_scenes.sh /tmp/hvi-main build/release/bin/hvi --set time.end_s=8e-6
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 2 ]]; then
  sed -n '2,8p' "$0" >&2
  exit 2
fi
base=$1
new=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for scene in data/scenes/*.toml; do
  name=$(basename "$scene" .toml)
  for side in base new; do
    binary=$base
    [[ $side == new ]] && binary=$new
    start=$(date +%s.%N)
    # A scene that an override makes invalid must be rejected by both, with the same words.
    if "$binary" simulate "$scene" "$@" --quiet --out "$work/$side/$name" >"$work/$side-$name.log" 2>&1; then
      /usr/bin/python3 scripts/scene_digest.py "$work/$side/$name" >"$work/$side-$name.digest"
    else
      { echo "rejected:"; cat "$work/$side-$name.log"; } >"$work/$side-$name.digest"
    fi
    printf '%s %s %.1f s\n' "$name" "$side" "$(echo "$(date +%s.%N) - $start" | bc)"
  done
  if diff -u "$work/base-$name.digest" "$work/new-$name.digest" >"$work/$name.diff"; then
    echo "$name: identical ($(wc -l <"$work/new-$name.digest") items)"
  else
    echo "$name: DIFFERENT"
    head -40 "$work/$name.diff"
    status=1
  fi
done
exit $status
