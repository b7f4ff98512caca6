#!/usr/bin/env bash
# Builds every C++ test suite with AddressSanitizer and UndefinedBehaviorSanitizer (-Og, every
# report fatal) in build-asan/ and runs it. Vendor libraries stay uninstrumented;
# tools/sanitizers/lsan.supp lists the leaks that are theirs, not ours. No benchmarks, no Python.
#   tools/sanitize.sh          # after tools/setup.sh --tests: build, then test
#   tools/sanitize.sh --build  # only build (tools/run-tests.sh builds while other suites run)
#   tools/sanitize.sh --test   # only test what was built
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${ASAN_DIR:-build-asan}
step=${1:-all}
if [ "$step" != "--test" ]; then
    config=(-DCMAKE_BUILD_TYPE=Release -DSUBDIVKIT_SANITIZE=ON -DSUBDIVKIT_WERROR=ON
            -DCMAKE_UNITY_BUILD=ON -DSUBDIVKIT_BUILD_TESTS=ON -DSUBDIVKIT_BUILD_BENCH=OFF
            -DSUBDIVKIT_BUILD_PYTHON=OFF)
    command -v ccache >/dev/null && config+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    cmake -S . -B "$dir" -G Ninja "${config[@]}" >/dev/null
    cmake --build "$dir" -j"$(nproc)"
fi
[ "$step" = "--build" ] && exit 0
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
export LSAN_OPTIONS="suppressions=$PWD/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
tools/ctest.sh "$dir"
echo "sanitize: every test passed under ASan + UBSan"
