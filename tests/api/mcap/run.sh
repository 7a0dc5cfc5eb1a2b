#!/usr/bin/env bash
# The recordings' test (CTest's `api_mcap`): installs @mcap/core from the lockfile when
# node_modules is missing or older than it, then runs node's test runner against the bopbop
# executable given as $1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec "$here/../../support/node_test.sh" "$here" "${1:?usage: run.sh PATH/TO/bopbop}" recordings.test.mjs page_reader.test.mjs
