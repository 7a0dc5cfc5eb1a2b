#!/usr/bin/env bash
# A Node test folder's run (tests/api/foxglove, tests/api/mcap): installs its packages from its
# lockfile when node_modules is missing or older than it, then runs node's test runner on its
# test files against the bopbop executable.
#   node_test.sh FOLDER PATH/TO/bopbop TEST.mjs...
set -euo pipefail
usage='usage: node_test.sh FOLDER PATH/TO/bopbop TEST.mjs...'
here=$(cd "${1:?$usage}" && pwd)
BOPBOP=$(realpath "${2:?$usage}")
export BOPBOP
shift 2
(( $# > 0 )) || { echo "$usage" >&2; exit 2; }
# npm writes node_modules/.package-lock.json on every install: older than the lockfile means stale.
if [[ ! -f $here/node_modules/.package-lock.json || $here/package-lock.json -nt $here/node_modules/.package-lock.json ]]; then
  (cd "$here" && npm ci --prefer-offline --no-audit --no-fund --loglevel=error)
fi
cd "$here"
exec node --test --test-reporter=spec "$@"
