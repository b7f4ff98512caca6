#!/usr/bin/env bash
# ctest over one build folder with a time limit per test, failing when any test was skipped
# (ctest itself counts a skip as a pass).
#   tools/ctest.sh BUILD_DIR [ctest args...]
set -euo pipefail
dir=$1; shift
# A fresh build folder has no cost data: seed it from tools/test_costs.txt, so ctest -j starts
# the slowest tests first (ctest updates the file with its own figures after each run).
costs="$dir/Testing/Temporary/CTestCostData.txt"
if [ ! -s "$costs" ]; then
    mkdir -p "$(dirname "$costs")"
    awk '!/^#/ && NF == 2 {print $1, 1, $2}' "$(dirname "$0")/test_costs.txt" >"$costs"
fi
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
