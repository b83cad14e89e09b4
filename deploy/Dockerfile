# syntax=docker/dockerfile:1
# fourpop image: the fourpopd daemon (entrypoint) and the fourpop CLI (docs/deploy.md).
#   docker build -f deploy/Dockerfile -t fourpop:0.1.0 .
# The build stage uses CI's own scripts, so the image is built exactly as CI builds and tests.
# tests/integration/server_deploy_test.cpp starts build/bin/fourpopd with this file's runtime
# ENV, ENTRYPOINT and CMD and runs its HEALTHCHECK, and checks that the apt list below covers
# every shared library the binaries need: keep those lines in the simple forms it parses.

FROM debian:12 AS build
WORKDIR /src
# Dependencies first, so editing sources does not re-run apt.
COPY scripts/setup-deps.sh scripts/setup-deps.sh
RUN ./scripts/setup-deps.sh
COPY . .
# .git comes along on purpose: CMake's `git describe` puts the code version into every
# outcome's provenance. Tests and benchmarks are CI's job, not the image's.
RUN BUILD_DIR=/src/build ./scripts/build.sh -DFOURPOP_BUILD_TESTS=OFF -DFOURPOP_BUILD_BENCHMARKS=OFF \
 && strip --strip-unneeded build/bin/fourpopd build/bin/fourpop

FROM debian:12-slim AS runtime
# The Debian packages that own the libraries fourpopd and fourpop link directly (readelf -d
# NEEDED); apt brings their own dependencies.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      fonts-dejavu-core \
      libabsl20220623 \
      libcairo2 \
      libfmt9 \
      libgcc-s1 \
      libgomp1 \
      libgrpc++1.51 \
      libgrpc29 \
      libhdf5-103-1 \
      libpng16-16 \
      libprotobuf32 \
      libspdlog1.10 \
      libsqlite3-0 \
      libstdc++6 \
 && rm -rf /var/lib/apt/lists/*
# A fixed UID/GID, so volume ownership and Kubernetes' runAsUser/fsGroup can name it.
RUN groupadd --system --gid 10001 fourpop \
 && useradd --system --uid 10001 --gid 10001 --home-dir /var/lib/fourpop --no-create-home \
      --shell /usr/sbin/nologin fourpop \
 && install -d -o 10001 -g 10001 -m 0750 /var/lib/fourpop
COPY --from=build /src/build/bin/fourpopd /src/build/bin/fourpop /usr/local/bin/

# Catalogue (SQLite, WAL: keep it on a local volume, never NFS) and per-run data in one volume.
# The token comes from a mounted secret; fourpopd refuses a non-loopback listen address
# without one, so a container started without the secret stops at once with that message.
ENV FOURPOPD_LISTEN=0.0.0.0:50051 FOURPOPD_DB=/var/lib/fourpop/fourpop.db FOURPOPD_DATA_DIR=/var/lib/fourpop/runs FOURPOPD_AUTH_TOKEN_FILE=/run/secrets/fourpop_token FOURPOP_SERVER=127.0.0.1:50051
VOLUME ["/var/lib/fourpop"]
EXPOSE 50051
USER 10001:10001
WORKDIR /var/lib/fourpop

# grpc.health.v1 needs no token (fourpopd serves it to probes without one), so the check works
# wherever the token file is mounted; FOURPOP_SERVER above points it at the daemon.
HEALTHCHECK --interval=30s --timeout=10s --start-period=30s --retries=3 CMD ["fourpop", "--timeout", "5", "health"]
ENTRYPOINT ["/usr/local/bin/fourpopd"]
CMD []
