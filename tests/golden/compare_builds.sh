#!/usr/bin/env bash
# Golden runs of two build trees, compared: the results of a refactor or a speed change against
# the commit before. Each spec runs through `gsphd run` (one thread) in both trees, and in NEW
# also with two threads; the HDF5 files are compared dataset by dataset and attribute by
# attribute (compare_h5.py), the stability tables as text.
#
#   tests/golden/compare_builds.sh BASE_BUILD NEW_BUILD [--set short|long] [--rtol R] [--out DIR] [--no-table]
#
# --set short (default): the 1-D sound wave for every interpolation and both P*, standard SPH
#   with and without artificial stress, the 2-D plate at n = 6 and the 3-D strip at n = 4 for
#   about 50 steps, a perturbed lattice per dimension, and the stability table.
# --set long: the same scenes for about 200 steps (2-D plate n = 10, 3-D strip n = 10, wave N = 1600).
# --rtol 0 (default) asks for bit-identical files; NEW's 1- and 2-thread runs are always
# compared bit for bit. Ends with "N passed, N failed"; exit 1 on any difference.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
base="" new="" set="short" rtol=0 out="" table=1
while [ $# -gt 0 ]; do
  case "$1" in
    --set) set="$2"; shift 2 ;;
    --rtol) rtol="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-table) table=0; shift ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) if [ -z "$base" ]; then base="$1"; elif [ -z "$new" ]; then new="$1"; else echo "extra argument $1" >&2; exit 2; fi; shift ;;
  esac
done
[ -n "$base" ] && [ -n "$new" ] || { sed -n 2,15p "$0"; exit 2; }
for b in "$base" "$new"; do
  [ -x "$b/server/gsphd" ] || { echo "$b/server/gsphd not built" >&2; exit 2; }
done
out="${out:-$(mktemp -d /tmp/gsph-golden.XXXXXX)}"
mkdir -p "$out/specs"

# name|scene|dimension|scene parameters (JSON)|scheme (JSON)|t_end
# Godunov specs name reconstruction "first": the baseline's states whichever default a build has;
# the *_second specs run the second-order states (docs/equations.md (4.10)).
specs_short=(
  "wave_auto_riemann|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\",\"interfacePressure\":\"riemann\"}|0.2"
  "wave_auto_mean|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\",\"interfacePressure\":\"mean\"}|0.2"
  "wave_linear_riemann|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"linear\",\"interfacePressure\":\"riemann\"}|0.2"
  "wave_linear_mean|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"linear\",\"interfacePressure\":\"mean\"}|0.2"
  "wave_cubic_riemann|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"cubic\",\"interfacePressure\":\"riemann\"}|0.2"
  "wave_cubic_mean|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"cubic\",\"interfacePressure\":\"mean\"}|0.2"
  "wave_quintic_riemann|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"quintic\",\"interfacePressure\":\"riemann\"}|0.2"
  "wave_quintic_mean|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"quintic\",\"interfacePressure\":\"mean\"}|0.2"
  "wave_standard_visc|sound_wave|1|{\"n\":100,\"p0\":0.5}|{\"method\":\"standard\",\"artificialViscosity\":true}|0.2"
  "wave_standard_as|sound_wave|1|{\"n\":100}|{\"method\":\"standard_as\"}|0.2"
  "plate2d_n6|plate|2|{\"n_thickness\":6}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\"}|0.0013"
  "plate2d_n6_standard_as|plate|2|{\"n_thickness\":6}|{\"method\":\"standard_as\"}|0.0013"
  "strip3d_n4|plate|3|{\"n_thickness\":4}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\"}|0.0019"
  "lattice1d|perturbed_lattice|1|{\"n\":64}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\"}|10"
  "lattice2d|perturbed_lattice|2|{\"n\":16}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\"}|10"
  "lattice3d|perturbed_lattice|3|{\"n\":10}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\"}|5"
  "wave_auto_riemann_second|sound_wave|1|{\"n\":100}|{\"method\":\"godunov\",\"reconstruction\":\"second\",\"interpolation\":\"auto\",\"interfacePressure\":\"riemann\"}|0.2"
  "lattice2d_second|perturbed_lattice|2|{\"n\":16}|{\"method\":\"godunov\",\"reconstruction\":\"second\",\"interpolation\":\"auto\"}|10"
  "lattice3d_second|perturbed_lattice|3|{\"n\":10}|{\"method\":\"godunov\",\"reconstruction\":\"second\",\"interpolation\":\"auto\"}|5"
)
specs_long=(
  "wave1600_auto_riemann|sound_wave|1|{\"n\":1600}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\",\"interfacePressure\":\"riemann\"}|0.13"
  "plate2d_n10_vf005|plate|2|{\"n_thickness\":10,\"vf\":0.05}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\",\"interfacePressure\":\"riemann\"}|0.0024"
  "strip3d_n10|plate|3|{\"n_thickness\":10}|{\"method\":\"godunov\",\"reconstruction\":\"first\",\"interpolation\":\"auto\",\"interfacePressure\":\"riemann\"}|0.0024"
)
if [ "$set" = long ]; then specs=("${specs_long[@]}"); else specs=("${specs_short[@]}"); fi

passed=0 failed=0
check() {  # name, command...
  local name="$1"; shift
  if "$@" > "$out/$name.cmp" 2>&1; then
    passed=$((passed + 1)); echo "ok    $name  $(tail -1 "$out/$name.cmp" | sed 's/^ *//')"
  else
    failed=$((failed + 1)); echo "DIFF  $name"; sed 's/^/      /' "$out/$name.cmp" | head -20
  fi
}
run() {  # build, spec, dir, threads
  rm -rf "$3"
  "$1/server/gsphd" run "$2" -o "$3" --threads "$4" > "$3.log" 2>&1 || { echo "run failed: $1 $2 ($3.log)"; cat "$3.log"; return 1; }
}
for s in "${specs[@]}"; do
  IFS='|' read -r name scene dim params scheme tend <<< "$s"
  spec="$out/specs/$name.json"
  printf '{"scene":"%s","dimension":%s,"sceneParameters":%s,"scheme":%s,"tEnd":%s}\n' \
    "$scene" "$dim" "$params" "$scheme" "$tend" > "$spec"
  run "$base" "$spec" "$out/base_$name" 1 && run "$new" "$spec" "$out/new_$name" 1 && run "$new" "$spec" "$out/new2_$name" 2 || {
    failed=$((failed + 1)); echo "FAIL  $name (run)"; continue; }
  steps="$(grep -o 'completed [0-9]* steps' "$out/new_$name.log")"
  check "$name ($steps)" /usr/bin/python3 "$here/compare_h5.py" "$out/base_$name" "$out/new_$name" --rtol "$rtol"
  check "$name threads 1 vs 2" /usr/bin/python3 "$here/compare_h5.py" "$out/new_$name" "$out/new2_$name"
done

if [ "$set" = short ] && [ "$table" = 1 ]; then
  for b in base new; do
    dir="$base"; [ $b = new ] && dir="$new"
    "$dir/tools/gsph-stability" table --nk 24 --out "$out/table_$b" --prefix table > "$out/table_$b.txt" 2>&1
  done
  for b in base new; do grep -v "\"seconds\"" "$out/table_$b/table.json" > "$out/table_$b.json"; done
  check "stability table (csv)" diff "$out/table_base/table.csv" "$out/table_new/table.csv"
  check "stability table (json, timing aside)" diff "$out/table_base.json" "$out/table_new.json"
fi
echo "results in $out"
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
