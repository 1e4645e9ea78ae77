#!/usr/bin/env bash
# The test command: dependencies, Release build, then every unit and integration test.
# Slow tests (long physics runs) are run with: ctest --test-dir build/release -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
ctest --test-dir build/release -L 'unit|integration' --output-on-failure -j2
