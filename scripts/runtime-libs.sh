#!/usr/bin/env bash
# Gathers what the given executables need at run time beyond a base image: every shared library
# they load (resolved with ldd) that comes from a Debian package the base does not have, copied
# under its soname into OUT/lib, with each package's copyright file in OUT/doc/PACKAGE/ and the
# packages and versions in OUT/packages.txt. docker/Dockerfile's runtime stage takes OUT as it is,
# so the runtime set is derived from the build and never listed by hand. (Installing those
# packages with apt instead would also install what they declare but seekd never loads: OpenCV's
# core declares OpenGL, whose Mesa drivers and LLVM alone weigh 170 MB.)
#   usage: runtime-libs.sh BASE_PACKAGES_FILE OUT EXECUTABLE...
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: runtime-libs.sh BASE_PACKAGES_FILE OUT EXECUTABLE..." >&2; exit 2; }
base=$1 out=$2
shift 2
mkdir -p "$out/lib" "$out/doc"

owner() {  # the package that ships $1: the path as given, its /usr-merged twin, or its target
  local path=$1 alt
  case "$path" in
    /usr/*) alt=${path#/usr} ;;
    *) alt=/usr$path ;;
  esac
  { dpkg -S "$path" || dpkg -S "$alt" || dpkg -S "$(realpath "$path")"; } 2>/dev/null \
    | head -1 | cut -d: -f1 || true
}

: >"$out/packages.txt"
for lib in $(ldd "$@" | awk '/=> \// {print $3}' | sort -u); do
  package=$(owner "$lib")
  [ -n "$package" ] || { echo "runtime-libs.sh: no Debian package ships $lib" >&2; exit 1; }
  grep -qx "$package" "$base" && continue
  cp -L "$lib" "$out/lib/$(basename "$lib")"
  if [ ! -d "$out/doc/$package" ]; then
    mkdir -p "$out/doc/$package"
    cp "/usr/share/doc/$package/copyright" "$out/doc/$package/" 2>/dev/null || true
    dpkg-query -W -f='${Package} ${Version}\n' "$package" >>"$out/packages.txt"
  fi
done
