#!/usr/bin/env bash
# Installs the Debian 12 packages gsph builds and runs with (as root); a no-op when present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libhdf5-dev libspdlog-dev libcli11-dev libsqlite3-dev libhwy-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
  clang-14 libclang-rt-14-dev
  python3-numpy python3-h5py python3-matplotlib python3-grpcio python3-protobuf
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
