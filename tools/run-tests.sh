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

# Sanitizers and fuzzing (issue 7): a second build, with clang, ASan + UBSan and libFuzzer's
# coverage instrumentation, runs the unit and CLI tests (the Vulkan tests only in the first build:
# lavapipe under ASan costs more CI time than it finds in our code), then each fuzz target for
# QUADFACE_FUZZ_SECONDS (default 20) from its seeds. Any sanitizer report fails the run
# (-fno-sanitize-recover, halt_on_error); LSan ignores only the Vulkan driver's own leaks
# (tools/sanitizer-suppressions/lsan.supp). Opt-in (QUADFACE_SANITIZE_CI=1) until its CI time
# is measured on the CI machine.
if [[ -n ${QUADFACE_SANITIZE_CI:-} ]]; then
  san_dir=${QUADFACE_SANITIZE_BUILD_DIR:-build-sanitize}
  CXX=clang++ cmake -S . -B "$san_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DQUADFACE_SANITIZE=ON -DQUADFACE_FUZZ=ON
  cmake --build "$san_dir" -j "$(nproc)"
  export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tools/sanitizer-suppressions/lsan.supp
  ctest --test-dir "$san_dir" --output-on-failure -j "$(nproc)" --timeout 900 -L 'unit|cli'
  QUADFACE_FUZZ_BUILD_DIR=$san_dir bash tools/fuzz-smoke.sh
fi
