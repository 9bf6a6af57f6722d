#!/usr/bin/env bash
# Prints, one a line, the Debian packages that hold the shared libraries the given executables
# load (resolved with ldd, owners found with dpkg -S). docker/Dockerfile's runtime stage installs
# exactly these, so the runtime list is derived from the build and never kept by hand.
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: runtime-packages.sh EXECUTABLE..." >&2; exit 2; }

owner() {  # the package that ships $1: the path as given, its /usr-merged twin, or its target
  local path=$1 alt real
  case "$path" in
    /usr/*) alt=${path#/usr} ;;
    *) alt=/usr$path ;;
  esac
  real=$(realpath "$path")  # alternatives (libblas.so.3) point into a package's own folder
  dpkg -S "$path" 2>/dev/null || dpkg -S "$alt" 2>/dev/null || dpkg -S "$real" 2>/dev/null || {
    echo "runtime-packages.sh: no Debian package ships $path" >&2
    return 1
  }
}

for lib in $(ldd "$@" | awk '/=> \// {print $3}' | sort -u); do
  owner "$lib" | cut -d: -f1
done | sort -u
