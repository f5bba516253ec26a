#!/usr/bin/env bash
# Builds the terrain_io fuzz targets with clang + libFuzzer + ASan/UBSan and runs each for a
# bounded time on a seed corpus (the OctoMap test files, the terrain JSON test data).
#   src/terrain_io/fuzz/run_fuzzers.sh [SECONDS_PER_TARGET=30] [BUILD_DIR=<ws>/build/terrain_io_fuzz]
# Exit code: 0 if no target found a failure, 1 if one did (the crashing input is saved in the
# build dir as crash-*), 77 if clang++ is not available (skipped).
set -euo pipefail
seconds=${1:-30}
here="$(cd "$(dirname "$0")" && pwd)"
ws="$(cd "$here/../../.." && pwd)"
build=${2:-$ws/build/terrain_io_fuzz}
if ! command -v clang++ >/dev/null 2>&1; then
  echo "run_fuzzers: clang++ not found (apt-get install clang); skipped"
  exit 77
fi
mkdir -p "$build"
# Unity build (as scripts/test_sanitize): terrain_io's sources share one parse of Eigen, Boost
# and nlohmann-json, which is most of the build's time.
cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_UNITY_BUILD=ON >"$build/configure.log"
cmake --build "$build" -j2 >"$build/build.log" 2>&1 || { tail -30 "$build/build.log"; exit 1; }
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/octomap" "$seeds/json"
"$build/make_octomap_test_files" "$seeds/octomap" >/dev/null
mv "$seeds/octomap/valid.json" "$seeds/json/"
cp "$here"/../test/data/*.json "$seeds/json/"
status=0
for target in octomap_fuzzer terrain_json_fuzzer; do
  kind=octomap
  [ "$target" = terrain_json_fuzzer ] && kind=json
  corpus="$build/corpus_$kind"
  mkdir -p "$corpus"
  echo "run_fuzzers: $target for ${seconds}s"
  if (cd "$build" && "./$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$corpus" "$seeds/$kind" >"$build/$target.log" 2>&1); then
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|cov:" "$build/$target.log" | tail -3
  else
    status=1
    echo "run_fuzzers: $target FAILED; see $build/$target.log"
    grep -E "ERROR|SUMMARY|Test unit written" "$build/$target.log" | head -10
  fi
done
exit $status
