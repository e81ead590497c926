#!/usr/bin/env bash
# End-to-end test of `quadface serve` in headless Chromium (Debian's chromium package), driven by
# playwright-core from npm. usage: run.sh QUADFACE_BINARY WORK_DIR
# The npm packages are installed into WORK_DIR by tools/npm-modules.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=$1
work=$2
chromium=${QUADFACE_CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $chromium ]]; then
  echo "e2e: $chromium not found: install Debian's chromium (tools/install-deps.sh)" >&2
  exit 1
fi
bash "$here/../../tools/npm-modules.sh" e2e "$here" "$work" playwright-core/package.json
exec node "$here/serve_e2e.mjs" --quadface "$binary" --modules "$work" --chromium "$chromium"
