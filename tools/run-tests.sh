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
# coverage instrumentation, runs the whole test suite again, then each fuzz target for
# QUADFACE_FUZZ_SECONDS (default 10) from its seeds. Any sanitizer report fails the run
# (-fno-sanitize-recover, halt_on_error); there are no suppressions. The Vulkan driver is
# preloaded so that it stays mapped until exit: the loader unloads it at vkDestroyInstance, and
# LeakSanitizer would then report the driver's static allocations, no longer reachable from its
# unmapped globals, as leaks of an "<unknown module>". QUADFACE_SKIP_SANITIZE=1 skips the stage
# (a quicker local run; CI always runs it).
if [[ -z ${QUADFACE_SKIP_SANITIZE:-} ]]; then
  san_dir=${QUADFACE_SANITIZE_BUILD_DIR:-build-sanitize}
  CXX=clang++ cmake -S . -B "$san_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DQUADFACE_SANITIZE=ON -DQUADFACE_FUZZ=ON
  cmake --build "$san_dir" -j "$(nproc)"
  export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  if [[ -n ${VK_ICD_FILENAMES:-} && -f $VK_ICD_FILENAMES ]]; then
    driver=$(sed -n 's/.*"library_path": *"\([^"]*\)".*/\1/p' "$VK_ICD_FILENAMES")
    if [[ -n $driver ]]; then
      export LD_PRELOAD=$driver
    fi
  fi
  ctest --test-dir "$san_dir" --output-on-failure -j "$(nproc)" --timeout 900
  unset LD_PRELOAD
  QUADFACE_FUZZ_BUILD_DIR=$san_dir QUADFACE_FUZZ_SECONDS=${QUADFACE_FUZZ_SECONDS:-10} \
    bash tools/fuzz-smoke.sh
fi
