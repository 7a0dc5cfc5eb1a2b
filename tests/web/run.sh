#!/usr/bin/env bash
# The browser tests (CTest's `web`): installs the npm packages of web/ and tests/web/ from their
# lockfiles when missing or older than the lockfile, then runs node's test runner against the
# bopbop executable given as $1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
BOPBOP=$(realpath "${1:?usage: run.sh PATH/TO/bopbop}")
export BOPBOP

for dir in "$root/web" "$here"; do
  # npm writes node_modules/.package-lock.json on every install: older than the lockfile means stale.
  if [[ ! -f $dir/node_modules/.package-lock.json || $dir/package-lock.json -nt $dir/node_modules/.package-lock.json ]]; then
    (cd "$dir" && npm ci --prefer-offline --no-audit --no-fund --loglevel=error)
  fi
done
(( $(node -p 'process.versions.node.split(".")[0]') >= 20 )) || { echo "web tests: playwright-core needs Node.js 20 or later, found $(node --version)" >&2; exit 1; }
[[ -x ${CHROMIUM:-/usr/bin/chromium} ]] || { echo "web tests: no chromium at ${CHROMIUM:-/usr/bin/chromium} (scripts/setup installs Debian's)" >&2; exit 1; }

cd "$here"
exec node --test --test-reporter=spec frontend.test.mjs preview.test.mjs token.test.mjs bundle.test.mjs history.test.mjs timeline.test.mjs
