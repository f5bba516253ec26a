#!/bin/sh
# run_readback.sh SRC_DIR WORK_DIR FILE.mcap [readback args]: installs the pinned npm packages
# (package-lock.json, `npm ci`) into WORK_DIR once, then runs readback.mjs on the file.
set -eu
src=$1 work=$2 file=$3
shift 3
command -v node >/dev/null || { echo "run_readback: node is not installed (scripts/setup installs nodejs npm)" >&2; exit 1; }
mkdir -p "$work"
if ! cmp -s "$src/package-lock.json" "$work/package-lock.json" || [ ! -d "$work/node_modules" ]; then
  cp "$src/package.json" "$src/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error)
fi
cp "$src/readback.mjs" "$work/"
exec node "$work/readback.mjs" "$file" "$@"
