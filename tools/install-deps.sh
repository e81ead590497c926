#!/usr/bin/env bash
# Installs every Debian 12 package that quadface's build, tests and main job use. Run it as root
# or as a user with sudo: it elevates only apt-get itself (a root-only machine such as a container
# has no sudo, so the README does not put one in front).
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
  # PNG and label text without loading OpenImageIO (issue 16: its libraries cost 0.35 s a start)
  libpng-dev libfreetype-dev
  # meshes: simplified LODs and vertex-cache order (issue 16), the OBJ reader of the ICT importer
  # (issue 17)
  libmeshoptimizer-dev libtinyobjloader-dev
  # heads: the embedded MakeHuman head and its importer
  assimp-testmodels libassimp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev zlib1g-dev
  # quadface serve: the HTTP library, and the browser of its end-to-end test (driven by
  # playwright-core from npm with the machine's Node.js; tests/e2e/run.sh installs it)
  libcpp-httplib-dev chromium
  # clusters (issue 20): Slurm's controller, node daemon and client commands, and munge for its
  # authentication; tools/slurm-local.sh starts them as a one-node cluster for the slurm tests
  slurm-wlm munge
  # photos and any head (issue 21): dlib's HOG face detector and shape predictor, and its data
  # package's iBUG 68-point model (/usr/share/dlib/shape_predictor_68_face_landmarks.dat), and
  # the development libraries dlib's CMake target links by path (libdlib-dev pulls in only their
  # runtime parts)
  libdlib-dev libdlib-data libjpeg-dev libpng-dev libblas-dev liblapack-dev libsqlite3-dev
)
# Node.js and npm: the browser test and the glTF Validator test (tests/gltf) install their npm
# packages at test time from committed lock files. Debian's nodejs 18 + npm 9 do; a machine that
# already has a node and an npm (NodeSource's nodejs bundles npm, and conflicts with Debian's npm
# package) keeps them.
command -v node > /dev/null || packages+=(nodejs)
command -v npm > /dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  as_root=()
  if [[ $(id -u) -ne 0 ]]; then
    if ! command -v sudo > /dev/null; then
      echo "install-deps.sh: needs root to install ${missing[*]}: run it as root, or install sudo" >&2
      exit 1
    fi
    as_root=(sudo)
  fi
  # The lists are fetched every time packages are missing: a fresh machine or image has none.
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
