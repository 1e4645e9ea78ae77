#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60) on its corpus in fuzz/corpus/<target>/.
# Builds build-fuzz with clang if needed. New inputs go to a scratch corpus, not the repository
# (merge interesting ones by hand: fuzz_X -merge=1 fuzz/corpus/X SCRATCH). A crash leaves its
# input in build-fuzz/findings/ and fails the script.
#   fuzz/run_ci.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"
BUILD=build-fuzz
if ! command -v clang++-14 >/dev/null; then
  echo "fuzz: clang++-14 is not installed; skipping the fuzz targets" >&2
  exit 0
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CXX=clang++-14 CC=clang-14 cmake -S . -B "$BUILD" -DGSPH_BUILD_FUZZ=ON -DGSPH_BUILD_TESTS=OFF -DGSPH_MPI=OFF \
    -DGSPH_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
TARGETS=(jobspec_json jobspec_proto ic_hdf5)
cmake --build "$BUILD" -j"$(nproc)" --target "${TARGETS[@]/#/fuzz_}"
mkdir -p "$BUILD/findings"
status=0
for t in "${TARGETS[@]}"; do
  scratch="$BUILD/corpus-$t"
  mkdir -p "$scratch"
  echo "fuzz_$t: ${SECONDS_EACH} s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$BUILD/fuzz/fuzz_$t" -max_total_time="$SECONDS_EACH" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$BUILD/findings/$t-" "$scratch" "fuzz/corpus/$t" 2>"$BUILD/fuzz-$t.log"; then
    echo "fuzz_$t: FAILED (see $BUILD/fuzz-$t.log and $BUILD/findings/)" >&2
    tail -n 40 "$BUILD/fuzz-$t.log" >&2
    status=1
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$BUILD/fuzz-$t.log" || true
done
exit $status
