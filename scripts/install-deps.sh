#!/usr/bin/env bash
# Installs the Debian packages seekd needs: `install-deps.sh [LIST]...` takes the lists in
# scripts/deps/ (build, test, ros1, sanitize; default: build, test and ros1). Idempotent and quiet: when everything is present it
# prints nothing and exits 0.
set -euo pipefail
deps="$(dirname "$0")/deps"
lists=("$@")
[ ${#lists[@]} -eq 0 ] && lists=(build test ros1)

packages=()
for list in "${lists[@]}"; do
  [ -f "$deps/$list.txt" ] || { echo "install-deps.sh: no list '$list' in $deps" >&2; exit 2; }
  while read -r p; do packages+=("$p"); done < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$deps/$list.txt")
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
echo "installing: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
