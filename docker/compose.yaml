# gsphd as a service: jobs, results and checkpoints in the named volume gsph-data.
#   export GSPH_TOKEN=$(openssl rand -hex 16)
#   docker compose -f docker/compose.yaml up -d --build      (or docker-compose -f ...)
#   GSPH_SERVER=127.0.0.1:50051 gsph health
# Host networking: the server listens on GSPH_ADDRESS of the host (default loopback only;
# GSPH_ADDRESS=0.0.0.0:50051 serves other machines, token required; add TLS for untrusted networks).
services:
  gsphd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      network: host
    image: gsph:latest
    network_mode: host
    environment:
      GSPH_TOKEN: ${GSPH_TOKEN:?set GSPH_TOKEN to the token clients must send}
      GSPH_ADDRESS: ${GSPH_ADDRESS:-127.0.0.1:50051}
    command: ["--workers", "${GSPH_WORKERS:-1}", "--threads-per-job", "${GSPH_THREADS_PER_JOB:-2}"]
    volumes:
      - gsph-data:/data
    restart: unless-stopped
    stop_grace_period: 60s  # running jobs are checkpointed on SIGTERM
volumes:
  gsph-data:
