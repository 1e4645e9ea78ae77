#!/usr/bin/env bash
# A spec run by `gsphd run` (one process, one thread) and by gsph-mpi-worker on R ranks: every
# snapshot must be the same bit for bit (tests/golden/compare_h5.py, every dataset and attribute).
#   tests/mpi/bit_identity.sh BUILD MPIEXEC NAME SPEC_JSON RANKS [--min-migrated N] [--max-halo F]
#                             [--expect-difference] [--resume-on R2 K] [--output parallel|gathered]
#                             [--pair-imbalance LO HI] [-- WORKER_ARGS...]
# --min-migrated N: the run must move at least N particles between ranks (particles cross the cuts);
# --max-halo F: the halo must hold at most F particles per owned one (it does not cover everything);
# --expect-difference: the files must differ (a halo too shallow on purpose: the comparison can fail).
# --resume-on R2 K: the R-rank run stops with a checkpoint after snapshot K and R2 ranks finish it.
# --output M: how the (last) worker wrote its files: parallel (every rank, parallel HDF5; expected
# of more than one rank where the build has it) or gathered (rank 0).
# --pair-imbalance LO HI: the busiest rank's pair evaluations of the last step over the ranks' mean
# must lie in [LO, HI] (the load balance).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1" mpiexec="$2" name="$3" spec="$4" ranks="$5"; shift 5
minMigrated=-1 maxHalo="" imbalance="" expectDiff=0 resumeRanks="" stopAfter="" output="" worker=()
while [ $# -gt 0 ]; do
  case "$1" in
    --min-migrated) minMigrated="$2"; shift 2 ;;
    --max-halo) maxHalo="$2"; shift 2 ;;
    --expect-difference) expectDiff=1; shift ;;
    --resume-on) resumeRanks="$2"; stopAfter="$3"; shift 3 ;;
    --output) output="$2"; shift 2 ;;
    --pair-imbalance) imbalance="$2 $3"; shift 3 ;;
    --) shift; worker=("$@"); break ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
out="$build/tests/mpi/$name"
rm -rf "$out"; mkdir -p "$out"
printf '%s\n' "$spec" > "$out/spec.json"
"$build/server/gsphd" run "$out/spec.json" -o "$out/single" --threads 1 > "$out/single.log" 2>&1 ||
  { echo "gsphd run failed"; cat "$out/single.log"; exit 1; }
worker() {  # ranks, log, arguments...
  local r="$1" log="$2"; shift 2
  bash "$here/mpirun.sh" "$mpiexec" "$r" "$build/server/gsph-mpi-worker" "$out/spec.json" "$out/ranks" \
    --stats "$out/stats.json" "$@" "${worker[@]}" > "$log" 2>&1
}
if [ -n "$resumeRanks" ]; then
  worker "$ranks" "$out/first.log" --stop-after-output "$stopAfter"
  [ $? = 5 ] && [ -f "$out/ranks/checkpoint.h5" ] || { echo "no stop with a checkpoint"; cat "$out/first.log"; exit 1; }
  cp "$out/ranks/checkpoint.h5" "$out/checkpoint.h5"
  worker "$resumeRanks" "$out/ranks.log" --checkpoint "$out/checkpoint.h5" ||
    { echo "resumed worker failed"; cat "$out/ranks.log"; exit 1; }
  [ ! -e "$out/ranks/checkpoint.h5" ] || { echo "checkpoint left after completion"; exit 1; }
else
  worker "$ranks" "$out/ranks.log" || { echo "worker failed"; cat "$out/ranks.log"; exit 1; }
fi
cat "$out/stats.json"
/usr/bin/python3 "$here/../golden/compare_h5.py" "$out/single" "$out/ranks" > "$out/compare.txt" 2>&1
same=$?
cat "$out/compare.txt"
if [ "$expectDiff" = 1 ]; then
  [ $same != 0 ] || { echo "FAIL: expected a difference with a shallow halo"; exit 1; }
else
  [ $same = 0 ] || { echo "FAIL: $ranks ranks differ from one process"; exit 1; }
fi
/usr/bin/python3 - "$out/stats.json" "$minMigrated" "$maxHalo" "$output" "$imbalance" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
if sys.argv[4]:
    expected = sys.argv[4] == "parallel" and s["ranks"] > 1
    if s["parallel_output"] != expected:
        sys.exit(f"FAIL: parallel_output {s['parallel_output']} on {s['ranks']} ranks, expected {expected}")
if int(sys.argv[2]) >= 0 and s["migrated"] < int(sys.argv[2]):
    sys.exit(f"FAIL: {s['migrated']} particles migrated, expected at least {sys.argv[2]}")
if sys.argv[3] and s["halo_per_owned"] > float(sys.argv[3]):
    sys.exit(f"FAIL: halo {s['halo_per_owned']} per owned particle, expected at most {sys.argv[3]}")
if sys.argv[5]:
    lo, hi = map(float, sys.argv[5].split())
    if not lo <= s["pair_evaluations_max_over_mean"] <= hi:
        sys.exit(f"FAIL: busiest rank's pairs {s['pair_evaluations_max_over_mean']} of the mean, expected in [{lo}, {hi}]")
PY
echo "ok: $name on $ranks ranks"
