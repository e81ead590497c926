#!/usr/bin/env bash
# Installs the classifier's npm packages into WORK/npm (tools/npm-modules.sh) and runs
# legibility.mjs with the rest of the arguments.
#   usage: run.sh WORK_DIR run --quadface BIN --out DIR --head NAME=HEADDIR ... [--set full]
#          run.sh WORK_DIR classify [--expect CLASS] IMAGE.png ...
#          run.sh WORK_DIR stability [--copies N] [--amplitude A] IMAGE.png ...
# node_modules lives under WORK_DIR (a build tree), never in the source tree. Nothing else is
# downloaded: the classifier's weights ship inside @vladmandic/human's npm package.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [[ $# -lt 2 ]]; then
  echo "usage: run.sh WORK_DIR run|classify|stability|areas ..." >&2
  exit 2
fi
work=$1/npm
shift
bash "$here/../npm-modules.sh" legibility "$here" "$work" @vladmandic/human/models/emotion.json
command=$1
shift
exec node "$here/legibility.mjs" "$command" --modules "$work" "$@"
