#!/usr/bin/env bash
# Time to accuracy on the 2-D plate (docs/speed_accuracy.md, "Time to accuracy"): the plate at
# V_f = 0.001, `godunov_auto_riemann`, n = 3 ... 10 particles across H, to t = 0.3 s (one period and
# a bit), one thread, with the gsph_study of each build tree given; one CSV row per run (the study's
# columns, with the tree's name first). CPU seconds per simulated second = cpu_s / t_end.
#   bench/speed/time_to_accuracy.sh OUT.csv NAME=BUILD [NAME=BUILD ...]
# (N_LIST and T_END in the environment change the resolutions and the end time; CFL the Courant
# number C_cfl of (8.1), 0 or unset: the scene's default, 0.5.)
set -euo pipefail
nlist="${N_LIST:-3 4 5 6 8 10}" tend="${T_END:-0.3}" cfl="${CFL:-0}"
out="$1"; shift
first=1
for spec in "$@"; do
  name="${spec%%=*}" build="${spec#*=}"
  for n in $nlist; do
    row="$("$build/bench/study/gsph_study" run --scene plate2d --method godunov_auto_riemann --n "$n" --vf 0.001 \
      --tend "$tend" --threads 1 --cfl "$cfl")"
    if [ "$first" = 1 ]; then echo "build,$(echo "$row" | head -1)" > "$out"; first=0; fi
    echo "$name,$(echo "$row" | tail -1)" >> "$out"
  done
done
