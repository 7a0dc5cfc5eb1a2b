#!/usr/bin/env bash
# Every endpoint of `bopbop serve` with curl, in an order that works on a fresh server; what
# each answers is in docs/api.md. Run it against a server (scripts/run, or bopbop serve):
#   examples/curl.sh [URL]             URL defaults to http://127.0.0.1:8080
# The lines under "Errors" show refusals and are expected to answer 4xx; every other line
# fails the script (curl -f) if the server refuses it.
set -euo pipefail
U=${1:-http://127.0.0.1:8080}
J='Content-Type: application/json'
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
say() { printf '\n# %s\n' "$*"; }
field() { python3 -c "import json, sys; print(json.load(sys.stdin)$1)"; }

say "liveness, the robot, the live gait"
curl -fsS "$U/api/health"; echo
curl -fsS "$U/api/model" -o "$out/model.json" && echo "model: $(wc -c < "$out/model.json") bytes"
curl -fsS "$U/api/gait"; echo

say "set the live gait (partial: the other fields stay), solved first, walked from the next step"
curl -fsS -X PUT "$U/api/gait" -H "$J" -d '{"step_length": 0.22}'; echo

say "solve a gait without touching the live one: JSON, or CSV at 100 samples per second"
curl -fsS -X POST "$U/api/solve" -H "$J" -d '{"step_period": 0.8}' -o "$out/solution.json"
echo "solution: $(field '["summary"]["mean_power"]' < "$out/solution.json") W mean power"
curl -fsS -X POST "$U/api/solve?rate=100" -H "$J" -H 'Accept: text/csv' -d '{}' -o "$out/solution.csv"
echo "csv: $(wc -l < "$out/solution.csv") lines"

say "a sweep job: 202 and its id, then progress, then results (JSON or CSV)"
id=$(curl -fsS -X POST "$U/api/sweeps" -H "$J" -d '{"parameter": "step_length", "from": 0.15, "to": 0.25, "step": 0.05}' | field '["id"]')
echo "sweep $id"
until [[ $(curl -fsS "$U/api/sweeps/$id" | field '["state"]') != running ]]; do sleep 0.2; done
curl -fsS "$U/api/sweeps/$id"; echo
curl -fsS "$U/api/sweeps/$id" -H 'Accept: text/csv'
curl -fsS "$U/api/sweeps"; echo
curl -fsS -X DELETE "$U/api/sweeps/$id"; echo

say "a sweep over a grid: the product of ranges, each result with its coordinates"
id=$(curl -fsS -X POST "$U/api/sweeps" -H "$J" -d '{"grid": [{"parameter": "step_period", "from": 0.6, "to": 0.8, "step": 0.1},
  {"parameter": "zmp_schedule[1].x", "from": -0.01, "to": 0.01, "step": 0.01}]}' | field '["id"]')
until [[ $(curl -fsS "$U/api/sweeps/$id" | field '["state"]') != running ]]; do sleep 0.2; done
curl -fsS "$U/api/sweeps/$id" -H 'Accept: text/csv'

say "the cheapest gait: a search as a job, its progress, then its result"
id=$(curl -fsS -X POST "$U/api/optimizations" -H "$J" -d '{"vary": ["step_period"], "criterion": "energy_per_metre"}' | field '["id"]')
echo "optimization $id"
until [[ $(curl -fsS "$U/api/optimizations/$id" | field '["state"]') != running ]]; do sleep 0.2; done
echo "cheapest period: $(curl -fsS "$U/api/optimizations/$id" | field '["result"]["optimum"]["gait"]["step_period"]') s"
curl -fsS "$U/api/optimizations" -o /dev/null -w 'the searches: %{http_code}\n'
curl -fsS -X DELETE "$U/api/optimizations/$id"; echo

say "the live simulation: status, pause, resume at half speed, reset, a push"
curl -fsS "$U/api/sim"; echo
curl -fsS -X PUT "$U/api/sim" -H "$J" -d '{"paused": true}'; echo
curl -fsS -X PUT "$U/api/sim" -H "$J" -d '{"paused": false, "speed": 0.5}'; echo
curl -fsS -X PUT "$U/api/sim" -H "$J" -d '{"speed": 1}'; echo
curl -fsS -X POST "$U/api/sim/reset"; echo
curl -fsS -X POST "$U/api/sim/push" -H "$J" -d '{"force": [5, 0, 0], "duration": 0.1}'; echo

say "statistics: the Producer's figures and the server's"
curl -fsS "$U/api/stats"; echo

say "presets, kept in the data folder"
curl -fsS -X PUT "$U/api/presets/brisk" -H "$J" -d '{"step_period": 0.6, "step_length": 0.25}'; echo
curl -fsS "$U/api/presets"; echo
curl -fsS "$U/api/presets/brisk"; echo
curl -fsS -X DELETE "$U/api/presets/brisk" -w '%{http_code}\n'

say "recordings of the live walk: start and stop, or the last N seconds of the ring; MCAP and CSV"
curl -fsS -X POST "$U/api/recorder/start" -H "$J" -d '{"name": "first-walk"}'; echo
sleep 1
curl -fsS -X POST "$U/api/recorder/stop"; echo
curl -fsS -X POST "$U/api/recordings" -H "$J" -d '{"name": "last-ten", "last": 10}'; echo
curl -fsS "$U/api/recorder"; echo
curl -fsS "$U/api/recordings"; echo
curl -fsS "$U/api/recordings/first-walk" -o "$out/first-walk.mcap" && echo "mcap: $(wc -c < "$out/first-walk.mcap") bytes"
curl -fsS "$U/api/recordings/first-walk?format=csv" -o "$out/first-walk.csv" && echo "recording csv: $(wc -l < "$out/first-walk.csv") lines"
curl -fsS -X DELETE "$U/api/recordings/first-walk" -w '%{http_code}\n'
curl -fsS -X DELETE "$U/api/recordings/last-ten" -w '%{http_code}\n'

say "the paper's Figures 4 to 7 as data (figures.json): solved once, then from the cache; 304 with its ETag"
curl -fsS "$U/api/figures" -D "$out/figures.headers" -o "$out/figures.json"
echo "figures: $(field '["figures"].__len__()' < "$out/figures.json") figures"
etag=$(tr -d '\r' < "$out/figures.headers" | sed -n 's/^[Ee][Tt][Aa][Gg]: //p')
curl -fsS "$U/api/figures" -H "If-None-Match: $etag" -o /dev/null -w 'again with its ETag -> %{http_code}\n'

say "the OpenAPI 3 description of all of it"
curl -fsS "$U/api/openapi.json" -o "$out/openapi.json" && echo "openapi: $(field '["paths"].__len__()' < "$out/openapi.json") paths"

say "Errors (expected): out of range 400, unknown field 400, not JSON 415, infeasible 422, wrong method 405"
curl -sS -X PUT "$U/api/gait" -H "$J" -d '{"step_period": -1}' -w ' -> %{http_code}\n'
curl -sS -X PUT "$U/api/gait" -H "$J" -d '{"period": 0.7}' -w ' -> %{http_code}\n'
curl -sS -X PUT "$U/api/gait" -d 'step_period=0.7' -w ' -> %{http_code}\n'
curl -sS -X PUT "$U/api/gait" -H "$J" -w ' -> %{http_code}\n' \
  -d '{"step_period": 0.5, "step_length": 0.34, "zmp_schedule": [{"until": 1, "x": 0.076, "y": -0.0275}]}'
curl -sS -X DELETE "$U/api/gait" -w ' -> %{http_code}\n'
