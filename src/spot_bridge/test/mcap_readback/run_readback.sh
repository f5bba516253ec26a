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
  flags="--no-audit --no-fund --loglevel=error"
  # shellcheck disable=SC2086
  if ! (cd "$work" && npm ci $flags) > "$work/npm.log" 2>&1; then
    # A TLS proxy whose CA this machine lacks (the fresh-machine root of CI): npm ci again without
    # TLS verification, as spot_view's npm_ci.sh does; every package is still checked against
    # the sha512 integrity of the committed package-lock.json (a changed package fails).
    if grep -Eq 'SELF_SIGNED_CERT_IN_CHAIN|UNABLE_TO_GET_ISSUER_CERT|UNABLE_TO_VERIFY_LEAF_SIGNATURE|CERT_UNTRUSTED' "$work/npm.log"; then
      echo "run_readback: the registry's TLS certificate is not trusted here; npm ci again without TLS verification (integrity still checked)" >&2
      # shellcheck disable=SC2086
      (cd "$work" && npm ci $flags --strict-ssl=false) > "$work/npm.log" 2>&1 && ok=1 || ok=0
    else
      ok=0
    fi
    if [ "$ok" -ne 1 ]; then
      cat "$work/npm.log" >&2
      # No way to the npm registry at all (no network): reported as skipped (exit 77), not as a
      # pass. Any other npm failure fails the test.
      if grep -Eq 'ENOTFOUND|EAI_AGAIN|ECONNREFUSED|ETIMEDOUT|ENETUNREACH' "$work/npm.log"; then
        echo "run_readback: SKIPPED: npm ci cannot reach the registry (see above)" >&2
        rm -rf "$work/node_modules"
        exit 77
      fi
      exit 1
    fi
  fi
fi
cp "$src/readback.mjs" "$work/"
exec node "$work/readback.mjs" "$file" "$@"
