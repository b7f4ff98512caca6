#!/usr/bin/env bash
# Installs what subdivkit needs on Debian 12 (only what is missing), then configures and builds
# it in ./build (Release, warnings as errors). Safe to run again: each step is skipped when done.
#   tools/setup.sh            # install + build
#   BUILD_DIR=out tools/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}

# Debian packages. One list, grouped by what needs them.
packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # libraries the toolkit links
  libopenmesh-dev libcgal-dev libosd-dev libtinygltf-dev libglm-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libstb-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # Python bindings, their tests and the plotting scripts (Debian's /usr/bin/python3)
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  # the OpenGL reference renderer used by the tests (Mesa llvmpipe, headless)
  libosmesa6-dev libgl-dev
  # sanitizer and fuzzing builds
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# JavaScript tooling (the Khronos glTF-Validator) needs node and npm; keep an existing install.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The glTF-Validator from the npm registry, pinned, into tools/node_modules.
if [ ! -f tools/node_modules/gltf-validator/package.json ]; then
  echo "setup: installing gltf-validator"
  (cd tools && npm install --silent --no-audit --no-fund)
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSUBDIVKIT_WERROR=ON \
      -DSUBDIVKIT_BUILD_PYTHON=ON -DPython_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
echo "setup: built $BUILD_DIR/bin/subdivkit"
