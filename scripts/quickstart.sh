#!/usr/bin/env bash
# The main job, through the service: installs the Debian packages, builds gsphd and gsph
# (Release), starts a local gsphd on 127.0.0.1 with its data directory under out/, submits the
# default scene (1-D sound wave under negative pressure, Godunov SPH with auto interpolation),
# watches it to the end, fetches the HDF5 results, plots the density profile, stops the server.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

BUILD="${GSPH_BUILD_DIR:-build/release}"  # the build directory (default that of scripts/build.sh)

bash scripts/install_deps.sh
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target gsphd gsph

OUT="$ROOT/out/quickstart"
DATA="$OUT/server-data"
RESULTS="$OUT/results"
PLOT="$OUT/density_profile.png"
mkdir -p "$OUT"
rm -rf "$RESULTS"
GSPHD="$(cd "$BUILD" && pwd)/server/gsphd"
GSPH="$(cd "$BUILD" && pwd)/client/gsph"

# Port 0: the server takes a free port and prints it.
"$GSPHD" --address 127.0.0.1:0 --data-dir "$DATA" >"$OUT/gsphd.stdout" 2>"$OUT/gsphd.log" &
SERVER_PID=$!
stop_server() {
  if kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -TERM "$SERVER_PID"
    wait "$SERVER_PID" || true
  fi
}
trap stop_server EXIT

PORT=""
for _ in $(seq 1 100); do
  PORT=$(sed -n 's/^gsphd listening on port \([0-9]*\)$/\1/p' "$OUT/gsphd.stdout" 2>/dev/null || true)
  [ -n "$PORT" ] && break
  kill -0 "$SERVER_PID" 2>/dev/null || { cat "$OUT/gsphd.log"; echo "gsphd did not start" >&2; exit 1; }
  sleep 0.1
done
[ -n "$PORT" ] || { echo "gsphd did not report its port" >&2; exit 1; }
export GSPH_SERVER="127.0.0.1:$PORT"
echo "gsphd running on $GSPH_SERVER (pid $SERVER_PID), data in $DATA"

"$GSPH" health
JOB=$("$GSPH" submit examples/sound_wave.json)
echo "submitted $JOB (examples/sound_wave.json)"
"$GSPH" watch "$JOB"
"$GSPH" fetch "$JOB" -o "$RESULTS"
/usr/bin/python3 scripts/plot_density.py "$RESULTS" "$PLOT"

stop_server
trap - EXIT
echo
echo "results (HDF5 snapshots + XDMF for ParaView): $RESULTS"
echo "density profile plot:                         $PLOT"
echo "server log:                                   $OUT/gsphd.log"
