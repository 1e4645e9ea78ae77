#!/usr/bin/env bash
# Strong scaling of a distributed run (docs/scaling.md): the same spec on 1 rank, on 2 ranks
# with one thread each, and on 1 rank with 2 threads; per-pass and deep halo; every run's
# snapshots compared bit for bit with the first. Prints one JSON line per run (the worker's
# --stats, the wall and CPU time of the whole command, the load average before it).
#   bench/mpi/strong_scaling.sh BUILD OUT [N] [T_END] [REPS]
# N: lattice points per axis of the 3-D perturbed lattice (59: 205 379 particles), T_END its end
# time (0.9: 4 steps), REPS repetitions of each configuration (the median is what to report).
# RECONSTRUCTION=first|second in the environment names the Riemann states (unset: the default);
# SKIP_DEEP_HALO=1 leaves out the deep-halo run (whose memory does not fit for N >= 90 on 24 GiB);
# SPEC=FILE runs that spec instead of the lattice (N, T_END and RECONSTRUCTION are then unused);
# COMPARE_BALANCE=1 adds 2 ranks balanced by particle count (--balance particles) to each repetition.
set -euo pipefail
build="$1" out="$2" n="${3:-59}" tend="${4:-0.9}" reps="${5:-1}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$out"
spec="$out/lattice.json"
states="${RECONSTRUCTION:+,\"reconstruction\":\"$RECONSTRUCTION\"}"
if [ -n "${SPEC:-}" ]; then
  spec="$out/spec.json"
  cp "$SPEC" "$spec"
else
  printf '{"scene":"perturbed_lattice","dimension":3,"sceneParameters":{"n":%s},"scheme":{"method":"godunov","interpolation":"auto"%s},"tEnd":%s}\n' \
    "$n" "$states" "$tend" > "$spec"
fi
mpiexec="$(command -v mpiexec)"
run() {  # name rep ranks threads worker-args...
  local name="$1" rep="$2" ranks="$3" threads="$4"; shift 4
  local dir="$out/${name}_$rep" load
  rm -rf "$dir"
  load="$(cut -d' ' -f1 /proc/loadavg)"
  /usr/bin/time -f '%e %U %S %M' -o "$dir.time" env OMP_NUM_THREADS="$threads" \
    bash "$here/tests/mpi/mpirun.sh" "$mpiexec" "$ranks" "$build/server/gsph-mpi-worker" "$spec" "$dir" \
    --threads "$threads" --stats "$dir.stats.json" "$@" > "$dir.log" 2>&1
  read -r wall user sys rss < "$dir.time"
  printf '{"run": "%s", "rep": %s, "load_before": %s, "command_wall_s": %s, "command_cpu_s": %s, "peak_rss_kb_one_process": %s, "stats": %s}\n' \
    "$name" "$rep" "$load" "$wall" "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')" "$rss" "$(cat "$dir.stats.json")"
}
compared="two_ranks one_rank_two_threads"
[ "${SKIP_DEEP_HALO:-0}" != 1 ] && compared="$compared two_ranks_deep_halo"
[ "${COMPARE_BALANCE:-0}" = 1 ] && compared="$compared two_ranks_particle_balance"
# The configurations alternate within each repetition, so a change of the machine's speed
# between minutes falls on all of them alike.
for rep in $(seq 1 "$reps"); do
  run one_rank "$rep" 1 1
  run two_ranks "$rep" 2 1
  [ "${SKIP_DEEP_HALO:-0}" != 1 ] && run two_ranks_deep_halo "$rep" 2 1 --deep-halo
  [ "${COMPARE_BALANCE:-0}" = 1 ] && run two_ranks_particle_balance "$rep" 2 1 --balance particles
  run one_rank_two_threads "$rep" 1 2
done
for name in $compared; do
  /usr/bin/python3 "$here/tests/golden/compare_h5.py" "$out/one_rank_1" "$out/${name}_1" > "$out/$name.cmp" 2>&1 &&
    echo "{\"bit_identical\": \"$name\", \"result\": \"same\"}" || echo "{\"bit_identical\": \"$name\", \"result\": \"DIFFERENT\"}"
done
