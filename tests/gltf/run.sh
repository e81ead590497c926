#!/usr/bin/env bash
# The Khronos glTF Validator (npm gltf-validator, pinned by the committed package-lock.json) over
# the head assets quadface writes: the embedded MakeHuman head of the build, and an ICT-FaceKit
# head imported here from ../shared/heads. Every one must have 0 errors and 0 warnings.
# usage: run.sh QUADFACE_BINARY WORK_DIR MAKEHUMAN_HEAD_DIR ICT_ARCHIVE
# The npm package is installed into WORK_DIR by tools/npm-modules.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=$1
work=$2
makehuman=$3
ict_archive=$4
if [[ ! -f $ict_archive ]]; then
  echo "gltf: $ict_archive not found: the ICT-FaceKit head comes from ../shared/heads" >&2
  exit 1
fi
bash "$here/../../tools/npm-modules.sh" gltf "$here" "$work" gltf-validator/package.json
# A fresh import each time: the asset under test is what this build's importer writes.
rm -rf "$work/ict"
"$binary" import ict -o "$work/ict" --source "$ict_archive" --cache "$work/ict-cache" --quiet
exec node "$here/validate.mjs" --modules "$work" "$makehuman/head.glb" "$work/ict/head.glb"
