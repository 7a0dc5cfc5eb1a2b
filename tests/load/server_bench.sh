#!/usr/bin/env bash
# The server benchmarks of docs/performance.md ("Server"): starts `bopbop serve` on a free
# loopback port, then runs wrk against GET /api/gait and POST /api/solve and the WebSocket load
# client with 200 clients, then 50 /ws clients beside 50 Foxglove clients subscribed to every
# channel (docs/foxglove.md), one after the other, and stops the server.
#   tests/load/server_bench.sh [BOPBOP] [SECONDS]
# BOPBOP defaults to build/release/server/bopbop (ws_load is looked for in the same build tree,
# in ../tests/load/), SECONDS (each run) to 20. Needs wrk (Debian).
set -euo pipefail
cd "$(dirname "$0")/../.."
bopbop=${1:-build/release/server/bopbop}
seconds=${2:-20}
ws_load=$(dirname "$bopbop")/../tests/load/ws_load
work=$(mktemp -d)
# The access log goes to a file, as it would in production: one line per request is part of the cost.
"$bopbop" serve --port 0 --web tests/load --data "$work/data" > "$work/out" 2> "$work/access.log" &
server=$!
trap 'kill "$server" 2>/dev/null; wait "$server" 2>/dev/null; rm -rf "$work"' EXIT
until grep -q http "$work/out"; do sleep 0.1; done
url=$(grep -oE 'http://[0-9.]+:[0-9]+' "$work/out")
sleep 2  # the first seconds of the walk (initial solve, first ticks) are not what is measured

echo "## wrk GET /api/gait, 64 connections"
wrk -t2 -c64 -d"${seconds}s" --latency "$url/api/gait" | grep -E "Latency|50%|90%|99%|Requests/sec|Socket errors|Non-2xx"
echo "## wrk POST /api/solve, 8 connections"
wrk -t2 -c8 -d"${seconds}s" --latency -s tests/load/post_solve.lua "$url/api/solve" | grep -E "Latency|50%|90%|99%|Requests/sec|Socket errors|Non-2xx"
echo "## WebSocket: 200 clients at the display rate (60 Hz)"
"$ws_load" --url "$url" --clients 200 --seconds "$seconds"
echo "## WebSocket: 50 /ws clients"
"$ws_load" --url "$url" --clients 50 --seconds "$seconds"
echo "## Foxglove: 50 clients subscribed to every channel"
"$ws_load" --url "$url" --clients 50 --seconds "$seconds" --foxglove
