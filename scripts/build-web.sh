#!/usr/bin/env bash
# Installs the viewer's pinned npm packages (web/package-lock.json) and bundles the viewer into OUTDIR
# (default build/web): index.html, viewer.js, viewer.css. Idempotent: `npm ci` runs only when node_modules
# does not match the lock file, and the bundle is rewritten only when it changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(realpath -m "${1:-build/web}")"
command -v node >/dev/null || { echo "build-web.sh: node is not installed (the viewer needs Node.js 20 or later)" >&2; exit 2; }
command -v npm >/dev/null || { echo "build-web.sh: npm is not installed" >&2; exit 2; }
cd "$root/web"
# npm writes node_modules/.package-lock.json after an install: equal to the lock file's packages = current
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
cd "$root"
node web/build.mjs "$out"
