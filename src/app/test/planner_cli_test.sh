#!/usr/bin/env bash
# `goalkeeper bench planner` and `goalkeeper eval-prediction` end to end.
set -u
gk="$1"
# shellcheck source=check.sh
. "$(dirname "$0")/check.sh"

"$gk" bench planner --shots 12 --jobs 2 --json "$tmp/bp.json" >"$tmp/out" 2>"$tmp/err"
check "bench planner exits 0" test $? -eq 0
for key in '"planners"' '"seed": {' '"kalman": {' '"oracle": {' '"bands"' '"prediction_error_mm"' '"300"' '"200"' '"100"' \
  '"gap_to_oracle_points"' '"none": {' '"sighted": {' '"save_rate_ci95"' '"preset": "realistic"'; do
  check "bench JSON has $key" grep -q "$key" "$tmp/bp.json"
done
if command -v python3 >/dev/null; then
  check "bench JSON parses" python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert len(d["planners"]["kalman"]["bands"]) == 6' "$tmp/bp.json"
fi
# --preset chooses the world; an unknown one is refused by name.
"$gk" bench planner --shots 4 --preset hard --json "$tmp/bph.json" >"$tmp/outh" 2>"$tmp/errh"
check "bench planner --preset hard exits 0" test $? -eq 0
check "bench planner --preset hard says so" grep -q "preset hard" "$tmp/outh"
check "bench JSON names the preset" grep -q '"preset": "hard"' "$tmp/bph.json"
# The save-rate curves are drawn from that JSON; a file that is not a bench's is refused.
plot="$(dirname "$0")/../../../scripts/plot_bench.py"
if command -v python3 >/dev/null; then
  python3 "$plot" "$tmp/curves.svg" "$tmp/bph.json" 2>"$tmp/errplot"
  check "plot_bench.py draws the curves" grep -q "<polyline" "$tmp/curves.svg"
  echo '{"shots": 1}' >"$tmp/notbench.json"
  python3 "$plot" "$tmp/x.svg" "$tmp/notbench.json" 2>"$tmp/errplot"
  check "plot_bench.py refuses a JSON without planners" test $? -eq 2
fi
"$gk" bench planner --shots 4 --preset harder >/dev/null 2>"$tmp/errp"
check "an unknown --preset exits 2" test $? -eq 2
check "an unknown --preset is named" grep -q "harder" "$tmp/errp"
check "bench prints the save-rate table" grep -q "kalman-oracle" "$tmp/out"
check "bench prints the prediction table" grep -q "goal-line crossing error" "$tmp/out"

# A straight ball at 2 m/s slowing at 0.3 m/s^2, 60 samples a second, with a header line.
awk 'BEGIN { print "t,x,y"; for (k = 0; k < 60; k++) { t = k / 60; s = 2 * t - 0.15 * t * t; printf "%.5f,%.5f,%.5f\n", t, 2.0 - 0.98 * s, 0.1 - 0.2 * s } }' >"$tmp/track.csv"
"$gk" eval-prediction --track "$tmp/track.csv" --json "$tmp/ep.json" >"$tmp/out" 2>"$tmp/err"
check "eval-prediction exits 0" test $? -eq 0
check "eval-prediction prints horizons" grep -q "200 ms" "$tmp/out"
check "eval-prediction JSON" grep -q '"kalman_rms_mm"' "$tmp/ep.json"
# A track whose path holds a quote and a backslash still gives valid JSON (issue 18 item 9).
cp "$tmp/track.csv" "$tmp/a\"b\\c.csv"
"$gk" eval-prediction --track "$tmp/a\"b\\c.csv" --json "$tmp/ep_q.json" >"$tmp/out" 2>"$tmp/err"
check "eval-prediction with a quote in the path exits 0" test $? -eq 0
if command -v python3 >/dev/null; then
  check "eval-prediction with a quote in the path writes valid JSON" python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); assert d["track"].endswith("a\"b\\c.csv"), d["track"]' "$tmp/ep_q.json"
fi
# On a noise-free rolling ball the filter's model is exact: its 300 ms error is below the constant-speed line's.
if command -v python3 >/dev/null; then
  check "kalman beats the line on a decelerating ball" python3 -c '
import json, sys
h = [x for x in json.load(open(sys.argv[1]))["horizons"] if abs(x["horizon_s"] - 0.3) < 1e-9][0]
assert h["scored"] > 10 and h["kalman_rms_mm"] < h["seed_rms_mm"], h' "$tmp/ep.json"
fi

printf 't,x,y\n0,1,0\n0.1,0.9,zero\n' >"$tmp/bad.csv"
"$gk" eval-prediction --track "$tmp/bad.csv" >"$tmp/out" 2>"$tmp/err"
check "malformed track exits 2" test $? -eq 2
check "malformed track names file and line" grep -q "bad.csv:3" "$tmp/err"
printf '0,1,0\n0.1,0.9,0\n0.05,0.8,0\n' >"$tmp/back.csv"
"$gk" eval-prediction --track "$tmp/back.csv" >"$tmp/out" 2>"$tmp/err"
check "time going back is refused" grep -q "back.csv:3: t = 0.05 s does not follow" "$tmp/err"
"$gk" eval-prediction --track "$tmp/missing.csv" >"$tmp/out" 2>"$tmp/err"
check "missing track exits 2" test $? -eq 2
"$gk" eval-prediction --track "$tmp" >"$tmp/out" 2>"$tmp/err"
check "a directory is named as one" grep -q "is a directory" "$tmp/err"
# A mangled first data row is an error, not a header; a header after a comment is fine.
printf '0.0,1.0,zz\n0.1,0.9,0\n0.2,0.8,0\n' >"$tmp/first.csv"
"$gk" eval-prediction --track "$tmp/first.csv" >"$tmp/out" 2>"$tmp/err"
check "mangled first row names line 1" grep -q "first.csv:1:" "$tmp/err"
{ echo "# recorded on the lab felt"; cat "$tmp/track.csv"; } >"$tmp/commented.csv"
"$gk" eval-prediction --track "$tmp/commented.csv" >"$tmp/out" 2>"$tmp/err"
check "header after a comment is accepted" test $? -eq 0
# A ball at rest: nothing to score is said, not printed as zero error.
awk 'BEGIN { for (k = 0; k < 30; k++) printf "%.4f,1.0,0.0\n", k / 60 }' >"$tmp/rest.csv"
"$gk" eval-prediction --track "$tmp/rest.csv" >"$tmp/out" 2>"$tmp/err"
check "nothing scored exits 1" test $? -eq 1
check "nothing scored is explained" grep -q "no moment where both predictors" "$tmp/err"

# Issue 18 item 9: what eval-prediction read wrongly with exit 0.
# The same ball in other shapes: the reference result, its 300 ms line.
"$gk" eval-prediction --track "$tmp/track.csv" >"$tmp/ref" 2>&1
ref=$(grep " 300 ms" "$tmp/ref")
# A pandas index column: named in the header (unnamed), skipped; without a header, refused.
awk -F, 'NR == 1 { print ",t,x,y"; next } { print NR - 2 "," $0 }' "$tmp/track.csv" >"$tmp/index.csv"
"$gk" eval-prediction --track "$tmp/index.csv" >"$tmp/out" 2>"$tmp/err"
check "an unnamed index column is skipped" test "$(grep ' 300 ms' "$tmp/out")" = "$ref"
tail -n +2 "$tmp/index.csv" >"$tmp/index_bare.csv"
"$gk" eval-prediction --track "$tmp/index_bare.csv" >"$tmp/out" 2>"$tmp/err"
check "a bare index column exits 2" test $? -eq 2
check "a bare index column is named" grep -q "counts the rows" "$tmp/err"
# Columns in another order, by name; an unknown name is refused with the known ones.
awk -F, 'NR == 1 { print "y,x,time"; next } { print $3 "," $2 "," $1 }' "$tmp/track.csv" >"$tmp/order.csv"
"$gk" eval-prediction --track "$tmp/order.csv" >"$tmp/out" 2>"$tmp/err"
check "columns are taken by name" test "$(grep ' 300 ms' "$tmp/out")" = "$ref"
printf 't,x,y,speed\n0,1,0,2\n0.1,0.9,0,2\n0.2,0.8,0,2\n' >"$tmp/unknown.csv"
"$gk" eval-prediction --track "$tmp/unknown.csv" >"$tmp/out" 2>"$tmp/err"
check "an unknown column is refused by name" grep -q "unknown.csv:1: column 'speed' is not one of" "$tmp/err"
# Milliseconds taken for seconds: refused, and read when stated.
awk -F, 'NR == 1 { print; next } { printf "%.3f,%s,%s\n", $1 * 1000, $2, $3 }' "$tmp/track.csv" >"$tmp/ms.csv"
"$gk" eval-prediction --track "$tmp/ms.csv" >"$tmp/out" 2>"$tmp/err"
check "milliseconds as seconds exit 2" test $? -eq 2
check "milliseconds as seconds are named" grep -q "is t in milliseconds? Say so with --time-unit ms" "$tmp/err"
"$gk" eval-prediction --track "$tmp/ms.csv" --time-unit ms >"$tmp/out" 2>"$tmp/err"
check "--time-unit ms reads them" test $? -eq 0
awk -F, 'NR == 1 { print; next } { printf "%s,%.3f,%.3f\n", $1, $2 * 1000, $3 * 1000 }' "$tmp/track.csv" >"$tmp/mm.csv"
"$gk" eval-prediction --track "$tmp/mm.csv" >"$tmp/out" 2>"$tmp/err"
check "millimetres as metres are named" grep -q "Say so with --length-unit" "$tmp/err"
"$gk" eval-prediction --track "$tmp/mm.csv" --length-unit mm >"$tmp/out" 2>"$tmp/err"
check "--length-unit mm reads them" test $? -eq 0
# A 10 s gap: two parts, each scored as its own track, no line across the gap.
{ cat "$tmp/track.csv"; awk -F, 'NR > 1 { printf "%.5f,%s,%s\n", $1 + 11, $2, $3 }' "$tmp/track.csv"; } >"$tmp/gap.csv"
"$gk" eval-prediction --track "$tmp/gap.csv" --json "$tmp/gap.json" >"$tmp/out" 2>"$tmp/err"
check "a gap splits the track" grep -q "split into 2 parts at gaps over 0.5 s" "$tmp/out"
check "the parts are in the JSON" grep -q '"parts": 2' "$tmp/gap.json"
# Frames with no ball (empty x and y) and a covariance per row.
awk -F, 'NR == 1 { print "t,x,y,sigma"; next } NR % 7 == 0 { print $1 ",,,"; next } { print $0 ",0.002" }' "$tmp/track.csv" >"$tmp/noball.csv"
"$gk" eval-prediction --track "$tmp/noball.csv" --json "$tmp/noball.json" >"$tmp/out" 2>"$tmp/err"
check "frames with no ball are read" grep -q "frames with no ball" "$tmp/out"
check "frames with no ball are counted" grep -q '"no_ball_frames": 8' "$tmp/noball.json"
# A second of frames with no ball: where the ball was then is not drawn as a line across it.
awk 'BEGIN { print "t,x,y"; for (k = 0; k < 120; k++) { t = k / 60; s = 0.5 * t; if (k >= 40 && k < 100) printf "%.5f,,\n", t; else printf "%.5f,%.5f,%.5f\n", t, 2.0 - s, 0.1 } }' >"$tmp/blind.csv"
"$gk" eval-prediction --track "$tmp/blind.csv" --horizons 0.1 --json "$tmp/blind.json" >"$tmp/out" 2>"$tmp/err"
if command -v python3 >/dev/null; then
  check "no truth across a second without the ball" python3 -c '
import json, sys
h = json.load(open(sys.argv[1]))["horizons"][0]
assert h["seed_own_scored"] < 60, h' "$tmp/blind.json"
fi
printf 't,x,y\n0,1,0\n0.1,,0\n0.2,0.8,0\n' >"$tmp/half.csv"
"$gk" eval-prediction --track "$tmp/half.csv" >"$tmp/out" 2>"$tmp/err"
check "a half-empty row is refused" grep -q "half.csv:3: x and y must both be given" "$tmp/err"
# Each predictor is also scored on every moment it predicts, not only where both do.
if command -v python3 >/dev/null; then
  check "own scores are in the JSON" python3 -c '
import json, sys
for h in json.load(open(sys.argv[1]))["horizons"]:
    assert h["seed_own_scored"] >= h["scored"] and h["kalman_own_scored"] >= h["scored"], h' "$tmp/noball.json"
fi

finish
