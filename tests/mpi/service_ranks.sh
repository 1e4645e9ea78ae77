#!/usr/bin/env bash
# Multi-rank jobs through gsphd (docs/service.md, "Multi-rank jobs"): a gsphd on 127.0.0.1 (port 0)
# with the given mpirun runs JobSpec.ranks = 2 jobs of the 2-D plate (n = 6) as gsph-mpi-worker
# under mpirun; each case compares with an independent run or checks the processes directly.
#   tests/mpi/service_ranks.sh BUILD MPIEXEC CASE
# CASE identity: SUCCEEDED, progress events seen, snapshots bit-identical to `gsphd run` of the same
#                spec with ranks = 1 (compare_h5.py: every dataset and attribute); `gsphd run` of the
#                ranks = 2 spec too.
#      interrupt: gsphd stopped mid-run (SIGTERM): the ranks stop with a checkpoint, none is left, the
#                restarted gsphd resumes the job (resumes 1); then kill -9 of rank 1 -> FAILED within
#                30 s naming rank 1 and signal 9, snapshots and checkpoint kept; `gsph resume` ->
#                SUCCEEDED (resumes 2), the same files as the uninterrupted run.
#      health:   the run health of the first-order cubic sound wave at P0 = -0.5 (1-D, N = 100, to
#                t = 8: the noise grows past 100x, the clumps collide and pairs take the linear
#                V, briefly from t = 2.34, in the samples both watches took from t = 5.8) on 2 ranks
#                equals that of ranks = 1 at every step both sampled (a progress event every step;
#                at least 3 in common), to 1e-12 relative, the count of negative-V pairs exactly;
#                so do those of a two-layer plate (n_thickness 2, gradient_correction 2), whose 50
#                particles all drop their gradient order.
#      unstable: the same wave with stop_on_instability on 2 ranks -> FAILED before t = 3 naming the
#                noise threshold, the last progress and a last snapshot of the step it stopped at,
#                no checkpoint, no rank left; the health warning and verdict as on one process.
#      cancel:   CANCELLED, mpirun's process group and the ranks gone, first snapshot kept.
#      refuse:   ranks 0 and 257 -> INVALID_ARGUMENT naming ranks and [1, 256]; ranks 2 with no
#                mpirun -> FAILED_PRECONDITION naming ranks (the codes as gsphd logs them: 3, 9).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1" mpiexec="$2" case="$3"
out="$build/tests/mpi/service_$case"
rm -rf "$out"; mkdir -p "$out"
gsphd="$build/server/gsphd" gsph="$build/client/gsph"
# gsphd itself must give mpirun the run-as-root permission (as root): none from here.
unset OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM
fail() { echo "FAIL: $*"; echo "--- gsphd log"; tail -40 "$out/gsphd.log" 2>/dev/null; exit 1; }
json() { /usr/bin/python3 -c 'import json,sys; d=json.loads(sys.stdin.readline() or "{}"); print(d.get(sys.argv[1], ""))' "$1"; }
spec() {  # tEnd outputInterval ranks
  printf '{"scene":"plate","dimension":2,"sceneParameters":{"n_thickness":6},"scheme":{"method":"godunov","interpolation":"auto"},"tEnd":%s,"outputInterval":%s,"ranks":%s}\n' "$1" "$2" "$3"
}
wave() {  # tEnd ranks stop_on_instability: the tensile-unstable wave of tests/server/health_test.cpp
  printf '{"scene":"sound_wave","sceneParameters":{"n":100},"scheme":{"method":"godunov","interpolation":"cubic","reconstruction":"first","allowUnstable":true},"tEnd":%s,"outputInterval":0.5,"ranks":%s,"stopOnInstability":%s}\n' "$1" "$2" "$3"
}
server=""
progress_period=0.1
start_gsphd() {  # mpirun, extra gsphd options
  # One OpenMP thread: the set-up's solid table on the RPC thread is slow with idle threads spinning
  # beside other work on a small machine.
  local mpirun="$1"; shift
  OMP_NUM_THREADS=1 "$gsphd" --address 127.0.0.1:0 --data-dir "$out/data" --mpirun "$mpirun" \
    --mpi-args "--oversubscribe --bind-to none --mca mpi_yield_when_idle 1" \
    --checkpoint-interval 0.3 --progress-period "$progress_period" "$@" > "$out/gsphd.log" 2>&1 &
  gsphd_pid=$!
  for _ in $(seq 100); do
    port=$(sed -n 's/^gsphd listening on port \([0-9]*\)$/\1/p' "$out/gsphd.log")
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || fail "gsphd did not start"
  server="127.0.0.1:$port"
}
stop_gsphd() { kill -TERM "$gsphd_pid" 2>/dev/null; wait "$gsphd_pid" 2>/dev/null; }
trap stop_gsphd EXIT
cli() { "$gsph" -s "$server" "$@"; }
state() { cli status "$1" --json | json state | sed 's/^JOB_STATE_//'; }
wait_state() {  # job, state, seconds
  for _ in $(seq $((${3} * 10))); do
    [ "$(state "$1")" = "$2" ] && return 0
    sleep 0.1
  done
  return 1
}
wait_ranks() {  # job: the log line naming the ranks' PIDs -> "P0 P1"
  for _ in $(seq 300); do
    line=$(grep "$1: ranks running, PIDs by rank" "$out/gsphd.log" | tail -1)
    [ -n "$line" ] && { sed 's/.*{0: \([0-9]*\), 1: \([0-9]*\)}.*/\1 \2/' <<< "$line"; return 0; }
    sleep 0.1
  done
  return 1
}
gone() {  # pid: true once it ended (a rank may take a moment after mpirun: 5 s)
  for _ in $(seq 50); do
    kill -0 "$1" 2>/dev/null || return 0
    [ "$(ps -o stat= -p "$1" 2>/dev/null | cut -c1)" = Z ] && return 0
    sleep 0.1
  done
  return 1
}
reference() {  # spec file, dir: the same spec in one process
  "$gsphd" run "$1" -o "$2" --threads 1 > "$2.log" 2>&1 || { cat "$2.log"; fail "gsphd run $1"; }
}
compare() {  # dir a, dir b
  /usr/bin/python3 "$here/../golden/compare_h5.py" "$1" "$2" > "$out/compare.txt" 2>&1
  local same=$?
  cat "$out/compare.txt"
  [ $same = 0 ] || fail "$2 differs from $1"
}

case "$case" in
identity)
  spec 0.0013 0 2 > "$out/spec2.json"; spec 0.0013 0 1 > "$out/spec1.json"
  start_gsphd "$mpiexec"
  if [ "$(id -u)" = 0 ]; then grep -q "running as root: mpirun .* OMPI_ALLOW_RUN_AS_ROOT=1" "$out/gsphd.log" || fail "no root note in the log"; fi
  job=$(cli submit "$out/spec2.json" --json | json id)
  [ -n "$job" ] || fail "submit"
  # The same job on one process, queued behind it (one worker) and watched from the queue: a watch
  # that attaches after a job's end sees only its final state, and this one runs in a fraction of
  # a second (its diagnostics are compared below).
  one=$(cli submit "$out/spec1.json" --json | json id)
  [ -n "$one" ] || fail "submit"
  timeout 120 "$gsph" -s "$server" watch "$one" --json > "$out/watch1.jsonl" &
  watch_one=$!
  timeout 120 "$gsph" -s "$server" watch "$job" --json > "$out/watch.jsonl"
  [ "$(state "$job")" = SUCCEEDED ] || fail "job $job is $(state "$job")"
  cli status "$job" | grep -q " 2 ranks" || fail "gsph status does not show the ranks"
  progress=$(grep -c '"progress"' "$out/watch.jsonl")
  [ "$progress" -ge 1 ] || fail "no progress event"
  grep '"progress"' "$out/watch.jsonl" | tail -1 | grep -q '"step":"51"' || fail "the last progress event is not step 51"
  reference "$out/spec1.json" "$out/single"
  compare "$out/single" "$out/data/jobs/$job"
  # The diagnostics of the last step, reduced over the ranks, against the same job on one process:
  # extrema exactly (the owned particles are the same bit for bit), sums to round-off.
  wait "$watch_one"
  /usr/bin/python3 - "$out/watch1.jsonl" "$out/watch.jsonl" <<'PY' || fail "diagnostics differ from one process"
import json, sys
def last(path):
    return [json.loads(l)["progress"] for l in open(path) if '"progress"' in l][-1]
a, b = last(sys.argv[1]), last(sys.argv[2])
assert a["step"] == b["step"] == "51", (a["step"], b["step"])
da, db = a["diagnostics"], b["diagnostics"]
for k in ("min_density", "max_density", "max_acceleration", "min_pair_distance_over_dx"):
    assert da[k] == db[k], (k, da[k], db[k])
for k in ("total_mass", "kinetic_energy"):
    assert abs(da[k] - db[k]) <= 1e-12 * abs(da[k]), (k, da[k], db[k])
scale = max(abs(x) for x in da["momentum"])
for x, y in zip(da["momentum"], db["momentum"]):
    assert abs(x - y) <= 1e-12 * scale, ("momentum", da["momentum"], db["momentum"])
# The health of the last step (a solid: the bonds too), sampled at rank 0 on the gathered set.
ha, hb = a["health"], b["health"]
assert ha["step"] == hb["step"] == "51", (ha, hb)
assert ha.get("has_bonds") and hb.get("has_bonds"), (ha, hb)
for k in ("noise_growth", "density_noise", "initial_density_noise", "max_bond_stretch", "min_pair_distance_over_dx"):
    x, y = ha.get(k, 0.0), hb.get(k, 0.0)  # (proto JSON leaves zeros out: the plate starts without noise)
    assert abs(x - y) <= 1e-12 * abs(x), (k, x, y)
print("diagnostics and health of step 51 on 2 ranks match one process")
PY
  "$gsphd" --mpirun "$mpiexec" --mpi-args "--oversubscribe --bind-to none" run "$out/spec2.json" -o "$out/offline" \
    > "$out/offline.log" 2>&1 || { cat "$out/offline.log"; fail "gsphd run of ranks = 2"; }
  grep -q "for 2 ranks" "$out/offline.log" || fail "gsphd run did not start mpirun"
  compare "$out/single" "$out/offline"
  echo "ok: ranks = 2 through gsphd, $progress progress events, bit-identical to ranks = 1"
  ;;
interrupt)
  # Long enough that the resumed run outlasts several checkpoint intervals on a quiet machine too.
  spec 0.1 0.025 2 > "$out/spec2.json"; spec 0.1 0.025 1 > "$out/spec1.json"
  reference "$out/spec1.json" "$out/single" &
  ref=$!
  start_gsphd "$mpiexec"
  job=$(cli submit "$out/spec2.json" --json | json id)
  dir="$out/data/jobs/$job"
  # 1. gsphd stopped mid-run: the ranks stop with a checkpoint, none is left; the next gsphd resumes.
  read -r p0 p1 < <(wait_ranks "$job") || fail "no ranks line for $job"
  sleep 0.3
  stop_gsphd
  for p in "$p0" "$p1"; do gone "$p" || fail "rank PID $p still runs after gsphd stopped"; done
  grep -q "$job: sent SIGTERM" "$out/gsphd.log" || fail "no stop of the ranks in the log"
  [ -f "$dir/checkpoint.h5" ] || fail "no checkpoint after the stop"
  mv "$out/gsphd.log" "$out/gsphd.first.log"
  start_gsphd "$mpiexec"
  read -r p0 p1 < <(wait_ranks "$job") || fail "no ranks line for $job after the restart"
  grep -q "$job: started mpirun .* from .*checkpoint.h5" "$out/gsphd.log" || fail "not resumed from the checkpoint"
  [ "$(cli status "$job" --json | json resumes)" = 1 ] || fail "resumes is not 1 after the restart"
  # 2. kill -9 of rank 1 after the resumed run's first checkpoint: FAILED within 30 s, naming it.
  for _ in $(seq 100); do [ "$dir/checkpoint.h5" -nt "$out/gsphd.first.log" ] && break; sleep 0.1; done
  [ "$dir/checkpoint.h5" -nt "$out/gsphd.first.log" ] || fail "no checkpoint of the resumed run"
  [ "$(state "$job")" = RUNNING ] || fail "job $job is not running: $(state "$job")"
  t0=$(date +%s.%N)
  kill -9 "$p1" || fail "kill -9 $p1"
  wait_state "$job" FAILED 30 || fail "not FAILED within 30 s: $(state "$job")"
  t1=$(date +%s.%N)
  message=$(cli status "$job" --json | json message)
  echo "kill -9 of rank 1 (PID $p1) -> FAILED in $(/usr/bin/python3 -c "print(round($t1 - $t0, 2))") s: $message"
  grep -q "rank 1 " <<< "$message" && grep -q "signal 9" <<< "$message" || fail "message '$message'"
  [ -f "$dir/snapshot_000000.h5" ] || fail "snapshots gone"
  [ -f "$dir/checkpoint.h5" ] || fail "checkpoint gone"
  gone "$p0" || fail "rank 0 (PID $p0) still runs"
  # 3. gsph resume: from that checkpoint to the end, the same files as the uninterrupted run.
  cli resume "$job" > /dev/null || fail "resume"
  wait_state "$job" SUCCEEDED 120 || fail "resumed job is $(state "$job")"
  [ "$(cli status "$job" --json | json resumes)" = 2 ] || fail "resumes is not 2"
  wait "$ref"
  compare "$out/single" "$dir"
  echo "ok: stopped with gsphd and resumed, a killed rank ends it FAILED, resumed again it equals the uninterrupted run"
  ;;
health)
  wave 8 2 false > "$out/wave2.json"; wave 8 1 false > "$out/wave1.json"
  # Two layers: singular quadratic moments, every particle drops to order 1. 78 steps with a
  # snapshot every 6 or 7 (each one sampled by both runs): the watches, which skip progress
  # events when they fall behind, see enough of the same samples (26 steps without snapshots
  # gave 2 in common once).
  for r in 1 2; do
    printf '{"scene":"plate","dimension":2,"sceneParameters":{"n_thickness":2,"gradient_correction":2},"scheme":{"method":"godunov","interpolation":"linear","allowUnstable":true},"tEnd":0.006,"outputInterval":0.0005,"ranks":%s}\n' "$r" > "$out/layers$r.json"
  done
  progress_period=0  # a progress event every step: the two runs sample many of the same steps
  # One job at a time: the one-process jobs (a fraction of a second) wait behind the ranks' job,
  # so that their watches see them from their start.
  start_gsphd "$mpiexec" --workers 1
  watchers=()
  for name in wave2 wave1 layers2 layers1; do
    id=$(cli submit "$out/$name.json" --json | json id)
    [ -n "$id" ] || fail "submit $name"
    echo "$id" > "$out/$name.id"
    timeout 120 "$gsph" -s "$server" watch "$id" --json > "$out/$name.jsonl" &
    watchers+=($!)
  done
  wait "${watchers[@]}"
  for name in wave2 wave1 layers2 layers1; do
    id=$(cat "$out/$name.id")
    [ "$(state "$id")" = SUCCEEDED ] || fail "job $name ($id) is $(state "$id")"
    cli status "$id" --json > "$out/$name.status.json"
  done
  /usr/bin/python3 - "$out" <<'PY' || fail "health differs from one process"
import json, os, sys
out = sys.argv[1]
def samples(name):  # step -> the health sample of that step (every progress event must carry one)
    got, last = {}, None
    for line in open(os.path.join(out, name + ".jsonl")):
        if '"progress"' not in line:
            continue
        p = json.loads(line)["progress"]
        h = p["health"]  # (proto JSON leaves zeros out: step 0, the sample of t = 0)
        assert int(h.get("step", 0)) <= int(p["step"]), (h.get("step"), p["step"])
        got[int(h.get("step", 0))] = h
        last = int(p["step"])
    return got, last
def compare(one, two):  # the samples of the steps both sampled; returns them (of one) and the worst difference
    a, last_a = samples(one)
    b, last_b = samples(two)
    assert last_a == last_b, ("the last step", one, last_a, last_b)
    common = sorted(set(a) & set(b))
    assert len(common) >= 3, ("too few steps sampled by both", one, len(a), len(b), common)
    worst = 0.0
    for step in common:
        ha, hb = a[step], b[step]
        assert ha.get("t", 0) == hb.get("t", 0), (step, ha.get("t"), hb.get("t"))
        for k in ("noise_growth", "density_noise", "initial_density_noise", "max_bond_stretch", "min_pair_distance_over_dx"):
            x, y = ha.get(k, 0.0), hb.get(k, 0.0)
            assert abs(x - y) <= 1e-12 * abs(x), (one, step, k, x, y)
            if x: worst = max(worst, abs(x - y) / abs(x))
        for k in ("has_bonds", "negative_volume_pairs", "gradient_order_drops"):
            assert ha.get(k) == hb.get(k), (one, step, k, ha.get(k), hb.get(k))
    print(f"{one}: health of {len(common)} steps sampled by both (of {len(a)}, {len(b)}) equal to {worst:.1e} relative")
    return [a[s] for s in common]
wave = compare("wave1", "wave2")
growth = max(h["noise_growth"] for h in wave)
assert growth > 100, ("the wave should have gone unstable by t = 2", growth)
negative = max(int(h.get("negative_volume_pairs", "0")) for h in wave)
assert negative > 0, "no step with negative-V pairs sampled by both"
status = {n: json.load(open(os.path.join(out, n + ".status.json"))) for n in ("wave1", "wave2")}
assert all(status[n].get("health_warnings") for n in status), status  # the noise warning on both
assert status["wave2"]["final_verdict"].startswith("SUCCEEDED \u2014 warning: short-wavelength density noise grew"), \
    status["wave2"]["final_verdict"]
layers = compare("layers1", "layers2")
drops = [int(h.get("gradient_order_drops", "0")) for h in layers if int(h.get("step", 0)) > 0]
assert drops and all(d == 50 for d in drops), ("every particle of the two layers drops its order", drops)
assert all(h.get("has_bonds") for h in layers), "the plate's bonds"
print(f"wave: noise growth up to {growth:.4g}, negative-V pairs up to {negative}; two layers: 50 of 50 particles below their order")
PY
  echo "ok: the health on 2 ranks equals that on one process"
  ;;
unstable)
  wave 10 2 true > "$out/wave2.json"
  start_gsphd "$mpiexec"
  job=$(cli submit "$out/wave2.json" --json | json id)
  dir="$out/data/jobs/$job"
  timeout 120 "$gsph" -s "$server" watch "$job" --json > "$out/watch.jsonl"
  [ "$(state "$job")" = FAILED ] || fail "job $job is $(state "$job")"
  cli status "$job" --json > "$out/status.json"
  [ -f "$dir/checkpoint.h5" ] && fail "a checkpoint was left"
  ! pgrep -f "$job" > /dev/null || fail "processes of $job left: $(pgrep -af "$job")"
  /usr/bin/python3 - "$out/watch.jsonl" "$out/status.json" "$dir" <<'PY' || fail "not stopped as one process stops"
import glob, json, os, sys
import h5py
j = json.load(open(sys.argv[2]))
msg, verdict = j["message"], j["final_verdict"]
assert "stop_on_instability" in msg and "health_thresholds.max_noise_growth" in msg, msg
assert verdict.startswith("FAILED \u2014 stopped (stop_on_instability)"), verdict
assert any("tensile instability" in w for w in j.get("health_warnings", [])), j.get("health_warnings")
t, step = j["failure_time"], int(j["failure_step"])
assert 0.5 < t < 3.0, t  # the noise is below 100x until about t = 1 (docs/service.md)
last = [json.loads(l)["progress"] for l in open(sys.argv[1]) if '"progress"' in l][-1]
assert int(last["step"]) == step and int(last["health"]["step"]) == step, (last["step"], step)
assert last["health"]["noise_growth"] > 100, last["health"]
snaps = sorted(glob.glob(os.path.join(sys.argv[3], "snapshot_*.h5")))
with h5py.File(snaps[-1]) as f:
    assert int(f.attrs["step"]) == step, (snaps[-1], f.attrs["step"], step)
print(f"stopped at step {step}, t = {t:.4g}: {msg}")
PY
  echo "ok: stop_on_instability on 2 ranks"
  ;;
cancel)
  spec 0.1 0.05 2 > "$out/spec2.json"
  start_gsphd "$mpiexec"
  job=$(cli submit "$out/spec2.json" --json | json id)
  read -r p0 p1 < <(wait_ranks "$job") || fail "no ranks line for $job"
  pg=$(sed -n "s/.*$job: started mpirun (PID \([0-9]*\).*/\1/p" "$out/gsphd.log")
  [ -n "$pg" ] && pgrep -g "$pg" > /dev/null || fail "no mpirun process group"
  cli cancel "$job" > /dev/null
  wait_state "$job" CANCELLED 30 || fail "not CANCELLED within 30 s: $(state "$job")"
  for p in "$p0" "$p1"; do gone "$p" || fail "rank PID $p still runs"; done
  ! pgrep -g "$pg" > /dev/null || fail "processes left in mpirun's group $pg: $(pgrep -g "$pg")"
  ! pgrep -f "$job" > /dev/null || fail "processes of $job left: $(pgrep -af "$job")"
  [ -f "$out/data/jobs/$job/snapshot_000000.h5" ] || fail "snapshots gone"
  echo "ok: cancelled, no processes left; $(cli status "$job" --json | json message)"
  ;;
refuse)
  start_gsphd /nonexistent/mpirun
  for r in 0 257; do
    spec 0.0013 0 "$r" > "$out/spec.json"
    cli submit "$out/spec.json" > "$out/submit.txt" 2>&1 && fail "ranks $r accepted"
    grep -q "ranks: got $r, allowed range \[1, 256\]" "$out/submit.txt" &&
      grep -q "SubmitJob: 3 ranks: got $r, allowed range" "$out/gsphd.log" ||
      { cat "$out/submit.txt"; fail "ranks $r refusal"; }
  done
  spec 0.0013 0 2 > "$out/spec.json"
  cli submit "$out/spec.json" > "$out/submit.txt" 2>&1 && fail "ranks 2 accepted without mpirun"
  grep -q "ranks: .*mpirun" "$out/submit.txt" && grep -q "SubmitJob: 9 ranks: .*mpirun" "$out/gsphd.log" ||
    { cat "$out/submit.txt"; fail "ranks 2 refusal"; }
  cat "$out/submit.txt"
  echo "ok: ranks 0, 257 and ranks 2 without mpirun refused"
  ;;
*) echo "unknown case $case" >&2; exit 2 ;;
esac
