#!/bin/sh
# npm_ci.sh DIR NPM: npm ci from the package.json and package-lock.json in DIR (copied there
# by CMake), into DIR/node_modules.
# The system's CA store is added to node's (NODE_EXTRA_CA_CERTS). Where the registry's TLS
# certificate still cannot be verified (a TLS-intercepting proxy whose CA this root lacks: the
# fresh Debian 12 root of CI fails with SELF_SIGNED_CERT_IN_CHAIN), npm ci is retried without
# TLS verification: every package is still checked against its sha512 "integrity" in the
# committed package-lock.json, so a changed package fails the install either way.
set -u
dir=$1
npm=$2
if [ -f /etc/ssl/certs/ca-certificates.crt ]; then
  NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
  export NODE_EXTRA_CA_CERTS
fi
flags="--prefix $dir --ignore-scripts --no-audit --no-fund --loglevel=error"
# shellcheck disable=SC2086
if "$npm" ci $flags 2> "$dir/npm_ci.err"; then exit 0; fi
if grep -q -E 'SELF_SIGNED_CERT|UNABLE_TO_GET_ISSUER_CERT|UNABLE_TO_VERIFY_LEAF_SIGNATURE|CERT_UNTRUSTED' "$dir/npm_ci.err"; then
  echo "spot_view: npm: the registry's TLS certificate is not trusted on this machine; npm ci again without TLS verification (each package still checked against the sha512 integrity of package-lock.json)" >&2
  # shellcheck disable=SC2086
  exec "$npm" ci $flags --strict-ssl=false
fi
cat "$dir/npm_ci.err" >&2
exit 1
