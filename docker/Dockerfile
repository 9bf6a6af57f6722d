# seekd's container image. Build from the repository root:
#   podman build --format docker -t localhost/seekd:dev -f docker/Dockerfile .   (or docker build)
# The builder installs the packages of scripts/deps/build.txt (the list scripts/install-deps.sh
# uses) and builds seekd, seekctl and seekd-export in Release, through ccache with a cache mount (BuildKit's
# and buildah's RUN --mount=type=cache). The runtime stage is the same base plus exactly
# the shared libraries those executables load (scripts/runtime-libs.sh), tini, the
# configuration, the reference homes and the category detector's model (the context's models/,
# put there by scripts/install-models.sh, which scripts/build.sh runs; checked by its SHA-256).
#
# With --build-arg SEEKD_BINARIES=prebuilt the runtime stage takes instead the binaries and
# libraries in the context's prebuilt/ (bin/, runtime/ and models/, as the builder's /out has them):
# scripts/container-test.sh gathers there the very executables the test suite ran, built on
# this Debian release, so that the image it checks is what was tested and nothing is compiled
# twice.
ARG SEEKD_BINARIES=builder

FROM debian:bookworm-slim AS builder
# What the base already has, so that only the libraries beyond it travel to the runtime stage.
RUN dpkg-query -W -f='${Package}\n' | sort > /base-packages.txt
COPY scripts/install-deps.sh /src/scripts/
COPY scripts/deps/ /src/scripts/deps/
RUN bash /src/scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . /src
# The compiler's cache outlives the build (a cache mount): a rebuild after a change compiles only
# what changed, as ccache does outside the container.
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSEEKD_BUILD_TESTS=OFF -DSEEKD_BUILD_BENCH=OFF \
 && cmake --build /build --target seekd seekctl seekd-export \
 && mkdir -p /out/bin \
 && cp /build/server/seekd /build/client/seekctl /build/exporter/seekd-export /out/bin/ \
 && strip /out/bin/* \
 && bash /src/scripts/runtime-libs.sh /base-packages.txt /out/runtime /out/bin/*
# The model comes from the context, never from the network; install-models.sh only checks it here.
RUN mkdir -p /out/models && cp -r /src/models/. /out/models/ 2>/dev/null; \
    bash /src/scripts/install-models.sh /out/models \
 || { echo "the image carries the category detector's model: run scripts/install-models.sh first" >&2; exit 1; }

FROM debian:bookworm-slim AS prebuilt
COPY prebuilt/ /out/

FROM ${SEEKD_BINARIES} AS binaries

FROM debian:bookworm-slim
# tini runs as PID 1: it hands SIGTERM to seekd and reaps what PID 1 must reap.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends tini >/dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && useradd --system --uid 10001 --user-group --home-dir /var/lib/seekd --shell /usr/sbin/nologin seekd \
 && install -d -o seekd -g seekd -m 0750 /var/lib/seekd
COPY --from=binaries /out/runtime/lib/ /usr/local/lib/seekd/
COPY --from=binaries /out/runtime/doc/ /usr/share/doc/
COPY --from=binaries /out/runtime/packages.txt /usr/share/doc/seekd/runtime-packages.txt
COPY --from=binaries /out/bin/ /usr/local/bin/
# The libraries are found through ld.so's cache; the build fails here if one is missing.
RUN echo /usr/local/lib/seekd > /etc/ld.so.conf.d/seekd.conf && ldconfig \
 && ! ldd /usr/local/bin/* | grep "not found"
COPY docker/seekd.yaml /etc/seekd/seekd.yaml
COPY data/ /usr/share/seekd/data/
COPY --from=binaries /out/models/ /usr/share/seekd/models/
USER seekd
WORKDIR /var/lib/seekd
VOLUME /var/lib/seekd
EXPOSE 50051 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["seekctl", "--server", "127.0.0.1:50051", "--timeout", "2", "health"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/seekd"]
CMD ["--config", "/etc/seekd/seekd.yaml"]
