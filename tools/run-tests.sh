#!/usr/bin/env bash
# Sets everything up (tools/setup.sh) and runs every test: the GoogleTest suites, the CLI and
# glTF-Validator checks, the OpenGL comparisons and the Python tests, all registered with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
# The same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/, -O1),
# then libFuzzer on the glTF importer and the scene reader (build-fuzz/, FUZZ_SECONDS each).
# SUBDIVKIT_SKIP_SANITIZERS=1 skips both (for a quick local run; CI always runs them).
if [ "${SUBDIVKIT_SKIP_SANITIZERS:-0}" != 1 ]; then
  tools/sanitize.sh
  tools/fuzz.sh
fi
