#!/usr/bin/env bash
# Sets everything up and runs every test, each in the build that checks it hardest:
#   1. tools/setup.sh --tests: installs what the tests need; build/ (Release, the binaries the
#      README's first command builds) gains the benchmarks and runs the Python suites, the
#      packaging tests (install, find_package consumer, pip into a venv, .deb) and one short
#      run of every benchmark;
#   2. tools/sanitize.sh: every C++ suite (unit, CLI end to end, bad-input corpus, OpenGL and
#      glTF-Validator comparisons) built and run with AddressSanitizer + UBSan;
#   (between 1 and 2, tools/check-format.sh: every C++ file laid out as .clang-format says;)
#   3. tools/fuzz.sh: libFuzzer on the glTF importer and the scene reader, fixed seed and count.
# Every test has a time limit, and a skipped test fails the run: here every dependency is
# supposed to be present.
#
# The next tree compiles while a suite runs, at the lowest priority (nice 19): a suite leaves a
# core idle now and then (its last long test, children starting up, Chromium), and the compiler
# takes only that time, so the next suite finds its tree built sooner. The compiler's output
# goes to build/logs/ and is shown when it fails.
set -euo pipefail
set -m  # background jobs get their own process group, so a failed run can stop them
cd "$(dirname "$0")/.."
export SUBDIVKIT_NO_SKIPS=1   # python_bindings/tests/conftest.py: a skipped pytest fails
build=${BUILD_DIR:-build}

bg_pid=""
trap '[ -n "$bg_pid" ] && kill -- "-$bg_pid" 2>/dev/null; true' EXIT
in_background() {  # log command...: starts the command at nice 19, output to the log
    local log=$1; shift
    nice -n 19 "$@" >"$log" 2>&1 &
    bg_pid=$!
}
finish_background() {  # log what: waits for it; on failure shows the end of its log
    local status=0
    wait "$bg_pid" || status=$?
    bg_pid=""
    if [ $status -ne 0 ]; then
        echo "run-tests: $2 failed; the end of $1:" >&2
        tail -n 40 "$1" >&2
        exit 1
    fi
    echo "run-tests: $2 done ($1)"
}

tools/setup.sh --tests
tools/check-format.sh | tail -n 25  # C++ layout is .clang-format's (fails the run otherwise)
mkdir -p "$build/logs"
in_background "$build/logs/asan-build.log" tools/sanitize.sh --build
tools/ctest.sh "$build"
finish_background "$build/logs/asan-build.log" "the sanitizer build (tools/sanitize.sh --build)"
in_background "$build/logs/fuzz-build.log" tools/fuzz.sh --build
tools/sanitize.sh --test
finish_background "$build/logs/fuzz-build.log" "the fuzzing build (tools/fuzz.sh --build)"
tools/fuzz.sh --run
echo "run-tests: every test passed"
