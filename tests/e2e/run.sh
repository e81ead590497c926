#!/usr/bin/env bash
# End-to-end test of `quadface serve` in headless Chromium (Debian's chromium package), driven by
# playwright-core from npm. usage: run.sh QUADFACE_BINARY WORK_DIR
# The npm packages are installed into WORK_DIR (in the build tree) from the committed lock file,
# again only when the lock file changes; node_modules is never in the source tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=$1
work=$2
chromium=${QUADFACE_CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $chromium ]]; then
  echo "e2e: $chromium not found: install Debian's chromium (tools/install-deps.sh)" >&2
  exit 1
fi
if ! command -v npm > /dev/null; then
  echo "e2e: npm not found: install Debian's npm (tools/install-deps.sh)" >&2
  exit 1
fi
mkdir -p "$work"
if ! cmp -s "$here/package-lock.json" "$work/package-lock.json" ||
   [[ ! -f $work/node_modules/playwright-core/package.json ]]; then
  cp "$here/package.json" "$here/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error)
fi
exec node "$here/serve_e2e.mjs" --quadface "$binary" --modules "$work" --chromium "$chromium"
