# gsph server image: gsphd (job server) and gsph (client, also the health check).
# Build from the repository root:  docker build -f docker/Dockerfile -t gsph:latest .
# Run:  docker run -d -e GSPH_TOKEN=... -p 50051:50051 -v gsph-data:/data gsph:latest
# Every run needs a token (GSPH_TOKEN or --token); jobs, results and checkpoints live in /data.

# --- builder: the -dev packages, a Release build of the service, its unit tests -------------
FROM debian:bookworm-slim AS builder
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      g++ make cmake \
      libeigen3-dev libhdf5-dev libspdlog-dev libcli11-dev libsqlite3-dev libhwy-dev \
      libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler libssl-dev \
      libgtest-dev libgmock-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# No MPI in the image: gsphd runs its jobs itself; gsph-mpi-worker is not shipped (docs/scaling.md).
# Only what the image ships (gsphd, gsph) and the unit tests of the engine, server and client
# (those of the three test binaries that the tree defines).
ARG JOBS=2
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DGSPH_BUILD_BENCH=OFF -DGSPH_MPI=OFF \
 && tests=$(cmake --build /build --target help | sed -n 's/^\.\.\. \(gsph_\(core\|server\|client\)_tests\)$/\1/p') \
 && echo "unit test binaries: ${tests}" \
 && nice -n 10 cmake --build /build -j"${JOBS}" --target gsphd gsph ${tests} \
 && cd /build \
 && OMP_NUM_THREADS=2 ctest -L unit -R "^($(echo ${tests} | tr ' ' '|'))\." --output-on-failure -j"${JOBS}" \
 && strip /build/server/gsphd /build/client/gsph

# --- runtime: runtime libraries, the two binaries, a non-root user --------------------------
FROM debian:bookworm-slim
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libhdf5-103-1 libspdlog1.10 libsqlite3-0 libgomp1 libhwy1 \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --no-create-home --shell /usr/sbin/nologin gsph \
 && install -d -o gsph -g gsph -m 0750 /data
COPY --from=builder /build/server/gsphd /build/client/gsph /usr/local/bin/
COPY docker/entrypoint.sh /usr/local/bin/gsphd-entrypoint
# Fail the build, not the first start, if a shared library is missing.
RUN ! ldd /usr/local/bin/gsphd /usr/local/bin/gsph | grep 'not found' \
 && gsphd --help >/dev/null && gsph --help >/dev/null

USER gsph
WORKDIR /data
VOLUME /data
ENV GSPH_ADDRESS=0.0.0.0:50051
EXPOSE 50051
# grpc.health.v1 Check on the port the server listens on (it needs no token); with TLS set
# GSPH_HEALTH_CA_CERT to the CA of a server certificate that names 127.0.0.1.
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD gsph --server "127.0.0.1:${GSPH_ADDRESS##*:}" ${GSPH_HEALTH_CA_CERT:+--ca-cert "$GSPH_HEALTH_CA_CERT"} \
      --timeout 3 health
ENTRYPOINT ["/usr/local/bin/gsphd-entrypoint"]
