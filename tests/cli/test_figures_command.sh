#!/usr/bin/env bash
# `bopbop figures --out DIR` as a user runs it: every file is there with data in it, the images
# are real PNG and SVG, figures.json carries every figure's series for the web, and a missing
# --out is a usage error.
#   tests/cli/test_figures_command.sh path/to/bopbop
set -u
bopbop=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$tmp/figures
passed=0 failed=0

check() {  # check NAME CONDITION-COMMAND...
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
data_rows() { grep -v '^#' "$1" | tail -n +2 | grep -c .; }  # lines after the header, comments aside
is_png() { [[ $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]; }

check "figures runs" "$bopbop" figures --out "$out" --jobs 2
for n in 4 5 6 7; do
  f=$out/figure_$n
  check "figure $n csv has rows" test "$(data_rows "$f.csv")" -gt 20
  check "figure $n csv header" bash -c "grep -v '^#' '$f.csv' | head -1 | grep -q '^step_period,step_length,'"
  check "figure $n script" grep -q "figure_$n.csv" "$f.gp"
  check "figure $n png" is_png "$f.png"
  check "figure $n png not empty" test "$(stat -c %s "$f.png")" -gt 10000
  check "figure $n svg" grep -q '<svg' "$f.svg"
  check "figure $n svg names the paper's figure" grep -q "Figure $n" "$f.svg"
done
check "claims" test "$(data_rows "$out/claims.csv")" -eq 6
check "zmp table" bash -c "grep -v '^#' '$out/zmp_schedule.csv' | sed -n '2p;4p' | tr '\n' ' ' | grep -q '^0.2,-0.02,0 1,0.035,0 $'"
check "figures.json" python3 -c '
import json, sys
doc = json.load(open(sys.argv[1]))
figures = doc["figures"]
assert [f["number"] for f in figures] == [4, 5, 6, 7], [f["number"] for f in figures]
for f in figures:
    assert f["panels"], f["id"]
    for p in f["panels"]:
        assert p["series"], f["id"]
        for s in p["series"]:
            assert len(s["x"]) == len(s["y"]) > 20, (f["id"], s["label"])
assert len(figures[0]["panels"][0]["series"]) == 6      # six step periods in Figure 4
assert len(figures[2]["panels"][0]["series"]) == 5      # five step lengths in Figure 6
assert "y2_label" in figures[1]["panels"][0] and "y2_label" in figures[3]["panels"][0]
assert len(doc["claims"]) == 6 and doc["infeasible"] == []
assert doc["reference_gait"]["step_length"] == 0.204
' "$out/figures.json"

check "figures --help" bash -c "'$bopbop' figures --help | grep -q -- '--out DIR'"
"$bopbop" figures >"$tmp/stdout" 2>"$tmp/stderr"
check "no --out exits 2" test $? -eq 2
check "no --out says why" grep -q -- '--out DIR is required' "$tmp/stderr"

echo "$passed passed, $failed failed"
((failed == 0))
