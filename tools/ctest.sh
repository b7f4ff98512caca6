#!/usr/bin/env bash
# ctest over one build folder with a time limit per test, failing when any test was skipped
# (ctest itself counts a skip as a pass).
#   tools/ctest.sh BUILD_DIR [ctest args...]
set -euo pipefail
dir=$1; shift
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
ctest --test-dir "$dir" --output-on-failure --timeout "${CTEST_TIMEOUT:-300}" -j"$(nproc)" "$@" \
    2>&1 | tee "$log" || status=$?
if grep -q 'The following tests did not run' "$log"; then
    echo "ctest: tests were skipped in $dir; every dependency should be installed (tools/setup.sh --tests)" >&2
    status=1
fi
exit $status
