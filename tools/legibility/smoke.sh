#!/usr/bin/env bash
# CI smoke test of the legibility instrument (ctest legibility_smoke): the default head neutral
# must read neutral and its anger at t = 1 must read anger (it read neutral before issue 15's
# recalibration). usage: smoke.sh QUADFACE_BINARY HEAD_DIR WORK_DIR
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
