#!/usr/bin/env bash
# Checks packaging/systemd/seekd.service with systemd-analyze verify, with ExecStart pointed at
# the seekd just built (the unit's own path exists only once seekd is installed), and checks the
# hardening the deployment guide promises is really in it.
#   usage: systemd_unit_test.sh SYSTEMD_ANALYZE UNIT SEEKD
set -euo pipefail
analyze=$1 unit=$2 seekd=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed "s#/usr/local/bin/seekd#$seekd#" "$unit" >"$work/seekd.service"
out=$("$analyze" verify "$work/seekd.service" 2>&1) || { echo "$out"; echo "FAIL: verify"; exit 1; }
# verify warns without failing about some mistakes: any line about our unit is a failure.
if grep -q "seekd.service" <<<"$out"; then echo "$out"; echo "FAIL: verify warned"; exit 1; fi
for option in DynamicUser=yes StateDirectory=seekd Restart=on-failure NoNewPrivileges=yes \
  ProtectSystem=strict ProtectHome=yes KillSignal=SIGTERM; do
  grep -qx "$option" "$unit" || { echo "FAIL: $unit lacks $option"; exit 1; }
done
echo "systemd unit: 1 passed, 0 failed"
