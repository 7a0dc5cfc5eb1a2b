#!/usr/bin/env bash
# The bopbop command line as a user meets it: outputs, --help, and the documented exit statuses
# (0 done, 2 bad arguments with a one-line reason, 3 infeasible gait).
#   tests/cli/test_cli.sh path/to/bopbop
set -u
bopbop=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0

check() {  # check NAME CONDITION-COMMAND...
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
run() {  # run EXPECTED-STATUS ARGS... ; leaves stdout in $tmp/out, stderr in $tmp/err
  local want=$1; shift
  "$bopbop" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [[ $got == "$want" ]] || { echo "  bopbop $* exited $got, expected $want; stderr: $(head -c 300 "$tmp/err")"; return 1; }
}
one_line() { [[ $(wc -l <"$tmp/err") == 1 ]] || { echo "  stderr is not one line:"; cat "$tmp/err"; return 1; }; }
err_has() { grep -q -- "$1" "$tmp/err" || { echo "  stderr lacks '$1': $(cat "$tmp/err")"; return 1; }; }
out_has() { grep -q -- "$1" "$tmp/out" || { echo "  stdout lacks '$1'"; return 1; }; }

# Solve: JSON with every field of api.md, CSV with the summary on top, the readable summary.
check "solve json" run 0 solve --rate 100
check "solve json fields" python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["support_foot"] == "right" and s["frame"] == "support_foot"
assert len(s["joints"]) == 8 and "waist_roll" in s["joints"]
n = len(s["samples"]["t"])
assert n == 76, n
for k in ("q", "qd", "qdd", "torque", "power", "zmp", "com", "pen"):
    assert len(s["samples"][k]) == n, k
assert s["summary"]["converged"] and s["summary"]["residual"] < 1e-9
' "$tmp/out"
check "solve csv" run 0 solve --format csv --rate 100 --period 0.8
check "csv header" out_has '^t,q:right_ankle_pitch,'
check "csv summary lines" out_has '^# mean_power '
check "csv rows" test "$(grep -vc '^#' "$tmp/out")" -eq 82  # header + 0.8 s at 100 Hz, both ends
check "solve summary" run 0 solve --format summary
check "summary text" out_has 'converged          yes'
check "solve --out" run 0 solve --rate 50 --out "$tmp/sol.json"
check "out file written" test -s "$tmp/sol.json"

# Sweep: one row per grid point in grid order.
check "sweep csv" run 0 sweep --length 0.15:0.25:0.05 --format csv --rate 50
check "sweep rows" test "$(wc -l <"$tmp/out")" -eq 4
check "sweep order" bash -c "sed -n 2p '$tmp/out' | grep -q '^0.75,0.15,true' && sed -n 4p '$tmp/out' | grep -q '^0.75,0.25,true'"
check "sweep json" run 0 sweep --period 0.6:0.8:0.1 --rate 50
check "sweep json results" python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))["results"]
assert [p["gait"]["step_period"] for p in r] == [0.6, 0.7, 0.8], r
assert all("summary" in p for p in r)
' "$tmp/out"

echo '[{"until": 1.0, "x": 0.07, "y": 0.0}]' >"$tmp/toes.json"  # the ZMP at the toes: no periodic gait

# A grid of several ranges: C order (the last range fastest), a column per ZMP axis, coordinates in JSON.
check "grid csv" run 0 sweep --period 0.6:0.7:0.1 --length 0.15:0.2:0.05 --zmp-x 1=-0.01:0.01:0.02 --format csv --rate 50
check "grid rows" test "$(wc -l <"$tmp/out")" -eq 9
check "grid header" out_has '^step_period,step_length,zmp_schedule\[1\].x,converged,'
check "grid order" bash -c "sed -n 2p '$tmp/out' | grep -q '^0.6,0.15,-0.01,true' && sed -n 3p '$tmp/out' | grep -q '^0.6,0.15,0.01,true' \
  && sed -n 9p '$tmp/out' | grep -q '^0.7,0.2,0.01,true'"
check "grid json" run 0 sweep --length 0.2 --zmp-y 0=0:0.01:0.01,2=-0.01:0:0.01 --rate 50
check "grid json coordinates" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert [a["parameter"] for a in d["axes"]] == ["zmp_schedule[0].y", "zmp_schedule[2].y"], d["axes"]
r = d["results"]
assert len(r) == 4 and r[1]["coordinates"] == {"zmp_schedule[0].y": 0.0, "zmp_schedule[2].y": 0.0}, r[1]
assert r[2]["gait"]["zmp_schedule"][0]["y"] == 0.01 and r[2]["gait"]["zmp_schedule"][2]["y"] == -0.01
assert all("summary" in p for p in r)
' "$tmp/out"
check "grid point out of range" run 0 sweep --length 0.30:0.36:0.06 --format csv --rate 50
check "grid point refused in its row" bash -c "sed -n 3p '$tmp/out' | grep -q '^0.75,0.36,false,.*step_length must be between'"
check "grid segment missing" run 2 sweep --zmp-x 3=0:0.01:0.01
check "grid segment message" err_has 'zmp_schedule\[3\].x names segment 3'
check "grid bad zmp range" run 2 sweep --zmp-y 1=0:0.01
check "grid bad base" run 2 sweep --period 2 --length 0.1:0.2:0.05
check "grid bad base message" err_has 'step_period must be between 0.5 and 1.2 s, got 2'

# Optimize: the cheapest period, JSON and summary; a start with no periodic gait exits 3.
check "optimize json" run 0 optimize --vary step_period --max-evaluations 40
check "optimize json fields" python3 -c '
import json, sys
o = json.load(open(sys.argv[1]))
assert o["criterion"] == "energy_per_metre" and o["unit"] == "J/m", o
assert o["vary"] == [{"parameter": "step_period", "min": 0.5, "max": 1.2}], o["vary"]
assert o["optimum"]["value"] < o["reference"]["value"] and o["improvement"] > 0
assert o["optimum"]["value"] == o["optimum"]["summary"]["energy_per_metre"]
assert o["path"][0]["point"] == {"step_period": 0.75} and o["evaluations"] <= 40
assert o["stop"] in ("converged", "max_evaluations")
' "$tmp/out"
check "optimize summary" run 0 optimize --vary 'step_period=0.6:0.9' --criterion mean_power --speed 0.25 --format summary
check "optimize summary text" out_has 'optimum .* W  step_period'
check "optimize bad parameter" run 2 optimize --vary cadence
check "optimize bad parameter message" err_has "unknown gait parameter 'cadence'"
check "optimize bad bounds" run 2 optimize --vary 'step_period=0.3:0.9'
check "optimize bad bounds message" err_has 'step_period must be between 0.5 and 1.2 s, got 0.3'
check "optimize bad criterion" run 2 optimize --criterion cost
check "optimize speed and length" run 2 optimize --vary step_length --speed 0.3
check "optimize bad speed" run 2 optimize --speed 3
check "optimize infeasible start" run 3 optimize --vary 'zmp_schedule[0].y' --zmp "$tmp/toes.json"

# --help names every flag with its unit and default.
check "help" run 0 --help
check "help lists commands" out_has 'sweep'
check "solve --help" run 0 solve --help
check "solve help flags" bash -c "grep -q -- '--period S' '$tmp/out' && grep -q 'default: 0.75' '$tmp/out' && grep -q -- '--rate HZ' '$tmp/out'"
check "sweep --help" run 0 sweep --help
check "optimize --help" run 0 optimize --help
check "optimize help flags" bash -c "grep -q -- '--vary P' '$tmp/out' && grep -q 'energy_per_metre|mean_power|peak_power' '$tmp/out'"

# Bad arguments: exit 2 with one line naming the field and the range.
check "period out of range" run 2 solve --period 5
check "period one line" one_line
check "period message" err_has 'step_period must be between 0.5 and 1.2 s, got 5'
check "not a number" run 2 solve --length abc
check "not a number message" err_has 'length'
check "unknown flag" run 2 solve --frobnicate 1
check "unknown flag one line" one_line
check "missing value" run 2 solve --period
check "bad format" run 2 solve --format xml
check "unknown command" run 2 fly
check "no command" run 2
check "sweep without range" run 2 sweep --period 0.75
check "sweep bad range" run 2 sweep --length 0.3:0.1:0.05
echo '[{"until": 0.5, "x": 0.0}, {"until": 0.4, "x": 0.0}, {"until": 1.0, "x": 0.0}]' >"$tmp/bad.json"
check "bad schedule" run 2 solve --zmp "$tmp/bad.json"
check "bad schedule names segment" err_has 'zmp_schedule\[1\].until'
echo '[{"until": 1.0, "x": 0.0, "z": 1}]' >"$tmp/unknown.json"
check "unknown schedule field" run 2 solve --zmp "$tmp/unknown.json"
check "unknown schedule field named" err_has 'zmp_schedule\[0\].z'
echo 'not json' >"$tmp/notjson.json"
check "schedule not json" run 2 solve --zmp "$tmp/notjson.json"
check "missing models" run 2 solve --models "$tmp/nowhere"

# Infeasible: the ZMP at the toes for the whole step tips the trunk past its limits: exit 3.
check "infeasible" run 3 solve --zmp "$tmp/toes.json"
check "infeasible one line" one_line
check "infeasible reason" err_has 'trunk leaves its joint limits'

# Bodies: `bopbop body` is the committed reference URDF byte for byte; a body made by --body
# solves and walks, and the same body written out and given back by --urdf solves the same.
models=$(cd "$(dirname "$0")/../../models" && pwd)
check "body is the reference" run 0 body
check "body byte for byte" cmp "$tmp/out" "$models/bopbop.urdf"
check "body --out" run 0 body --body height=1.6,mass=60 --out "$tmp/big.urdf"
check "body states its size" grep -q 'bopbop-body: height=1.6 m mass=60 kg hip_width=0.1 H' "$tmp/big.urdf"
check "solve --body" run 0 solve --body height=1.6,mass=60 --format summary
grep -v 'solved in' "$tmp/out" >"$tmp/by_body.txt"
check "solve --urdf" run 0 solve --urdf "$tmp/big.urdf" --format summary
grep -v 'solved in' "$tmp/out" >"$tmp/by_urdf.txt"
check "--urdf solves as --body" cmp "$tmp/by_body.txt" "$tmp/by_urdf.txt"
check "a 1.6 m body needs more power" bash -c "! cmp -s '$tmp/by_body.txt' <('$bopbop' solve --format summary | grep -v 'solved in')"
check "walk --body" run 0 walk --body height=1.6,mass=60,foot_length=0.26 --steps 6 --format csv
check "body out of range" run 2 solve --body height=9
check "body range named" err_has 'height must be between 0.3 and 2.5 m, got 9'
check "body share of height" run 2 body --body height=1.6,hip_width=0.6
check "body share named" err_has 'hip_width must be between 0.064 and 0.48 m (0.04 to 0.3 of the height 1.6 m), got 0.6'
check "body unknown field" run 2 body --body size=2
check "body unknown named" err_has 'unknown field size'
check "body not pairs" run 2 body --body 1.6
check "body not pairs said" err_has 'KEY=NUMBER'
check "body and urdf" run 2 solve --body height=1.6 --urdf "$tmp/big.urdf"
grep -v 'pen' "$tmp/big.urdf" >"$tmp/no_pen.urdf"
check "urdf without a pen" run 2 solve --urdf "$tmp/no_pen.urdf"
check "urdf fault named" err_has 'pen'
check "urdf fault one line" one_line

# Model uncertainty: the simulated robot differs from the model; said in the CSV's header.
check "walk --mismatch" run 0 walk --steps 4 --mismatch '[{"link": "trunk", "mass_scale": 1.15, "com_shift": [0.02, 0, 0]}]'
check "mismatch in the header" out_has '^# mismatch (the robot simulated, against the model): \[{"com_shift":\[0.02,0.0,0.0\]'
echo '[{"link": "tail"}]' >"$tmp/tail.json"
check "mismatch bad link" run 2 walk --mismatch "$tmp/tail.json"
check "mismatch bad link named" err_has "mismatch\[0\].link: the model has no link 'tail'"

echo "$passed passed, $failed failed"
((failed == 0))
