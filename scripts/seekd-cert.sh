#!/usr/bin/env bash
# Makes a self-signed CA and, signed by it, a server certificate for seekd and a client
# certificate (for mutual TLS), for a home install. OpenSSL (Debian's `openssl`) does the work.
#
#   scripts/seekd-cert.sh DIR [NAME_OR_IP ...]
#
# DIR gets ca.pem/ca.key, server.pem/server.key and client.pem/client.key (keys readable by the
# owner only). The server certificate is valid for localhost, 127.0.0.1, ::1, this machine's
# host name and every NAME_OR_IP given (e.g. robot.local 192.168.1.20). Existing files are kept:
# delete them to make new ones. Then:
#   seekd   --tls-cert DIR/server.pem --tls-key DIR/server.key [--tls-client-ca DIR/ca.pem]
#   seekctl --tls-ca DIR/ca.pem [--tls-cert DIR/client.pem --tls-key DIR/client.key]
set -euo pipefail

if [[ $# -lt 1 || $1 == -h || $1 == --help ]]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
command -v openssl >/dev/null || { echo "seekd-cert: openssl is needed (apt-get install openssl)" >&2; exit 1; }
dir=$1
shift
mkdir -p "$dir"
umask 077
days=${SEEKD_CERT_DAYS:-825}

san="DNS:localhost,IP:127.0.0.1,IP:::1,DNS:$(hostname)"
for name in "$@"; do
  if [[ $name =~ ^[0-9.]+$ || $name == *:* ]]; then san+=",IP:$name"; else san+=",DNS:$name"; fi
done

if [[ ! -f $dir/ca.pem ]]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days "$days" \
    -subj "/CN=seekd home CA" -keyout "$dir/ca.key" -out "$dir/ca.pem" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" \
    2>/dev/null
  echo "made $dir/ca.pem (keep $dir/ca.key offline if you can)"
fi

# Signs DIR/NAME.pem for NAME.key with the CA: $1 name, $2 subject CN, $3 extensions.
sign() {
  local name=$1 cn=$2 ext=$3
  [[ -f $dir/$name.pem ]] && return 0
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$cn" \
    -keyout "$dir/$name.key" -out "$dir/$name.csr" 2>/dev/null
  openssl x509 -req -in "$dir/$name.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
    -CAcreateserial -days "$days" -out "$dir/$name.pem" -extfile <(printf '%s\n' "$ext") \
    2>/dev/null
  rm -f "$dir/$name.csr"
  echo "made $dir/$name.pem"
}

sign server "seekd" "subjectAltName=$san
extendedKeyUsage=serverAuth
keyUsage=critical,digitalSignature"
sign client "seekctl" "extendedKeyUsage=clientAuth
keyUsage=critical,digitalSignature"
