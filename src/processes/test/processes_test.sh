#!/usr/bin/env bash
# The report's Fig. 3 as separate processes on loopback multicast: `sim --lcm` (the world,
# frames out, servos on a pty), `vision`, `planner` and `arm`, against the single-process
# `goalkeeper sim` on the same shots. Then the planner is killed and restarted mid-run, and
# bad messages are injected into every channel.
#   processes_test.sh GOALKEEPER LCM_INJECT SHOTS SENSOR
# Real time (CTest label realtime): the checks of timing (frames kept, saves made in time)
# are judged only when the rest of the machine left the test its CPU; each phase prints the
# CPU it was given (check.sh: cpu_begin, cpu_end, check_rt).
set -u
gk=$1
inject=$2
shots=$3
sensor=$4
. "$(dirname "$0")/../../app/test/check.sh"
pids=()
cleanup_extra() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }

# A port of its own so that no other run on this machine hears us.
port=$((20000 + $$ % 20000))
# The receive buffer holds seconds of the small messages (detections, status, plans), so that
# none is lost while a process waits for a CPU: "a plan for every frame" is then deterministic.
url="udpm://239.255.76.67:$port?ttl=0&recv_buf_size=4194304"
frames_url="udpm://239.255.76.68:$((port + 2))?ttl=0&recv_buf_size=4194304"
if ! "$gk" planner --lcm-url "$url" --seconds 0.1 2>"$tmp/probe.err"; then
  if grep -q "cannot open the LCM provider" "$tmp/probe.err"; then
    echo "SKIP: LCM multicast does not open on this machine:"; cat "$tmp/probe.err"; exit 77
  fi
fi
rmem=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
if [ "$sensor" = rgbd ] && [ "$rmem" -lt 4194304 ]; then
  echo "NOTE: net.core.rmem_max is $rmem bytes, too small for 1.5 MB frames over udpm (lcm.frames_url);"
  echo "      running with detections instead of frames (sysctl -w net.core.rmem_max=4194304 to test vision)"
  sensor=detections
fi

# wait_for FILE SECONDS: until FILE exists.
wait_for() { for _ in $(seq $(( $2 * 10 ))); do [ -e "$1" ] && return 0; sleep 0.1; done; return 1; }
# wait_for_line FILE PATTERN SECONDS: until a line of FILE matches.
wait_for_line() { for _ in $(seq $(( $3 * 10 ))); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
json_int() { sed -n "s/^  \"$2\": \([0-9]*\),*$/\1/p" "$1" | head -1; }

# --- 1. Single process, the reference.
"$gk" sim --shots "$shots" --sensor "$sensor" --set sim.preset=realistic --quiet --json "$tmp/single.json" >"$tmp/single.out" 2>&1
check "single-process sim runs" test -s "$tmp/single.json"

echo "This test assumes the rest of the machine takes at most $rt_others_allowed cores while it runs;"
echo "on a machine busier than that its timing checks are reported, not judged."

# --- 2. Four processes, recorded by lcm-logger (everything but the frames).
cpu_begin
have_lcm_tools=yes
command -v lcm-logger >/dev/null && command -v lcm-logplayer >/dev/null || have_lcm_tools=
if [ -n "$have_lcm_tools" ]; then
  lcm-logger -q --lcm-url="$url" -c 'GK_(DETECTIONS|ARM_STATUS|PLAN|WORLD)' -f "$tmp/session.log" &
  logger=$!
  pids+=("$logger")
  # Its file exists once it runs; a second more for its subscription (as in 2b below).
  wait_for "$tmp/session.log" 30
  sleep 1
else
  echo "NOTE: lcm-logger / lcm-logplayer not installed (Debian liblcm-bin): the recording checks are skipped"
fi
"$gk" sim --lcm --lcm-url "$url" --set "lcm.frames_url=$frames_url" --set sim.preset=realistic --shots "$shots" --sensor "$sensor" --servo-link "$tmp/servos" --wait-arm 60 \
  --json "$tmp/multi.json" >"$tmp/sim.out" 2>"$tmp/sim.err" &
sim=$!
pids+=("$sim")
wait_for "$tmp/servos" 20
check "sim --lcm makes its servo link" test -L "$tmp/servos"
"$gk" planner --lcm-url "$url" >"$tmp/planner.out" 2>"$tmp/planner.err" &
pids+=($!)
planner=$!
if [ "$sensor" = rgbd ]; then
  "$gk" vision --lcm-url "$url" --set "lcm.frames_url=$frames_url" >"$tmp/vision.out" 2>"$tmp/vision.err" &
  vision=$!
  pids+=("$vision")
  wait_for_line "$tmp/vision.err" "frames from" 60
fi
# The sim starts its cameras when it hears the arm: the others listen first, so that the
# planner sees every frame (a sanitizer build takes seconds to start).
wait_for_line "$tmp/planner.err" "listening" 60
"$gk" arm --lcm-url "$url" --port "$tmp/servos" >"$tmp/arm.out" 2>"$tmp/arm.err" &
arm=$!
pids+=("$arm")
wait "$sim"
check "sim --lcm exits 0 after $shots shots" test $? -eq 0
# Upstream first: vision's last detections are on their way to the planner when it stops,
# and the planner, stopped next, plans on what was sent before its stop (planner_command.cpp).
if [ -n "${vision:-}" ]; then kill -INT "$vision" 2>/dev/null; wait "$vision"; check "vision exits 0" test $? -eq 0; fi
kill -INT "$planner" 2>/dev/null
wait "$planner"
check "the planner exits 0" test $? -eq 0
kill "$arm" 2>/dev/null
wait "$arm"
[ -n "$have_lcm_tools" ] && { sleep 0.3; kill -INT "$logger"; wait "$logger"; }
cpu_end "four processes"
cat "$tmp/sim.out"
single_on=$(json_int "$tmp/single.json" on_target)
single_saves=$(json_int "$tmp/single.json" saves)
multi_on=$(json_int "$tmp/multi.json" on_target)
multi_saves=$(json_int "$tmp/multi.json" saves)
echo "single process: $single_saves of $single_on on target saved; four processes: $multi_saves of $multi_on"
check "the same shots are on target" test "${single_on:-x}" = "${multi_on:-y}"
# Within statistical noise: no more short than two binomial standard deviations of the
# difference of two runs at the pooled save rate, plus one ball.
allowed=$(awk -v a="${single_saves:-0}" -v b="${multi_saves:-0}" -v n="${single_on:-1}" \
  'BEGIN { p = (a + b) / (2 * n); print int(2 * sqrt(2 * n * p * (1 - p)) + 1) }')
echo "allowed shortfall: $allowed"
check_rt "four processes save as well as one (within noise)" test $(( ${single_saves:-0} - ${multi_saves:-0} )) -le "$allowed"
planned=$(sed -n 's/.*planner: \([0-9]*\) frames.*/\1/p' "$tmp/planner.err")
if [ -n "${vision:-}" ]; then sent=$(sed -n 's/.*vision: \([0-9]*\) frames.*/\1/p' "$tmp/vision.err")
else sent=$(sed -n 's/^over LCM: \([0-9]*\) detection messages published.*/\1/p' "$tmp/sim.out"); fi
echo "detection frames: $sent sent, $planned planned on"
check "the planner planned on every detection frame" test "${planned:-0}" -gt 0 -a "${planned:-0}" = "${sent:-x}"
lag=$(sed -n 's/^real time: the world was at most \([0-9.]*\) ms behind.*/\1/p' "$tmp/sim.out")
echo "worst lag of the world behind the wall clock: $lag ms"
check "the sim reports how far it fell behind real time" test -n "$lag"
if [ -n "${vision:-}" ]; then
  check "vision detected balls in frames" grep -q "vision: [1-9][0-9]* frames, [1-9][0-9]* balls" "$tmp/vision.err"
  frames_out=$(sed -n 's/^over LCM: \([0-9]*\) frames published.*/\1/p' "$tmp/sim.out")
  dropped=$(sed -n 's/^over LCM: .* (\([0-9]*\) exposures dropped.*/\1/p' "$tmp/sim.out")
  echo "exposures dropped by the sim's render thread: $dropped"
  frames_in=$(sed -n 's/.*vision: \([0-9]*\) frames.*/\1/p' "$tmp/vision.err")
  echo "frames: $frames_out published, $frames_in detected"
  check_rt "vision took at least 95 % of the frames" test "$(( ${frames_in:-0} * 100 ))" -ge "$(( ${frames_out:-1} * 95 ))"
fi
check "the arm followed the planner" grep -q "following the planner" "$tmp/arm.err"
check "the arm stopped cleanly" grep -q "arm: stopping" "$tmp/arm.err"
for f in sim planner arm ${vision:+vision}; do
  check "$f: no crash" bash -c "! grep -qiE 'sanitizer|segmentation|terminate called|abort' '$tmp/$f.err'"
done

# --- 2b. The recording: `goalkeeper replay` reproduces the live planner's decisions, and
# lcm-logplayer played into a fresh `goalkeeper planner` makes them again.
if [ -n "$have_lcm_tools" ]; then
  "$gk" replay "$tmp/session.log" --json "$tmp/replay1.json" >"$tmp/replay1.out" 2>&1
  check "replay reads the session" test $? -eq 0
  tail -3 "$tmp/replay1.out"
  # The logger hears on the same multicast as the planner, with the same large receive
  # buffer: it misses nothing the planner heard.
  check "replay: every decision as the live planner's" grep -qE "decisions against the logged plans: ([0-9]+) of \1 the same" "$tmp/replay1.out"
  "$gk" replay "$tmp/session.log" --quiet --json "$tmp/replay2.json" >/dev/null 2>&1
  check "replay is deterministic (same bytes twice)" cmp -s "$tmp/replay1.json" "$tmp/replay2.json"
  cpu_begin
  url2="udpm://239.255.76.67:$((port + 1))?ttl=0&recv_buf_size=4194304"
  lcm-logger -q --lcm-url="$url2" -c 'GK_(DETECTIONS|ARM_STATUS|PLAN|WORLD)' -f "$tmp/played.log" &
  logger=$!
  pids+=("$logger")
  "$gk" planner --lcm-url "$url2" >"$tmp/planner_played.out" 2>"$tmp/planner_played.err" &
  planner=$!
  pids+=("$planner")
  wait_for_line "$tmp/planner_played.err" "listening" 30
  # lcm-logger says nothing when it is ready: its file exists once it runs; a second more
  # for its subscription, or it misses the first messages played (it did once, under load).
  wait_for "$tmp/played.log" 30
  sleep 1
  lcm-logplayer --lcm-url="$url2" -e '^GK_(DETECTIONS|ARM_STATUS)$' -s 2 "$tmp/session.log" >/dev/null
  sleep 0.5  # the last messages played are still on their way; the planner's drain is the second guard
  kill -INT "$planner"
  wait "$planner"
  check "the played-back planner exits 0" test $? -eq 0
  sleep 0.3
  kill -INT "$logger"
  wait "$logger"
  cpu_end "lcm-logplayer into a fresh planner"
  "$gk" replay "$tmp/played.log" --quiet --json "$tmp/replay3.json" >"$tmp/replay3.out" 2>&1
  tail -3 "$tmp/replay3.out"
  # The live plans equal replay1's decisions (checked above) and the played-back planner's
  # plans equal replay3's (below); replay1 and replay3 deciding the same closes the chain.
  check_rt "lcm-logplayer into the planner: the same decisions as live" \
    cmp -s <(grep '"t":' "$tmp/replay1.json") <(grep '"t":' "$tmp/replay3.json")
  check_rt "lcm-logplayer into the planner: a plan for every frame" grep -qE "([0-9]+) detection frames planned on, .* \1 logged plans" "$tmp/replay3.out"
  check_rt "lcm-logplayer into the planner: its plans are the replay's" \
    grep -qE "decisions against the logged plans: ([0-9]+) of \1 the same" "$tmp/replay3.out"
  check "a log that is not one is refused" bash -c "! '$gk' replay '$tmp/sim.out' >/dev/null 2>'$tmp/bad.err' && grep -q 'sync word' '$tmp/bad.err'"
fi

# --- 3. The planner killed and restarted mid-run; bad messages on every channel.
restart_shots=10
cpu_begin
"$gk" sim --lcm --lcm-url "$url" --shots "$restart_shots" --sensor detections --servo-link "$tmp/servos2" --wait-arm 60 \
  --json "$tmp/restart.json" >"$tmp/sim2.out" 2>"$tmp/sim2.err" &
sim=$!
pids+=("$sim")
wait_for "$tmp/servos2" 20
"$gk" planner --lcm-url "$url" >"$tmp/planner2a.out" 2>"$tmp/planner2a.err" &
planner=$!
pids+=("$planner")
"$gk" arm --lcm-url "$url" --port "$tmp/servos2" >"$tmp/arm2.out" 2>"$tmp/arm2.err" &
arm=$!
pids+=("$arm")
# Idle (no frames in this run) but listening: it must refuse the bad frames.
"$gk" vision --lcm-url "$url" --set "lcm.frames_url=$frames_url" >"$tmp/vision2.out" 2>"$tmp/vision2.err" &
vision=$!
pids+=("$vision")
# Kill it hard once shot 3 is over, so that it dies between frames of shot 4.
for _ in $(seq 600); do grep -q "^shot    3" "$tmp/sim2.out" && break; sleep 0.1; done
kill -KILL "$planner"
wait "$planner" 2>/dev/null
sleep 1.5
"$gk" planner --lcm-url "$url" >"$tmp/planner2b.out" 2>"$tmp/planner2b.err" &
planner=$!
pids+=("$planner")
wait_for_line "$tmp/planner2b.err" "listening" 30
sleep 0.2
"$inject" "$url" "$frames_url"
check "lcm_inject sends its bad messages and hostile fragments" test $? -eq 0
wait "$sim"
check "sim --lcm runs through the planner's restart" test $? -eq 0
# liblcm 1.3.1 dies of the hostile LC03 fragment without the receive filter (lcm_guard.hpp).
for who in planner arm vision; do
  check "the $who survived the hostile LC03 fragment" kill -0 "${!who}"
done
kill -INT "$planner" "$vision"
wait "$planner" "$vision"
kill "$arm"
wait "$arm"
cpu_end "planner restart"
cat "$tmp/sim2.out"
check "the arm went home without plans" grep -q "no plan for .* the arm goes home" "$tmp/arm2.err"
check "the arm came back to the restarted planner" grep -q "plans are back" "$tmp/arm2.err"
check "the arm refused the bad plans with a log line" grep -q "GK_PLAN: message refused" "$tmp/arm2.err"
check "the sim refused the bad arm status with a log line" grep -q "GK_ARM_STATUS: message refused" "$tmp/sim2.err"
check "the restarted planner planned" grep -q "planner: [1-9][0-9]* frames" "$tmp/planner2b.err"
check "the planner refused the bad detections with a log line" grep -q "GK_DETECTIONS: message refused" "$tmp/planner2b.err"
check "the planner refused the hostile ball count" grep -q "num_balls -1 is outside" "$tmp/planner2b.err"
check "the planner refused the bad arm status with a log line" grep -q "GK_ARM_STATUS: message refused" "$tmp/planner2b.err"
check "vision refused the bad frames with a log line" grep -q "GK_FRAMES: message refused" "$tmp/vision2.err"
check "vision refused the short frame naming the image" grep -q "color has 100 bytes" "$tmp/vision2.err"
# Shots 6 to 10 are well after the restart: saved as in an undisturbed run.
late=$(awk '/^shot +([6-9]|10) / && /on target/ { on++ } /^shot +([6-9]|10) / && /SAVED/ { saved++ } END { printf "%d %d", saved, on }' "$tmp/sim2.out")
echo "after the restart: saved, on target = $late"
check "shots after the restart: several on target" test "${late#* }" -ge 3
check_rt "shots after the restart: every one on target saved" test "${late% *}" = "${late#* }"
for f in sim2 arm2 planner2b vision2; do
  check "$f: no crash" bash -c "! grep -qiE 'sanitizer|segmentation|terminate called|abort' '$tmp/$f.err'"
done
finish
