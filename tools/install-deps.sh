#!/usr/bin/env bash
# Installs every Debian 12 package that quadface's build, tests and main job use.
# Non-interactive and idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git xz-utils ca-certificates
  # the sanitizer and fuzzing build (tools/run-tests.sh, tools/fuzz-smoke.sh): clang (the plain
  # clang++ name the scripts call comes from the "clang" package), libFuzzer and the sanitizers
  clang clang-14 libclang-rt-14-dev
  # Vulkan: loader, headers, lavapipe (CPU device), validation, tools, shader compiler
  libvulkan-dev libvulkan1 mesa-vulkan-drivers vulkan-tools vulkan-validationlayers
  glslang-tools spirv-tools
  # maths, formats, images, video
  libglm-dev libeigen3-dev nlohmann-json3-dev libtinygltf-dev
  libopenimageio-dev openimageio-tools ffmpeg fonts-dejavu-core
  # heads: the embedded MakeHuman head and its importer
  assimp-testmodels libassimp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev zlib1g-dev
  # quadface serve: the HTTP library, and the browser of its end-to-end test (driven by
  # playwright-core from npm with the machine's Node.js; tests/e2e/run.sh installs it)
  libcpp-httplib-dev chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
