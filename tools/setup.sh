#!/usr/bin/env bash
# Installs what subdivkit needs on Debian 12 (only what is missing; sudo only when not root),
# then configures and builds it in ./build (Release, warnings as errors, unity build).
#   tools/setup.sh            # the main job: the CLI and the Python module, nothing else
#   tools/setup.sh --tests    # also what the tests need, and the benchmarks and packaging tests
#                             # in build/ (tools/run-tests.sh calls this)
#   BUILD_DIR=out tools/setup.sh
# Safe to run again: installed packages are skipped, and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
tests=0
[ "${1:-}" = "--tests" ] && tests=1

# Debian packages, grouped by what needs them.
main_packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache
  # libraries the toolkit links
  libopenmesh-dev libcgal-dev libosd-dev libtinygltf-dev libglm-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libstb-dev libembree-dev
  # the Python module (Debian's /usr/bin/python3)
  python3 python3-dev pybind11-dev python3-numpy
)
# Only the tests need these. Those compiled against come first, with the main packages; the
# rest are installed in the background while build/ compiles (apt and dpkg are mostly waiting
# and one core; the compiler uses both), and setup waits for them before it finishes.
test_build_packages=(
  # C++ tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the OpenGL reference renderer (Mesa llvmpipe, headless)
  libosmesa6-dev libgl-dev
)
test_run_packages=(
  # the fuzzing build (tools/fuzz.sh); clang-format-14 checks the layout (tools/check-format.sh)
  clang libclang-rt-14-dev clang-format-14
  # the POV-Ray reference
  povray
  # three.js's view of an exported scene (tools/threejs_render.mjs: WebGL 2 on SwiftShader)
  chromium
  # Python tests, plots, sweeps on Dask, and installing the module with pip. python3-munkres:
  # fonttools (matplotlib) takes SciPy or munkres; munkres spares SciPy's dozen packages.
  python3-pytest python3-matplotlib python3-munkres python3-dask python3-distributed
  python3-venv python3-pip python3-setuptools python3-wheel
  # the .deb package (dpkg-shlibdeps) and its test
  dpkg-dev file
)
missing_of() {  # the named packages that are not installed yet
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
packages=("${main_packages[@]}")
((tests)) && packages+=("${test_build_packages[@]}")
mapfile -t missing < <(missing_of "${packages[@]}")
run_missing=()
if ((tests)); then
  mapfile -t run_missing < <(missing_of "${test_run_packages[@]}")
  # The tests' npm packages (the Khronos glTF-Validator, three.js) run on Node; keep an existing
  # install. They are installed from tools/package-lock.json by tools/npm_lock_install.py, not by
  # Debian's npm, which would bring 349 Debian packages (minutes of dpkg) for a few downloads.
  command -v node >/dev/null 2>&1 || run_missing+=(nodejs)
  run_missing+=($(missing_of ca-certificates))
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
apt_install() {
  # --force-unsafe-io: dpkg skips its fsync per file (a fresh install; a crash means reinstall).
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    -o Dpkg::Options::=--force-unsafe-io "$@" >/dev/null
}
if ((${#missing[@]} + ${#run_missing[@]})); then
  $SUDO apt-get update -qq
fi
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  apt_install "${missing[@]}"
fi

# The test-only packages and the npm packages of tools/package-lock.json (pinned,
# integrity-checked, into tools/node_modules), in the background; their output goes to a log
# that is shown if they fail. Nothing else touches apt until they are done.
tests_log=""
if ((tests)); then
  mkdir -p "$BUILD_DIR"
  tests_log=$BUILD_DIR/setup-tests.log
  ((${#run_missing[@]})) && echo "setup: installing ${run_missing[*]} (in the background, log $tests_log)"
  (
    if ((${#run_missing[@]})); then
      apt_install "${run_missing[@]}" ||
        { echo "setup: apt-get could not install ${run_missing[*]}"; exit 1; }
    fi
    /usr/bin/python3 tools/npm_lock_install.py tools ||
      { echo "setup: could not install the npm packages of tools/package-lock.json"; exit 1; }
  ) >"$tests_log" 2>&1 &
  tests_pid=$!
fi

config=(-DCMAKE_BUILD_TYPE=Release -DSUBDIVKIT_WERROR=ON -DCMAKE_UNITY_BUILD=ON
        -DSUBDIVKIT_BUILD_PYTHON=ON -DPython_EXECUTABLE=/usr/bin/python3)
command -v ccache >/dev/null && config+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if ((tests)); then
  # The C++ suites run in the sanitizer tree (tools/sanitize.sh); this tree adds the Python,
  # packaging and benchmark-smoke tests of the very binaries command 1 builds.
  config+=(-DSUBDIVKIT_BUILD_TESTS=OFF -DSUBDIVKIT_BUILD_BENCH=ON -DSUBDIVKIT_PYTHON_TESTS=ON
           -DSUBDIVKIT_PACKAGE_TESTS=ON)
elif [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  config+=(-DSUBDIVKIT_BUILD_TESTS=OFF -DSUBDIVKIT_BUILD_BENCH=OFF -DSUBDIVKIT_PYTHON_TESTS=OFF
           -DSUBDIVKIT_PACKAGE_TESTS=OFF)
fi
cmake -S . -B "$BUILD_DIR" -G Ninja "${config[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
if ((tests)); then
  if ! wait "$tests_pid"; then
    echo "setup: installing what the tests need failed ($tests_log):" >&2
    tail -n 30 "$tests_log" >&2
    exit 1
  fi
  echo "setup: installed what the tests need"
fi
echo "setup: built $BUILD_DIR/bin/subdivkit and the Python module in $BUILD_DIR/python"
