#!/usr/bin/env bash
# Sets everything up and runs every test, each in the build that checks it hardest:
#   1. tools/setup.sh --tests: installs what the tests need; build/ (Release, the binaries the
#      README's first command builds) gains the benchmarks and runs the Python suites, the
#      packaging tests (install, find_package consumer, pip into a venv, .deb) and one short
#      run of every benchmark;
#   2. tools/sanitize.sh: every C++ suite (unit, CLI end to end, bad-input corpus, OpenGL and
#      glTF-Validator comparisons) built and run with AddressSanitizer + UBSan;
#   3. tools/fuzz.sh: libFuzzer on the glTF importer and the scene reader, fixed seed and count.
# Every test has a time limit, and a skipped test fails the run: here every dependency is
# supposed to be present.
set -euo pipefail
cd "$(dirname "$0")/.."
export SUBDIVKIT_NO_SKIPS=1   # python_bindings/tests/conftest.py: a skipped pytest fails
tools/setup.sh --tests
tools/ctest.sh "${BUILD_DIR:-build}"
tools/sanitize.sh
tools/fuzz.sh
echo "run-tests: every test passed"
