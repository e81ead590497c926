#!/usr/bin/env bash
# Installs the dependencies, builds quadface and runs the whole test suite on the CPU Vulkan
# driver (lavapipe). This is exactly what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# Pin the loader to lavapipe so a test run never silently picks another driver.
lvp=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [[ -f $lvp && -z ${QUADFACE_KEEP_ICD:-} ]]; then
  export VK_ICD_FILENAMES=$lvp VK_DRIVER_FILES=$lvp
fi
build_dir=${QUADFACE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build_dir" -j "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" --timeout 900
