#!/usr/bin/env bash
# The Foxglove endpoint's test (CTest's `api_foxglove`): installs @foxglove/ws-protocol and ws from
# the lockfile when node_modules is missing or older than it, then runs node's test runner against
# the bopbop executable given as $1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
BOPBOP=$(realpath "${1:?usage: run.sh PATH/TO/bopbop}")
export BOPBOP
# npm writes node_modules/.package-lock.json on every install: older than the lockfile means stale.
if [[ ! -f $here/node_modules/.package-lock.json || $here/package-lock.json -nt $here/node_modules/.package-lock.json ]]; then
  (cd "$here" && npm ci --prefer-offline --no-audit --no-fund --loglevel=error)
fi
cd "$here"
exec node --test --test-reporter=spec foxglove.test.mjs
