#!/bin/sh
# Regenerates the speed-against-accuracy study (docs/speed_accuracy.md):
#   bench/study/run_study.sh [tiny|quick|full] [BUILD_DIR] [OUT_DIR]
# builds gsph_study in BUILD_DIR (default build-study), runs the preset under nice with
# GSPH_STUDY_JOBS runs at once (default 2, one per core; each run single-threaded in its own
# process), and writes OUT_DIR/runs.csv, threads.csv, the PNG charts and summary.md
# (default OUT_DIR: bench/study/results/PRESET). GSPH_STUDY_RESUME=1 keeps the rows of an
# earlier OUT_DIR/runs.csv and runs only the missing ones (and the thread scaling only if
# OUT_DIR/threads.csv is missing). The measured-versus-predicted growth-rate chart
# is drawn from the JSON of `gsph-stability confirm`: GSPH_GROWTH_JSON, by default
# docs/stability/confirm.json.
set -eu
preset=${1:-quick}
build=${2:-build-study}
out=${3:-bench/study/results/$preset}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DGSPH_BUILD_BENCH=OFF -DGSPH_BUILD_SERVICE=OFF
fi
cmake --build "$build" -j2 --target gsph_study
mkdir -p "$out"
nice "$build/bench/study/gsph_study" preset "$preset" --out "$out" --threads 1 --jobs "${GSPH_STUDY_JOBS:-2}" \
  ${GSPH_STUDY_RESUME:+--resume}
growth=""
json=${GSPH_GROWTH_JSON:-docs/stability/confirm.json}
if [ -f "$json" ]; then growth="--growth $json"; fi
# shellcheck disable=SC2086
nice /usr/bin/python3 bench/study/plot_study.py --csv "$out/runs.csv" --out "$out" $growth
