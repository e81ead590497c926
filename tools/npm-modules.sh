#!/usr/bin/env bash
# Installs the npm packages of one of the project's node scripts (the browser test, the glTF
# Validator test, the legibility classifier) from its committed package.json + package-lock.json
# into a work folder in the build tree, and again only when the lock file changed; node_modules is
# never in the source tree and nothing unpinned is fetched.
#   usage: npm-modules.sh NAME PACKAGE_DIR WORK_DIR MARKER
# NAME prefixes the error lines; MARKER is a file under WORK_DIR/node_modules that a complete
# install has (a half-finished install is redone).
set -euo pipefail
if [[ $# -ne 4 ]]; then
  echo "usage: npm-modules.sh NAME PACKAGE_DIR WORK_DIR MARKER" >&2
  exit 2
fi
name=$1
package_dir=$2
work=$3
marker=$4
for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "$name: $tool not found: install Debian's nodejs and npm (tools/install-deps.sh)" >&2
    exit 1
  fi
done
mkdir -p "$work"
if ! cmp -s "$package_dir/package-lock.json" "$work/package-lock.json" ||
   [[ ! -f $work/node_modules/$marker ]]; then
  cp "$package_dir/package.json" "$package_dir/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error)
fi
