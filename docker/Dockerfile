# seekd's container image. Build from the repository root:
#   podman build --format docker -t seekd:dev -f docker/Dockerfile .   (or docker build ...)
# The builder installs the packages of scripts/deps/build.txt (the list the install script
# uses) and builds seekd and seekctl in Release; the runtime stage installs only the packages
# that hold the libraries those two executables load (scripts/runtime-packages.sh).

FROM debian:bookworm-slim AS builder
COPY scripts/install-deps.sh /src/scripts/
COPY scripts/deps/ /src/scripts/deps/
RUN bash /src/scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSEEKD_BUILD_TESTS=OFF -DSEEKD_BUILD_BENCH=OFF \
 && cmake --build /build --target seekd seekctl \
 && mkdir -p /out/bin \
 && cp /build/server/seekd /build/client/seekctl /out/bin/ \
 && strip /out/bin/seekd /out/bin/seekctl \
 && bash /src/scripts/runtime-packages.sh /out/bin/seekd /out/bin/seekctl > /out/runtime-packages.txt

FROM debian:bookworm-slim
COPY --from=builder /out/runtime-packages.txt /tmp/
# tini runs as PID 1: it forwards SIGTERM to seekd and reaps what PID 1 must reap. Packages
# come without their manuals and translations (their copyright files stay), as in Debian's slim.
COPY docker/dpkg-slim.cfg /etc/dpkg/dpkg.cfg.d/seekd-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends tini \
      $(cat /tmp/runtime-packages.txt) >/dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --user-group --home-dir /var/lib/seekd --shell /usr/sbin/nologin seekd \
 && install -d -o seekd -g seekd -m 0750 /var/lib/seekd
COPY --from=builder /out/bin/ /usr/local/bin/
COPY docker/seekd.yaml /etc/seekd/seekd.yaml
COPY data/ /usr/share/seekd/data/
USER seekd
WORKDIR /var/lib/seekd
VOLUME /var/lib/seekd
EXPOSE 50051
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["seekctl", "--server", "127.0.0.1:50051", "--timeout", "2", "health"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/seekd"]
CMD ["--config", "/etc/seekd/seekd.yaml"]
