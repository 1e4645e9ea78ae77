#!/bin/sh
# Long runs of docs/elastic.md (not CI). Usage: tools/figures/run_elastic.sh BUILD_DIR OUT_DIR [wave|plate|all]
# Needs the target gsph_elastic_runs. Runs are niced and single-threaded unless OMP_NUM_THREADS is set.
set -e
B="$1/tools/gsph_elastic_runs"
OUT="${2:-elastic_runs}"
WHAT="${3:-all}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
mkdir -p "$OUT"
if [ "$WHAT" = wave ] || [ "$WHAT" = all ]; then
  # Sound wave at P0 = -0.5 rho Cs^2 (and the +0.5 control), N = 100, to t = 10 (docs/equations.md §9).
  for i in quintic auto cubic linear; do
    timeout 1200 nice "$B" wave interpolation=$i p0=-0.5 t_end=10 profiles=1.155,5.25,10 out="$OUT" || true
  done
  timeout 1200 nice "$B" wave interpolation=auto p0=0.5 t_end=10 profiles=5.25,10 out="$OUT" || true
fi
if [ "$WHAT" = plate ] || [ "$WHAT" = all ]; then
  # Plate, 3-D periodic strip at the default resolution (10 across H), two plane-strain periods.
  for i in auto linear; do
    nice "$B" plate dimension=3 interpolation=$i t_end=0.6 out="$OUT" || true
  done
  # Period convergence at small amplitude (V_f = 0.001), 2-D plane strain, 3 resolutions.
  for n in 4 6 10; do
    nice "$B" plate dimension=2 interpolation=auto vf=0.001 n_thickness=$n t_end=0.4 out="$OUT" || true
  done
  # Standard SPH with and without the tensor artificial stress.
  for m in standard standard_as; do
    nice "$B" plate dimension=2 method=$m t_end=0.6 out="$OUT" || true
  done
fi
/usr/bin/python3 "$(dirname "$0")/elastic_figures.py" "$OUT"
