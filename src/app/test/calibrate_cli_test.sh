#!/usr/bin/env bash
# `goalkeeper calibrate`, `calibrate solve` and `calibrate check` end to end on the simulated D435.
set -u
gk="$1"
# shellcheck source=check.sh
. "$(dirname "$0")/check.sh"

# A camera standing 1 cm, 1 and 2 degrees off its configured pose is found, written, and reread.
"$gk" calibrate --samples 40 --sim-pose -0.32,0.01,0.36,1,19,2 --out "$tmp/cal.yaml" \
  --save-measurements "$tmp/meas.yaml" >"$tmp/out" 2>"$tmp/err"
check "calibrate exits 0" test $? -eq 0
check "calibrate reports progress" grep -q "planes 40/40" "$tmp/err"
check "calibrate prints the rotation" grep -q "rotation matrix (camera to world)" "$tmp/out"
check "calibrate prints residuals" grep -q "transformed green centroid" "$tmp/out"
check "calibrate is within 2 mm of the simulated pose" awk '/against the simulated camera/ { found = 1; ok = ($8 + 0 < 2.0) } END { exit !(found && ok) }' "$tmp/out"
"$gk" config show --config "$tmp/cal.yaml" >"$tmp/shown" 2>"$tmp/err"
check "the calibrated configuration loads" test $? -eq 0
check "the calibrated pose is in it" grep -q "pitch_deg: 19" "$tmp/shown"

# solve from the saved measurements gives the same pose and writes the issue's keys.
"$gk" calibrate solve --measurements "$tmp/meas.yaml" --out "$tmp/solved.yaml" >"$tmp/out2" 2>"$tmp/err"
check "solve exits 0" test $? -eq 0
for key in rotation translation height roll pitch yaw transformed; do
  check "solve output has $key" grep -q "^$key:" "$tmp/solved.yaml"
done
check "solve repeats the collected solution" cmp -s <(grep "^translation" "$tmp/out") <(grep "^translation" "$tmp/out2")

# Bad measurement files are named by file, line and what is wrong.
printf 'planes:\n  - [0, -1, 0]\nballs: {}\ntruth: {}\n' >"$tmp/bad.yaml"
"$gk" calibrate solve --measurements "$tmp/bad.yaml" >"$tmp/out" 2>"$tmp/err"
check "short plane exits 2" test $? -eq 2
check "short plane is named with its line" grep -q "bad.yaml:2:5: planes: expected a list of 4 numbers" "$tmp/err"
sed 's/^  green: \[.*\]$//' "$tmp/meas.yaml" | awk '/^truth:/ { t = 1 } !(t && /green/)' >"$tmp/nogreen.yaml"
"$gk" calibrate solve --measurements "$tmp/nogreen.yaml" >"$tmp/out" 2>"$tmp/err"
check "a measured colour without truth exits 1" test $? -eq 1
check "a measured colour without truth is named" grep -q "green ball was measured but has no true position" "$tmp/err"
printf 'planes: []\nballs: {}\ntruth: {}\n' >"$tmp/empty.yaml"
"$gk" calibrate solve --measurements "$tmp/empty.yaml" >"$tmp/out" 2>"$tmp/err"
check "no plane is named" grep -q "no ground plane was measured" "$tmp/err"
"$gk" calibrate --camera nosuch >"$tmp/out" 2>"$tmp/err"
check "an unknown camera is named" grep -q -- "--camera nosuch: no camera of that name (configured: front)" "$tmp/err"

# Two cameras: the front one off its configured pose disagrees with the side one until calibrated.
cat >"$tmp/truth.yaml" <<'YAML'
camera:
  position: [-0.31, 0.02, 0.37]
  pitch_deg: 19.0
  roll_deg: 1.0
  yaw_deg: 2.0
extra_cameras:
  - name: side
    position: [0.2, 0.75, 0.45]
    pitch_deg: 25.0
    yaw_deg: -75.0
YAML
cat >"$tmp/belief.yaml" <<'YAML'
extra_cameras:
  - name: side
    position: [0.2, 0.75, 0.45]
    pitch_deg: 25.0
    yaw_deg: -75.0
YAML
"$gk" calibrate check --config "$tmp/belief.yaml" --truth-config "$tmp/truth.yaml" --samples 10 >"$tmp/out" 2>"$tmp/err"
check "uncalibrated cameras disagree (exit 1)" test $? -eq 1
check "the disagreement is explained" grep -q "recalibrate one of them" "$tmp/out"
"$gk" calibrate --config "$tmp/belief.yaml" --samples 40 --sim-pose -0.31,0.02,0.37,1,19,2 --out "$tmp/cal1.yaml" >"$tmp/out" 2>"$tmp/err"
check "front calibrated" test $? -eq 0
"$gk" calibrate check --config "$tmp/cal1.yaml" --truth-config "$tmp/truth.yaml" --samples 10 >"$tmp/out" 2>"$tmp/err"
check "calibrated cameras agree (exit 0)" test $? -eq 0

finish
