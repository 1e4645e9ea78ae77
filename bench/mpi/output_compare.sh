#!/usr/bin/env bash
# Snapshot output of a 2-rank run written from every rank (parallel HDF5) against gathered to and
# written by rank 0 (--gathered-output): the worker's output wall time (slowest rank, the gather
# or the block exchange included) and each rank's peak RSS, alternating runs; the files of both
# compared dataset by dataset (tests/golden/compare_h5.py). One JSON line per run.
#   bench/mpi/output_compare.sh BUILD OUT [N] [T_END] [REPS]
# N: lattice points per axis of the 3-D perturbed lattice; T_END its end time (snapshots at 0 and
# T_END; 0.3 is one step).
set -euo pipefail
build="$1" out="$2" n="${3:-60}" tend="${4:-0.3}" reps="${5:-3}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$out"
spec="$out/lattice.json"
printf '{"scene":"perturbed_lattice","dimension":3,"sceneParameters":{"n":%s},"scheme":{"method":"godunov","interpolation":"auto"},"tEnd":%s}\n' \
  "$n" "$tend" > "$spec"
mpiexec="$(command -v mpiexec)"
for rep in $(seq 1 "$reps"); do
  for mode in parallel gathered; do
    dir="$out/${mode}_$rep"
    rm -rf "$dir"
    args=()
    [ "$mode" = gathered ] && args=(--gathered-output)
    bash "$here/tests/mpi/mpirun.sh" "$mpiexec" 2 "$build/server/gsph-mpi-worker" "$spec" "$dir" \
      --stats "$dir.stats.json" "${args[@]}" > "$dir.log" 2>&1
    printf '{"run": "%s", "rep": %s, "stats": %s}\n' "$mode" "$rep" "$(cat "$dir.stats.json")"
  done
done
/usr/bin/python3 "$here/tests/golden/compare_h5.py" "$out/gathered_1" "$out/parallel_1" > "$out/compare.txt" 2>&1 &&
  echo '{"same_content": true}' || echo '{"same_content": false}'
