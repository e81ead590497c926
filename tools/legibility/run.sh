#!/usr/bin/env bash
# Installs the classifier's npm packages (from the committed package-lock.json, into WORK/npm, only
# when the lock file changed) and runs legibility.mjs with the rest of the arguments.
#   usage: run.sh WORK_DIR run --quadface BIN --out DIR --head NAME=HEADDIR ... [--set full]
#          run.sh WORK_DIR classify [--expect CLASS] IMAGE.png ...
# node_modules lives under WORK_DIR (a build tree), never in the source tree. Nothing else is
# downloaded: the classifier's weights ship inside @vladmandic/human's npm package.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [[ $# -lt 2 ]]; then
  echo "usage: run.sh WORK_DIR run|classify ..." >&2
  exit 2
fi
work=$1/npm
shift
for tool in node npm; do
  if ! command -v $tool > /dev/null; then
    echo "legibility: $tool not found: install Debian's nodejs and npm (tools/install-deps.sh)" >&2
    exit 1
  fi
done
mkdir -p "$work"
if ! cmp -s "$here/package-lock.json" "$work/package-lock.json" ||
   [[ ! -f $work/node_modules/@vladmandic/human/models/emotion.json ]]; then
  cp "$here/package.json" "$here/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error)
fi
command=$1
shift
exec node "$here/legibility.mjs" "$command" --modules "$work" "$@"
