#!/usr/bin/env bash
# Container test: builds docker/Dockerfile, runs gsphd in it on a free loopback port with a token,
# drives it with the host's gsph client (health, token refusal, submit the default scene, watch,
# status, fetch and compare with the files in the volume), restarts the container and replaces it
# by a new one on the same volume, and checks the job and its files are still there.
#
# It installs Debian's docker.io (and mmdebstrap, for the base image) when missing, starts
# dockerd without bridge networking when none is running (and stops it at the end), creates
# debian:bookworm-slim locally when missing (docker/make-base-image.sh) and uses host networking
# only. Everything it started is removed at the end; the base image and the layer cache stay.
#
# Usage: tests/docker/docker_test.sh [--client PATH] [--source REV] [--keep-image] [--summary LOG]
#   --client PATH  the host's gsph (default: $GSPH_CLIENT, else build/release/client/gsph)
#   --source REV   build the image from git revision REV (git archive), not the working tree
#   --image TAG    test the existing image TAG instead of building one (it is kept)
#   --keep-image   keep the image gsph:docker-test
#   --summary LOG  write the full output to LOG and print only the closing result line
# Exit codes: 0 passed, 1 failed, 77 skipped (no Docker daemon can run here). The last line is
# "docker test: passed (...)", "docker test: skipped (REASON)" or "docker test: FAILED (REASON)".
set -euo pipefail

readonly SKIP=77
root=$(cd "$(dirname "$0")/../.." && pwd)
client=${GSPH_CLIENT:-$root/build/release/client/gsph}
keep_image=0
source_rev=""
image=""
summary=""
while [ $# -gt 0 ]; do
  case "$1" in
    --client) client=$2; shift 2 ;;
    --keep-image) keep_image=1; shift ;;
    --source) source_rev=$2; shift 2 ;;
    --image) image=$2; keep_image=1; shift 2 ;;
    --summary) summary=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1' "$0"; exit 0 ;;
    *) echo "docker_test: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done

exec 3>&1  # the result line always goes here
if [ -n "$summary" ]; then
  mkdir -p "$(dirname "$summary")"
  exec >"$summary" 2>&1
fi

tag=${image:-gsph:docker-test}
name=gsph-docker-test-$$
volume=gsph-docker-test-$$
work=$(mktemp -d /tmp/gsph-docker-test.XXXXXX)
dockerd_pid=""
containers=()
result=""

log() { echo "docker_test: $*"; }
skip() { result="skipped ($*)"; exit "$SKIP"; }
fail() { result="FAILED ($*${summary:+; log in $summary})"; exit 1; }

cleanup() {
  local rc=$?
  set +e
  if [ -n "${docker:-}" ] && "$docker" info >/dev/null 2>&1; then
    for c in ${containers[@]+"${containers[@]}"}; do "$docker" rm -f "$c" >/dev/null 2>&1; done
    "$docker" volume rm -f "$volume" >/dev/null 2>&1
    [ "$keep_image" = 1 ] || "$docker" rmi "$tag" >/dev/null 2>&1
  fi
  if [ -n "$dockerd_pid" ]; then
    log "stopping the dockerd it started (pid $dockerd_pid)"
    kill -TERM "$dockerd_pid" 2>/dev/null
    for _ in $(seq 1 60); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 0.5; done
    kill -0 "$dockerd_pid" 2>/dev/null && kill -KILL "$dockerd_pid" 2>/dev/null
  fi
  rm -rf "$work"
  [ -n "$result" ] || result="FAILED (exit $rc${summary:+; log in $summary})"
  [ -z "$summary" ] || echo "docker test: $result"
  echo "docker test: $result" >&3
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

[ -x "$client" ] || fail "no gsph client at $client (build it, or pass --client PATH)"

# --- Docker: package, daemon, base image ---------------------------------------------------
apt_install() {
  [ "$(id -u)" = 0 ] || skip "$* not installed and not root, cannot install it"
  log "installing $*"
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 -qq update >"$work/apt.log" 2>&1 &&
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 -y -qq --no-install-recommends \
      install "$@" >>"$work/apt.log" 2>&1 ||
    skip "cannot install $*: $(tail -n 1 "$work/apt.log")"
}
# Debian's CLI matches Debian's daemon; another docker earlier on PATH may not.
[ -x /usr/sbin/dockerd ] || apt_install docker.io
docker=/usr/bin/docker
[ -x "$docker" ] || docker=$(command -v docker) || skip "docker.io is installed but no docker CLI found"
export DOCKER_BUILDKIT=0  # the classic builder: no buildx plugin, no frontend image to pull

if ! "$docker" info >/dev/null 2>&1; then
  [ "$(id -u)" = 0 ] || skip "no Docker daemon running and not root, cannot start one"
  log "starting dockerd (no bridge, no iptables)"
  setsid dockerd --bridge=none --iptables=false --ip6tables=false --ip-forward=false \
    >"$work/dockerd.log" 2>&1 </dev/null &
  dockerd_pid=$!
  for _ in $(seq 1 120); do
    "$docker" info >/dev/null 2>&1 && break
    if ! kill -0 "$dockerd_pid" 2>/dev/null; then
      dockerd_pid=""
      tail -n 20 "$work/dockerd.log"
      reason=$(grep -E 'level=(fatal|error)|failed' "$work/dockerd.log" | tail -n 1 | cut -c1-300)
      skip "the Docker daemon cannot start on this machine: ${reason:-dockerd exited}"
    fi
    sleep 0.5
  done
  "$docker" info >/dev/null 2>&1 || skip "the Docker daemon did not answer within 60 s: $(tail -n 1 "$work/dockerd.log" | cut -c1-300)"
fi

if ! "$docker" image inspect debian:bookworm-slim >/dev/null 2>&1; then
  command -v mmdebstrap >/dev/null || apt_install mmdebstrap
  log "creating debian:bookworm-slim with mmdebstrap (a few minutes)"
  DOCKER=$docker nice "$root/docker/make-base-image.sh" debian:bookworm-slim >"$work/base.log" 2>&1 ||
    skip "cannot create the base image debian:bookworm-slim: $(tail -n 1 "$work/base.log" | cut -c1-300)"
fi
# Can this kernel run a container at all (namespaces, overlayfs)?
probe=$("$docker" run --rm --network host debian:bookworm-slim echo ok 2>&1) ||
  skip "the Docker daemon runs but cannot start containers here: $(echo "$probe" | tail -n 1 | cut -c1-300)"

# --- Build ---------------------------------------------------------------------------------
build_image() {  # from the working tree, or from git revision $source_rev
  local context=$root
  if [ -n "$source_rev" ]; then
    context=$work/src
    mkdir -p "$context"
    git -C "$root" archive --format=tar "$source_rev" | tar -x -C "$context" || fail "git archive $source_rev failed"
  fi
  log "building $tag from ${source_rev:-the working tree} (docker/Dockerfile)"
  if ! nice "$docker" build --network host --force-rm -f "$context/docker/Dockerfile" -t "$tag" \
        --build-arg JOBS="$(nproc)" "$context" >"$work/build.log" 2>&1; then
    tail -n 60 "$work/build.log" >&2
    fail "docker build failed"
  fi
}
t0=$(date +%s)
if [ -n "$image" ]; then
  "$docker" image inspect "$tag" >/dev/null 2>&1 || fail "no image $tag"
  log "testing the existing image $tag"
else
  build_image
fi
t1=$(date +%s)
size=$("$docker" image inspect -f '{{.Size}}' "$tag")
log "image ${image:+$image }built in $((t1 - t0)) s; runtime image size $size bytes ($((size / 1000000)) MB)"

# Image metadata the deployment relies on.
cfg=$("$docker" image inspect -f '{{.Config.User}}|{{json .Config.ExposedPorts}}|{{json .Config.Volumes}}|{{json .Config.Healthcheck.Test}}' "$tag")
case "$cfg" in
  gsph\|*'"50051/tcp"'*'"/data"'*health*) ;;
  *) fail "image config is not user gsph / EXPOSE 50051 / VOLUME /data / health check: $cfg" ;;
esac
[ "$("$docker" run --rm --network host --entrypoint id "$tag" -u)" != 0 ] || fail "the image runs as root"

# --- Run -----------------------------------------------------------------------------------
free_port() {
  if [ -x /usr/bin/python3 ]; then
    /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
  else
    local p
    for _ in $(seq 1 100); do
      p=$((20000 + RANDOM % 40000))
      (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
    done
    return 1
  fi
}
port=$(free_port) || fail "no free loopback port"
token=$(head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n')
export GSPH_SERVER=127.0.0.1:$port GSPH_TOKEN=$token

# Without a token the container refuses to start, with a clear message.
if out=$("$docker" run --rm --network host -e GSPH_ADDRESS="$GSPH_SERVER" "$tag" 2>&1); then
  fail "the container started without a token"
fi
echo "$out" | grep -q "token is required" || fail "no clear message without a token: $out"

start_server() {  # NAME: a container on the test volume, healthy within 60 s
  containers+=("$1")
  "$docker" run -d --name "$1" --network host -v "$volume:/data" \
    -e GSPH_TOKEN="$token" -e GSPH_ADDRESS="$GSPH_SERVER" \
    --health-interval 1s --health-start-period 30s "$tag" --workers 1 --threads-per-job 1 >/dev/null
  wait_healthy "$1"
}
wait_healthy() {  # the image's own HEALTHCHECK (gsph health inside the container)
  local s=""
  for _ in $(seq 1 120); do
    s=$("$docker" inspect -f '{{.State.Health.Status}} {{.State.Running}}' "$1")
    case "$s" in healthy*) return 0 ;; *false) break ;; esac
    sleep 0.5
  done
  "$docker" logs "$1" 2>&1 | tail -n 20 >&2
  fail "container $1 not healthy ($s)"
}

log "starting the server on $GSPH_SERVER"
start_server "$name"
[ "$("$client" health)" = SERVING ] || fail "host client: health is not SERVING"

# The token is enforced: a call without it is rejected (exit 3), one with a wrong one too.
rc=0; GSPH_TOKEN="" "$client" list >/dev/null 2>"$work/err" || rc=$?
[ "$rc" = 3 ] || fail "list without a token: exit $rc, expected 3 (rejected): $(cat "$work/err")"
rc=0; "$client" --token wrong list >/dev/null 2>"$work/err" || rc=$?
[ "$rc" = 3 ] || fail "list with a wrong token: exit $rc, expected 3 (rejected)"

# The default scene (README: the 1-D sound wave under negative pressure, its defaults).
job=$("$client" submit --scene sound_wave) || fail "submit failed"
[ -n "$job" ] || fail "submit printed no job id"
log "submitted job $job; watching"
"$client" watch "$job" >"$work/watch.log" 2>&1 || { cat "$work/watch.log" >&2; fail "watch: job did not succeed"; }
grep -q "SUCCEEDED" "$work/watch.log" || fail "watch did not report SUCCEEDED"
"$client" status --json "$job" | grep -q '"state": *"JOB_STATE_SUCCEEDED"' || fail "status is not SUCCEEDED"

# Fetch, and compare every file byte for byte with the copy in the volume.
fetch_and_compare() {  # DIR
  "$client" fetch "$job" -o "$1" >"$work/fetch.log" || fail "fetch failed"
  local files
  files=$(cd "$1" && ls)
  [ -n "$files" ] || fail "fetch wrote no files"
  echo "$files" | grep -q '\.h5$' || fail "no HDF5 file among the results: $files"
  local h5
  h5=$(cd "$1" && ls -- *.h5 | head -n 1)
  [ "$(head -c 8 "$1/$h5" | od -An -tx1 | tr -d ' \n')" = 894844460d0a1a0a ] || fail "$h5 is not HDF5"
  (cd "$1" && sha256sum -- $files) | sort >"$1.sums"
  "$docker" exec -w "/data/jobs/$job" "$(last_container)" sha256sum -- $files | sort >"$1.volume.sums" ||
    fail "result files not found in the volume under /data/jobs/$job"
  diff "$1.sums" "$1.volume.sums" >&2 || fail "fetched files differ from the volume's"
}
last_container() { echo "${containers[${#containers[@]}-1]}"; }
fetch_and_compare "$work/fetch1"
log "fetched $(wc -l <"$work/fetch1.sums") files, identical to the volume's"

job_listed() {  # the job is listed as SUCCEEDED
  "$client" list --json | grep "\"$job\"" | grep -q '"JOB_STATE_SUCCEEDED"'
}

# Restart the same container, then replace it by a new one on the same volume.
log "restarting the container"
"$docker" restart -t 30 "$name" >/dev/null
wait_healthy "$name"
job_listed || fail "job $job not listed as SUCCEEDED after a restart"
log "replacing the container by a new one on volume $volume"
"$docker" rm -f "$name" >/dev/null
start_server "$name-2"
job_listed || fail "job $job not listed as SUCCEEDED in a new container on the same volume"
fetch_and_compare "$work/fetch2"
diff "$work/fetch1.sums" "$work/fetch2.sums" >&2 || fail "results changed across the restart"

result="passed (image build $((t1 - t0)) s, runtime image $((size / 1000000)) MB)"
