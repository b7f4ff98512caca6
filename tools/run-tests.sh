#!/usr/bin/env bash
# Sets everything up (tools/setup.sh) and runs every test: the GoogleTest suites, the CLI and
# glTF-Validator checks, the OpenGL comparisons and the Python tests, all registered with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
