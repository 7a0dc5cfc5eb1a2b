#!/usr/bin/env bash
# A Node test folder's run (tests/api/foxglove, tests/api/mcap): installs its packages from its
# lockfile when node_modules is missing or older than it, then runs node's test runner on its
# test file against the bopbop executable.
#   node_test.sh FOLDER TEST.mjs PATH/TO/bopbop
set -euo pipefail
here=$(cd "${1:?usage: node_test.sh FOLDER TEST.mjs PATH/TO/bopbop}" && pwd)
test_file=${2:?usage: node_test.sh FOLDER TEST.mjs PATH/TO/bopbop}
BOPBOP=$(realpath "${3:?usage: node_test.sh FOLDER TEST.mjs PATH/TO/bopbop}")
export BOPBOP
# npm writes node_modules/.package-lock.json on every install: older than the lockfile means stale.
if [[ ! -f $here/node_modules/.package-lock.json || $here/package-lock.json -nt $here/node_modules/.package-lock.json ]]; then
  (cd "$here" && npm ci --prefer-offline --no-audit --no-fund --loglevel=error)
fi
cd "$here"
exec node --test --test-reporter=spec "$test_file"
