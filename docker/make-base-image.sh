#!/usr/bin/env bash
# Creates the local base image debian:bookworm-slim with mmdebstrap where no registry is reachable.
# Like the official slim image: minbase variant, no man pages, docs (but copyrights), info or locales.
# Usage: docker/make-base-image.sh [TAG]   (default debian:bookworm-slim; needs root, mmdebstrap, docker)
set -euo pipefail
tag=${1:-debian:bookworm-slim}
docker=${DOCKER:-docker}
mmdebstrap --variant=minbase \
  --dpkgopt='path-exclude=/usr/share/man/*' \
  --dpkgopt='path-exclude=/usr/share/info/*' \
  --dpkgopt='path-exclude=/usr/share/doc/*' \
  --dpkgopt='path-include=/usr/share/doc/*/copyright' \
  --dpkgopt='path-exclude=/usr/share/locale/*' \
  --dpkgopt='path-exclude=/usr/share/lintian/*' \
  bookworm - | "$docker" import - "$tag"
