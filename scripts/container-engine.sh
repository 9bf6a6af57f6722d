#!/usr/bin/env bash
# Makes a local OCI container engine ready for docker/ on a Debian 12 machine, as root: podman,
# runc and podman-compose from Debian's packages; an engine configuration that works without
# systemd (runc, cgroupfs, file event log); and, when the engine lacks it, a base image
# `debian:bookworm-slim` made from Debian's packages with debootstrap (offline: no image
# registry is asked), so that the Dockerfile's `FROM debian:bookworm-slim` resolves locally.
# Idempotent: a second run only checks. About 90 s the first time.
# Exits 0 when the engine runs a container; otherwise prints why and exits 1.
# Known limits without systemd: periodic HEALTHCHECKs do not run (`podman healthcheck run NAME`
# runs one); podman-compose 1.0.3 ignores `depends_on: condition: service_healthy`.
set -euo pipefail

why_not() { echo "container engine: $*" >&2; exit 1; }

if ! command -v podman >/dev/null || ! command -v podman-compose >/dev/null; then
  [ "$(id -u)" -eq 0 ] || why_not "podman is missing and installing it needs root"
  command -v apt-get >/dev/null || why_not "podman is missing and this is not a Debian machine"
  apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq podman runc podman-compose debootstrap \
    >/dev/null || why_not "cannot install podman from Debian's packages"
fi

conf=/etc/containers/containers.conf
if [ "$(id -u)" -eq 0 ] && ! grep -qs 'runtime = "runc"' "$conf"; then
  mkdir -p /etc/containers
  cat >"$conf" <<CONF
[containers]
default_ulimits = ["nofile=$(ulimit -Hn):$(ulimit -Hn)", "nproc=32768:32768"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
CONF
fi

base=docker.io/library/debian:bookworm-slim
if ! podman image exists "$base"; then
  command -v debootstrap >/dev/null || why_not "no base image and no debootstrap to make one"
  sources=/etc/apt/sources.list.d/debian.sources
  mirror=$(awk '/^URIs:/{print $2; exit}' "$sources" 2>/dev/null || true)
  [ -n "$mirror" ] || why_not "no Debian mirror in $sources to make the base image from"
  root=$(mktemp -d /tmp/seekd-rootfs.XXXXXX)
  trap 'rm -rf "$root"' EXIT
  debootstrap --variant=minbase bookworm "$root" "$mirror" >/dev/null \
    || why_not "debootstrap of bookworm from $mirror failed"
  rm -f "$root/etc/apt/sources.list"
  cp "$sources" "$root/etc/apt/sources.list.d/"
  rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/archives/*.deb "$root"/var/cache/apt/*.bin
  tar -C "$root" --numeric-owner -c . | podman import \
    --change 'CMD ["bash"]' \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    - localhost/debian:bookworm >/dev/null
  podman tag localhost/debian:bookworm docker.io/library/debian:bookworm "$base"
fi
podman run --rm "$base" true || why_not "podman cannot run a container here"
echo "container engine ready: podman $(podman --version | awk '{print $3}'), base image $base"
