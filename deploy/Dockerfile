# pumatune: one image for the coordinator, the worker and the CLI.
#   docker build -f deploy/Dockerfile -t pumatune:local .        (from the repository root)
# FROM names Debian's own image; where no registry is reachable, deploy/build-base-image.sh makes
# a local image under the same tag by debootstrap.
ARG BASE_IMAGE=debian:bookworm-slim

# ---- build: Debian's toolchain and -dev packages (deploy/deps.sh --build), a Release build ----
FROM ${BASE_IMAGE} AS build
# The dependency script alone first, so that the apt layer stays cached while the sources change.
COPY deploy/deps.sh /src/deploy/deps.sh
RUN bash /src/deploy/deps.sh --build && rm -rf /var/lib/apt/lists/*
# The sources by folder, so that changes under deploy/ keep the compile layer cached (a new
# top-level folder of the build goes here too).
COPY CMakeLists.txt /src/
COPY proto /src/proto
COPY worker /src/worker
COPY server /src/server
COPY client /src/client
COPY tests /src/tests
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release >/dev/null \
 && cmake --build /build -j"$(nproc)" --target pumatune-coordinator pumatune-worker pumatune \
 && mkdir -p /out \
 && cp /build/server/service/pumatune-coordinator /build/worker/pumatune-worker \
       /build/client/pumatune /out/ \
 && strip /out/*

# ---- runtime: the three binaries and the shared libraries they link ----
FROM ${BASE_IMAGE}
# gRPC++ 1.51 pulls libgrpc29, c-ares, re2 and OpenSSL; prometheus-cpp's pull library pulls
# civetweb (the metrics endpoint and the dashboard's server); sqlite3 is the shell for looking into the coordinator's history
# file; gnuplot-nox draws the figures of `pumatune report`.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libabsl20220623 libsqlite3-0 libprometheus-cpp-core1.0 \
      libprometheus-cpp-pull1.0 libcivetweb1 sqlite3 gnuplot-nox >/dev/null \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid 10001 pumatune \
 && useradd --system --uid 10001 --gid pumatune --home-dir /var/lib/pumatune \
      --shell /usr/sbin/nologin pumatune \
 && mkdir -p /var/lib/pumatune && chown pumatune:pumatune /var/lib/pumatune
COPY --from=build /out/ /usr/local/bin/
COPY deploy/docker-entrypoint.sh /usr/local/bin/pumatune-entrypoint
# Fails the build if a shared library is missing.
RUN chmod 0755 /usr/local/bin/pumatune-entrypoint \
 && ! ldd /usr/local/bin/pumatune-coordinator /usr/local/bin/pumatune-worker \
          /usr/local/bin/pumatune | grep 'not found' \
 && pumatune --version && pumatune-worker --version && gnuplot --version

# The coordinator's history (SQLite, WAL) goes to /var/lib/pumatune: mount a volume there
# (compose mounts a named one; `docker run -v pumatune-data:/var/lib/pumatune ...`). No VOLUME
# line, so that workers and CLI containers leave no anonymous volumes behind.
# GRPC_DNS_RESOLVER=native: glibc's resolver; gRPC's c-ares one fails on swarm service names.
ENV PUMATUNE_DB=/var/lib/pumatune/pumatune.db \
    PUMATUNE_LISTEN=0.0.0.0:50051 \
    PUMATUNE_WORKER_LISTEN=0.0.0.0:50052 \
    GRPC_DNS_RESOLVER=native
WORKDIR /var/lib/pumatune
USER pumatune:pumatune
# 50051: clients (Coordinator service); 50052: workers (WorkerPool service); 9464: Prometheus
# metrics and 8080: the web dashboard, where PUMATUNE_METRICS_LISTEN and PUMATUNE_HTTP_LISTEN
# serve them (compose does).
EXPOSE 50051 50052 9464 8080
ENTRYPOINT ["pumatune-entrypoint"]
CMD ["coordinator"]
