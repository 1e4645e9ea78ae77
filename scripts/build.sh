#!/usr/bin/env bash
# Configures and builds gsph (Release) into build/release: engine, service, tests, benchmarks.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc)"
