#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, clang + ASan + UBSan) and runs each one briefly from
# its seed corpus. Part of CI (tools/run-tests.sh); also the way to fuzz for longer locally:
#   QUADFACE_FUZZ_SECONDS=600 bash tools/fuzz-smoke.sh fap_stream_fuzz
# Any crash, sanitizer report, leak, timeout (> 10 s for one input) or out-of-memory is a failure;
# libFuzzer leaves the input that caused it in the build dir's fuzz/findings/.
# Environment: QUADFACE_FUZZ_BUILD_DIR (default build-fuzz; CI points it at its sanitizer build),
# QUADFACE_FUZZ_SECONDS (per target, default 20).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${QUADFACE_FUZZ_BUILD_DIR:-build-fuzz}
seconds=${QUADFACE_FUZZ_SECONDS:-20}
if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DQUADFACE_FUZZ=ON -DQUADFACE_BUILD_TESTS=OFF
fi
targets=("$@")
if ((${#targets[@]} == 0)); then
  for source in tests/fuzz/*_fuzz.cpp; do
    targets+=("$(basename "$source" .cpp)")
  done
fi
cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}"

findings=$build_dir/fuzz/findings
mkdir -p "$findings"
# One target per core at a time; each prints its verdict line when it ends.
fuzz_one() {
  local target=$1 name=${1%_fuzz} dict work log execs
  # Run on a scratch copy: the committed seeds stay as written, new inputs are not kept.
  work=$(mktemp -d)
  cp tests/fuzz/corpus/"$name"/* "$work"/
  dict=tests/fuzz/json.dict
  [[ $name == fap_stream ]] && dict=tests/fuzz/fap.dict
  [[ $name == pts || $name == cli_values ]] && dict=
  log=$build_dir/fuzz/$name.log
  # detect_leaks stays on: a leak in a parser is a finding too.
  if "$build_dir/fuzz/$target" "$work" ${dict:+-dict=$dict} -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$findings/$name-" >"$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz $name: ok, ${execs:-?} executions in ${seconds} s"
    rm -rf "$work"
    return 0
  fi
  echo "fuzz $name: FAILED (log: $log; input: $findings/$name-*)"
  grep -E "ERROR|FUZZ FINDING|SUMMARY|runtime error" "$log" | head -5 || true
  rm -rf "$work"
  return 1
}

failed=0
passed=0
running=()
for target in "${targets[@]}"; do
  if ((${#running[@]} >= $(nproc))); then
    if wait "${running[0]}"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
    running=("${running[@]:1}")
  fi
  fuzz_one "$target" &
  running+=($!)
done
for pid in "${running[@]}"; do
  if wait "$pid"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
echo "fuzz: $passed passed, $failed failed"
((failed == 0))
