#!/usr/bin/env bash
# CPU seconds (user + system) of `gsphd run SPEC --threads 1` for two build trees, alternated
# REPS times on one core (taskset), with the smallest and the median of each and their ratios.
# For a machine whose cores slow down in episodes (docs/performance.md, "The minimum image
# through registers"): the smallest of several runs is the least disturbed one.
#   bench/speed/alternate_runs.sh SPEC.json REPS CORE BASE_BUILD NEW_BUILD
set -euo pipefail
spec="$1" reps="$2" core="$3" base="$4" new="$5"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for r in $(seq "$reps"); do
  for which in base new; do
    build="$base"; [ "$which" = new ] && build="$new"
    rm -rf "$work/out"
    taskset -c "$core" /usr/bin/time -o "$work/time" -f '%U %S' "$build/server/gsphd" run "$spec" -o "$work/out" \
      --threads 1 > "$work/log" 2>&1
    echo "$which $(awk '{print $1 + $2}' "$work/time") $(grep -o 'completed [0-9]* steps' "$work/log" | cut -d' ' -f2)"
  done
done | python3 -c '
import statistics as st, sys
runs = {"base": [], "new": []}
steps = {}
for line in sys.stdin:
    which, cpu, n = line.split()
    runs[which].append(float(cpu))
    steps[which] = n
for w in ("base", "new"):
    print(f"{w:4}  steps {steps[w]}  min {min(runs[w]):.3f}  median {st.median(runs[w]):.3f}  CPU s: "
          + " ".join(f"{x:.2f}" for x in runs[w]))
b, n = runs["base"], runs["new"]
print(f"base/new: min {min(b) / min(n):.3f}, median {st.median(b) / st.median(n):.3f}")
'
