#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan in build-fuzz/, and runs
# each (both at once on two or more cores) over a corpus seeded with the valid and malformed
# files of tests/data/bad and the scenes of data/scenes:
#   by default a reproducible run: seed 1 and a fixed number of inputs per target
#   (gltf_fuzz 40,000, scene_fuzz 100,000; FUZZ_RUNS overrides both), as the tests run it;
#   with FUZZ_SECONDS=N an unseeded exploration of N seconds per target instead. Any crash,
# sanitizer report, leak, timeout (10 s) or out-of-memory (2 GiB) fails the run; the input is
# kept in build-fuzz/findings/. To keep a finding: copy it to tests/data/bad/fuzz/ and add it
# to the "fuzz" section of tests/data/bad/expected.json with the error it must give
# (bad_input_test then checks it in every test run).
#   tools/fuzz.sh                  # after tools/setup.sh --tests
#   FUZZ_SECONDS=600 tools/fuzz.sh # a longer, unseeded search
#   tools/fuzz.sh --build          # only build (tools/run-tests.sh builds while other suites run)
#   tools/fuzz.sh --run            # only run what was built
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${FUZZ_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-}
step=${1:-all}

config=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DSUBDIVKIT_FUZZ=ON
        -DCMAKE_UNITY_BUILD=ON -DSUBDIVKIT_BUILD_TESTS=ON -DSUBDIVKIT_BUILD_BENCH=OFF
        -DSUBDIVKIT_BUILD_PYTHON=OFF)
command -v ccache >/dev/null && config+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [ "$step" != "--run" ]; then
    cmake -S . -B "$dir" -G Ninja "${config[@]}" >/dev/null
    cmake --build "$dir" -j"$(nproc)" --target gltf_fuzz scene_fuzz
fi
[ "$step" = "--build" ] && exit 0

rm -rf "$dir/corpus" "$dir/work" "$dir/findings"
mkdir -p "$dir/corpus/gltf" "$dir/corpus/scene" "$dir/work" "$dir/findings"
find tests/data/bad -type f \( -name '*.gltf' -o -name '*.glb' \) -exec cp --backup=numbered -t "$dir/corpus/gltf" {} +
find tests/data/bad/scene tests/data/bad/valid data/scenes -type f -name '*.json' \
     -exec cp --backup=numbered -t "$dir/corpus/scene" {} +
[ -d tests/data/bad/fuzz ] && find tests/data/bad/fuzz -type f -name '*.json' -exec cp --backup=numbered -t "$dir/corpus/scene" {} +
[ -d tests/data/bad/fuzz ] && find tests/data/bad/fuzz -type f ! -name '*.json' -exec cp --backup=numbered -t "$dir/corpus/gltf" {} +

export SUBDIVKIT_FUZZ_DIR="$PWD/$dir/work" SUBDIVKIT_FUZZ_BIN="$PWD/tests/data/bad/valid/tetra.bin"
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
run() {  # name max_len runs
    if [ -n "$seconds" ]; then budget=(-max_total_time="$seconds"); else budget=(-seed=1 -runs="${FUZZ_RUNS:-$3}"); fi
    "$dir/tests/fuzz/$1" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -max_len="$2" \
              -artifact_prefix="$dir/findings/$1-" -print_final_stats=1 "$dir/corpus/${1%_fuzz}" \
              >"$dir/$1.log" 2>&1
}
status=0
if [ "$(nproc)" -ge 2 ]; then
    run gltf_fuzz 16384 40000 & gltf=$!
    run scene_fuzz 8192 100000 & scene=$!
    wait $gltf || status=1
    wait $scene || status=1
else
    run gltf_fuzz 16384 40000 || status=1
    run scene_fuzz 8192 100000 || status=1
fi
for t in gltf_fuzz scene_fuzz; do
    echo "fuzz: $t: $(grep -E '^stat::number_of_executed_units' "$dir/$t.log" | awk '{print $2}') inputs in $(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$dir/$t.log" | tail -1 | awk '{print $5}') s, corpus $(ls "$dir/corpus/${t%_fuzz}" | wc -l) files"
done
if [ $status -ne 0 ] || [ -n "$(ls -A "$dir/findings")" ]; then
    echo "fuzz: FAILED; findings in $dir/findings:" >&2
    ls -l "$dir/findings" >&2
    tail -n 60 "$dir"/*_fuzz.log >&2
    exit 1
fi
echo "fuzz: no findings"
