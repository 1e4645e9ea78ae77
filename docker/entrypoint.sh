#!/bin/sh
# Starts gsphd on $GSPH_ADDRESS (default 0.0.0.0:50051) with its store in /data.
# A token is required: GSPH_TOKEN, or GSPH_TOKEN_FILE naming a file that holds it.
# Further arguments go to gsphd (e.g. --workers 2 --threads-per-job 4).
set -eu
if [ -z "${GSPH_TOKEN:-}" ] && [ -n "${GSPH_TOKEN_FILE:-}" ]; then
  if [ ! -r "$GSPH_TOKEN_FILE" ]; then
    echo "gsphd-entrypoint: GSPH_TOKEN_FILE=$GSPH_TOKEN_FILE is not readable" >&2
    exit 64
  fi
  GSPH_TOKEN=$(tr -d '\r\n' < "$GSPH_TOKEN_FILE")
  export GSPH_TOKEN
fi
if [ -z "${GSPH_TOKEN:-}" ] && ! printf ' %s' "$@" | grep -q -- ' --token'; then
  echo "gsphd-entrypoint: a token is required: set GSPH_TOKEN (or GSPH_TOKEN_FILE)," \
       "e.g. docker run -e GSPH_TOKEN=\$(openssl rand -hex 16) ..." >&2
  exit 64
fi
case " $* " in
  *" --address"*) echo "gsphd-entrypoint: set the listen address with GSPH_ADDRESS, not --address" >&2; exit 64 ;;
esac
exec gsphd --address "${GSPH_ADDRESS:-0.0.0.0:50051}" --data-dir /data "$@"
