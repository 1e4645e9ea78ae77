#!/usr/bin/env bash
# mpirun for the tests: R ranks of a program, oversubscribed (3 or 4 ranks on a 2-core machine).
# Open MPI refuses to start as root; as root (a CI container) this launcher, and only it, says
# that is intended (OMPI_ALLOW_RUN_AS_ROOT, docs/scaling.md).
#   tests/mpi/mpirun.sh MPIEXEC R PROGRAM ARGS...
set -euo pipefail
mpiexec="$1" ranks="$2"; shift 2
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
# One OpenMP thread per rank; no busy-polling ranks starving each other on shared cores.
export OMP_NUM_THREADS=1 OMPI_MCA_mpi_yield_when_idle=1
exec "$mpiexec" -n "$ranks" --oversubscribe --bind-to none "$@"
