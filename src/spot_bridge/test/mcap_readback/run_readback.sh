#!/bin/sh
# run_readback.sh SRC_DIR WORK_DIR FILE.mcap [readback args]: installs the pinned npm packages
# (package-lock.json, `npm ci`) into WORK_DIR once, then runs readback.mjs on the file.
set -eu
src=$1 work=$2 file=$3
shift 3
command -v node >/dev/null || { echo "run_readback: node is not installed (scripts/setup installs nodejs npm)" >&2; exit 1; }
mkdir -p "$work"
# Debian's node trusts only its bundled roots: add the system's store (ca-certificates), as a
# network with its own CA needs (a fresh Debian 12 root here), as spot_view's npm ci does.
if [ -z "${NODE_EXTRA_CA_CERTS:-}" ] && [ -f /etc/ssl/certs/ca-certificates.crt ]; then
  export NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
fi
if ! cmp -s "$src/package-lock.json" "$work/package-lock.json" || [ ! -d "$work/node_modules" ]; then
  cp "$src/package.json" "$src/package-lock.json" "$work/"
  if ! (cd "$work" && npm ci --no-audit --no-fund --loglevel=error) > "$work/npm.log" 2>&1; then
    cat "$work/npm.log" >&2
    # No way to the npm registry (no network, or a TLS proxy this machine does not trust, as in
    # the fresh-machine root): reported as skipped (exit 77), not as a pass. Any other npm
    # failure fails the test.
    if grep -Eq 'SELF_SIGNED_CERT_IN_CHAIN|UNABLE_TO_GET_ISSUER_CERT|UNABLE_TO_VERIFY_LEAF_SIGNATURE|ENOTFOUND|EAI_AGAIN|ECONNREFUSED|ETIMEDOUT|ENETUNREACH' "$work/npm.log"; then
      echo "run_readback: SKIPPED: npm ci cannot reach the registry (see above)" >&2
      rm -rf "$work/node_modules"
      exit 77
    fi
    exit 1
  fi
fi
cp "$src/readback.mjs" "$work/"
exec node "$work/readback.mjs" "$file" "$@"
