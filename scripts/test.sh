#!/usr/bin/env bash
# The test command: dependencies, Release build, then every unit and integration test.
# Slow tests (long physics runs) are run with: ctest --test-dir build/release -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh -DGSPH_WERROR=ON  # a new warning fails the test run
# Container test (label docker): one line "docker test: passed | skipped (reason) | FAILED (...)";
# a skip (exit 77: no Docker daemon can run here) is reported, not counted as a pass.
docker_rc=0
bash tests/docker/docker_test.sh --client build/release/client/gsph --summary build/release/docker_test.log || docker_rc=$?
bash fuzz/run_ci.sh 60  # libFuzzer targets, 60 s each (ASan + UBSan; skipped without clang-14)
ctest --test-dir build/release -L 'unit|integration|mpi' --output-on-failure -j2  # mpi: 2 and 3 ranks on loopback
[ "$docker_rc" = 0 ] || [ "$docker_rc" = 77 ]
