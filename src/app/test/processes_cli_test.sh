#!/usr/bin/env bash
# The process commands' edges: `goalkeeper run` on a recording against emulated servos,
# and the clear errors for a missing port, log or recording and an arm that never answers.
#   processes_cli_test.sh GOALKEEPER SHARED_DIR
set -u
gk=$1
shared=$2
. "$(dirname "$0")/check.sh"
emu=
cleanup_extra() { [ -n "$emu" ] && kill "$emu" 2>/dev/null; wait 2>/dev/null; }
port=$((40000 + $$ % 20000))
url="udpm://239.255.76.67:$port?ttl=0"

bag="$shared/data/realsense/single_depth_color_640x480.bag"
if [ -f "$bag" ]; then
  "$gk" servo emulate --models mx28:1,mx28:2,ax12:3 --baud 1000000 --seconds 60 >"$tmp/emu.out" 2>"$tmp/emu.err" &
  emu=$!
  for _ in $(seq 50); do [ -s "$tmp/emu.out" ] && break; sleep 0.1; done
  pty=$(head -1 "$tmp/emu.out")
  "$gk" run --bag "$bag" --port "$pty" >"$tmp/run.out" 2>"$tmp/run.err"
  check "run: exits 0 at the end of the recording" test $? -eq 0
  check "run: every frame detected and planned on" grep -q "run: 2 frames, .* 2 frames planned on" "$tmp/run.err"
  check "run: the arm followed the planner, then torque off" bash -c "grep -q 'following the planner' '$tmp/run.err' && grep -q 'torque off; stopped' '$tmp/run.err'"
  "$gk" vision --bag "$bag" --lcm-url "$url" >"$tmp/vision.out" 2>"$tmp/vision.err"
  check "vision --bag: 2 frames published" grep -q "vision: 2 frames" "$tmp/vision.err"
  # The recording's own intrinsics are the detector's; configured ones that differ are named.
  "$gk" vision --bag "$bag" --lcm-url "$url" --set camera.depth.fx=500 >"$tmp/vision.out" 2>"$tmp/vision_fx.err"
  check "vision --bag: other configured intrinsics are named" grep -q "the recording's depth intrinsics (640x480, fx 390.43.*differ from camera.depth's (640x480, fx 500.00.*detecting with the recording's" "$tmp/vision_fx.err"
  check "vision --bag: the recording's intrinsics detect as before" test "$(grep -o 'vision: .*' "$tmp/vision_fx.err")" = "$(grep -o 'vision: .*' "$tmp/vision.err")"
  kill "$emu"
  wait "$emu" 2>/dev/null
  emu=
else
  echo "SKIP: $bag is absent: the recording checks of run and vision --bag are skipped"
fi

# `calibrate --publish` into a running vision process: it takes the camera's new pose.
"$gk" vision --lcm-url "$url" --seconds 60 >"$tmp/vcal.out" 2>"$tmp/vcal.err" &
vcal=$!
for _ in $(seq 100); do grep -q "frames from" "$tmp/vcal.err" 2>/dev/null && break; sleep 0.1; done
"$gk" calibrate --samples 20 --sim-pose -0.32,0.01,0.36,1,19,2 --set "lcm.url=$url" --publish >"$tmp/cal.out" 2>&1
check "calibrate --publish exits 0" test $? -eq 0
check "calibrate --publish says so" grep -q "published camera front's calibration on GK_CALIBRATION" "$tmp/cal.out"
for _ in $(seq 50); do grep -q "calibrated: at" "$tmp/vcal.err" && break; sleep 0.1; done
kill -INT "$vcal"
wait "$vcal"
check "vision took the published calibration" grep -q "GK_CALIBRATION: camera 'front' calibrated: at (-0.3[12]" "$tmp/vcal.err"

"$gk" arm --port /nonexistent/ttyUSB9 --lcm-url "$url" >/dev/null 2>"$tmp/arm.err"
check "arm: a missing port exits 1" test $? -eq 1
check "arm: the error names the port" grep -q -- "--port /nonexistent/ttyUSB9" "$tmp/arm.err"
"$gk" replay "$tmp/none.log" >/dev/null 2>"$tmp/replay.err"
check "replay: a missing log exits 2" test $? -eq 2
check "replay: the error names the log" grep -q "none.log: cannot open" "$tmp/replay.err"
head -c 5000 /dev/urandom >"$tmp/junk.bag"
"$gk" vision --bag "$tmp/junk.bag" --lcm-url "$url" >/dev/null 2>"$tmp/vbag.err"
check "vision: a corrupt recording exits 1" test $? -eq 1
check "vision: the error names the recording" grep -q "junk.bag" "$tmp/vbag.err"
"$gk" sim --lcm --lcm-url "$url" --shots 1 --wait-arm 1 >"$tmp/sim.out" 2>"$tmp/sim.err"
check "sim --lcm: no arm within --wait-arm exits 1" test $? -eq 1
check "sim --lcm: it says what it waited for" grep -q "no arm status on GK_ARM_STATUS within --wait-arm 1 s" "$tmp/sim.err"
"$gk" planner --lcm-url "bogus://x" --seconds 0.1 >/dev/null 2>"$tmp/url.err"
check "planner: a bad LCM URL exits 1" test $? -eq 1
check "planner: the error names the URL" grep -q "bogus://x" "$tmp/url.err"
"$gk" arm --port /dev/null --protocol 3 >/dev/null 2>"$tmp/proto.err"
check "arm: --protocol 3 is refused" test $? -eq 2
finish
