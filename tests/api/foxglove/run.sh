#!/usr/bin/env bash
# The Foxglove endpoint's test (CTest's `api_foxglove`): @foxglove/ws-protocol and ws from the
# lockfile, then node's test runner against the bopbop executable given as $1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec "$here/../../support/node_test.sh" "$here" "${1:?usage: run.sh PATH/TO/bopbop}" foxglove.test.mjs
