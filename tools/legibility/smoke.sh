#!/usr/bin/env bash
# CI smoke test of the legibility instrument (ctest legibility_smoke): the default head neutral
# must read neutral and its anger at t = 1 must read anger (it read neutral before issue 15's
# recalibration); and the area blends (areas.mjs) must find what carries it: the angry brows on
# the neutral face read anger, the angry face with neutral brows does not.
# usage: smoke.sh QUADFACE_BINARY HEAD_DIR WORK_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=$1
head=$2
work=$3
mkdir -p "$work/images"
"$binary" render --head "$head" -o "$work/images/neutral.png" --quiet
"$binary" render --head "$head" --expression anger --t 1 -o "$work/images/anger.png" --quiet
bash "$here/run.sh" "$work" classify --expect neutral "$work/images/neutral.png"
bash "$here/run.sh" "$work" classify --expect anger "$work/images/anger.png"
bash "$here/run.sh" "$work" areas --average 0 --neutral "$work/images/neutral.png" \
  --out "$work/areas" "$work/images/anger.png" > "$work/areas.md"
grep -q '^| | only-brows | anger |' "$work/areas.md" ||
  { echo "legibility smoke: the angry brows alone do not read anger ($work/areas.md)" >&2; exit 1; }
if grep -q '^| | without-brows | anger |' "$work/areas.md"; then
  echo "legibility smoke: anger still reads with neutral brows ($work/areas.md)" >&2; exit 1
fi
