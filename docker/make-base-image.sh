#!/usr/bin/env bash
# Creates the local base image debian:bookworm-slim with mmdebstrap where no registry is reachable.
# Like the official slim image: minbase, merged /usr set up directly (no usrmerge, hence no perl),
# no man pages, docs (but copyrights), info or locales, and apt removing downloaded packages.
# Usage: docker/make-base-image.sh [TAG]   (default debian:bookworm-slim; needs root, mmdebstrap, docker)
set -euo pipefail
tag=${1:-debian:bookworm-slim}
docker=${DOCKER:-docker}
mmdebstrap --variant=minbase \
  --hook-dir=/usr/share/mmdebstrap/hooks/merged-usr \
  --dpkgopt='path-exclude=/usr/share/man/*' \
  --dpkgopt='path-exclude=/usr/share/info/*' \
  --dpkgopt='path-exclude=/usr/share/doc/*' \
  --dpkgopt='path-include=/usr/share/doc/*/copyright' \
  --dpkgopt='path-exclude=/usr/share/locale/*' \
  --dpkgopt='path-exclude=/usr/share/lintian/*' \
  --customize-hook='printf "%s\n" "DPkg::Post-Invoke { \"rm -f /var/cache/apt/archives/*.deb /var/cache/apt/*.bin || true\"; };" "Dir::Cache::pkgcache \"\";" "Dir::Cache::srcpkgcache \"\";" > "$1/etc/apt/apt.conf.d/docker-clean"' \
  --customize-hook='rm -f "$1"/var/cache/apt/*.bin' \
  bookworm - | "$docker" import - "$tag"
