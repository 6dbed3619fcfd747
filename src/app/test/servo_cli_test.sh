#!/usr/bin/env bash
# End-to-end checks of `goalkeeper servo` against `goalkeeper servo emulate` on a pty.
# Usage: servo_cli_test.sh /path/to/goalkeeper
set -u
gk=$1
emu_pid=""
# shellcheck source=check.sh
. "$(dirname "$0")/check.sh"
cleanup_extra() {
  [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null && wait "$emu_pid" 2>/dev/null
  return 0
}

# Generous timeouts: the emulator is a thread on a shared (and maybe sanitised)
# machine, where 100 ms stalls happen. Each id scanned that has no servo costs one.
t=(--timeout-ms 300)

# Two MX-28 on 1.0, an AX-12A, and an MX-28 on 2.0 firmware, at 1 Mbps.
"$gk" servo emulate --models mx28:1,mx28:2,ax12:3,mx28v2:4 --baud 1000000 --seconds 120 >"$tmp/emu" 2>"$tmp/emu.err" &
emu_pid=$!
for _ in $(seq 100); do [ -s "$tmp/emu" ] && break; sleep 0.05; done
pty=$(head -n 1 "$tmp/emu")
check "emulate prints a pty path first" test -c "$pty"

# scan: one line per servo, id, model and protocol.
"$gk" servo scan --port "$pty" --baud 1000000 --max-id 6 "${t[@]}" >"$tmp/scan" 2>"$tmp/err"
check "scan exits 0" test $? -eq 0
check "scan lists 4 servos" test "$(wc -l <"$tmp/scan")" -eq 4
check "scan: id 1" grep -qx "id 1: MX-28, protocol 1.0" "$tmp/scan"
check "scan: id 3" grep -qx "id 3: AX-12A, protocol 1.0" "$tmp/scan"
check "scan: id 4" grep -qx "id 4: MX-28(2.0), protocol 2.0" "$tmp/scan"

# read and write by item name; the emulated servos start centred.
"$gk" servo read --port "$pty" --id 1 present_position "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "read exits 0" test $? -eq 0
check "read prints the value and degrees" grep -q "present_position = 2048 (180.2 deg)" "$tmp/out"
"$gk" servo read --port "$pty" --id 4 model_number "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "read over 2.0" grep -qx "model_number = 30" "$tmp/out"
"$gk" servo write --port "$pty" --id 3 torque_enable 1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "write exits 0" test $? -eq 0
"$gk" servo write --port "$pty" --id 3 goal_position 700 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "write goal" grep -q "goal_position = 700" "$tmp/out"
ok=0
for _ in $(seq 40); do
  "$gk" servo read --port "$pty" --id 3 present_position "${t[@]}" >"$tmp/out" 2>/dev/null
  grep -q "present_position = 700 " "$tmp/out" && { ok=1; break; }
  sleep 0.05
done
check "the AX-12A moves to its goal" test $ok -eq 1

# Refusals: a value out of range and an unknown item are usage errors (2), named.
"$gk" servo write --port "$pty" --id 1 goal_position 5000 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "out of range exits 2" test $? -eq 2
check "out of range is explained" grep -q "goal_position = 5000 is outside 0 .. 4095" "$tmp/err"
"$gk" servo read --port "$pty" --id 1 goal_positon "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "unknown item exits 2" test $? -eq 2
check "unknown item lists the items" grep -q "has no item 'goal_positon'; it has: model_number" "$tmp/err"
"$gk" servo read --port "$pty" --id 9 present_position "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "missing servo exits 1" test $? -eq 1
check "missing servo says so" grep -q "no servo answers at id 9" "$tmp/err"
"$gk" servo write --port "$pty" --id 4 torque_enable 1 "${t[@]}" >/dev/null 2>&1
"$gk" servo write --port "$pty" --id 4 return_delay_time 0 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "EEPROM with torque on exits 1" test $? -eq 1
check "EEPROM with torque on is explained" grep -q "torque_enable = 0" "$tmp/err"

# set-id and set-baud, checked by scanning again.
"$gk" servo set-id --port "$pty" --id 2 5 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "set-id exits 0" test $? -eq 0
check "set-id reports" grep -qx "id 2 -> 5" "$tmp/out"
"$gk" servo set-id --port "$pty" --id 5 1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "set-id to a taken id exits 1" test $? -eq 1
"$gk" servo set-baud --port "$pty" --id 1 57600 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "set-baud exits 0" test $? -eq 0
check "set-baud reports" grep -qx "id 1: 1000000 -> 57600 bps (baud_rate = 34)" "$tmp/out"
"$gk" servo scan --port "$pty" --baud 57600 --protocol 1 --max-id 6 "${t[@]}" >"$tmp/scan" 2>"$tmp/err"
check "at 57600 only id 1 answers" test "$(cat "$tmp/scan")" = "id 1: MX-28, protocol 1.0"
"$gk" servo scan --port "$pty" --baud 1000000 --protocol 1 --max-id 6 "${t[@]}" >"$tmp/scan" 2>"$tmp/err"
check "at 1 Mbps ids 3 and 5 answer" test "$(tr '\n' ' ' <"$tmp/scan")" = "id 3: AX-12A, protocol 1.0 id 5: MX-28, protocol 1.0 "
"$gk" servo set-baud --port "$pty" --id 3 2000000 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "a baud the AX-12A lacks exits 2" test $? -eq 2

# A port that is not there: exit 1, naming it.
"$gk" servo scan --port "$tmp/nope" >"$tmp/out" 2>"$tmp/err"
check "missing port exits 1" test $? -eq 1
check "missing port is named" grep -q "$tmp/nope" "$tmp/err"
"$gk" servo emulate --models xm430:1 --seconds 1 >"$tmp/out" 2>"$tmp/err"
check "unknown model exits 2" test $? -eq 2
"$gk" servo items mx28 >"$tmp/out" 2>"$tmp/err"
check "items lists the control table" grep -q " 30  2  RW  goal_position" "$tmp/out"

kill "$emu_pid" 2>/dev/null
wait "$emu_pid"
check "emulate stops cleanly on SIGTERM" test $? -eq 0
emu_pid=""

# --- servo home: bring-up, ready pose, hold, home, torque off, on the report's arm.
start_emu() {  # start_emu EMULATE-ARGS...: a fresh emulator; sets emu_pid and pty
  [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null && wait "$emu_pid" 2>/dev/null
  : >"$tmp/emu"
  "$gk" servo emulate --baud 1000000 --seconds 120 "$@" >"$tmp/emu" 2>"$tmp/emu.err" &
  emu_pid=$!
  for _ in $(seq 100); do [ -s "$tmp/emu" ] && break; sleep 0.05; done
  pty=$(head -n 1 "$tmp/emu")
}
arm=(--models mx28:1,mx28:2,ax12:3)

# --seconds: holds, then takes the same shutdown path as Ctrl-C.
start_emu "${arm[@]}"
"$gk" servo home --port "$pty" --seconds 1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "home --seconds exits 0" test $? -eq 0
check "home reaches the ready pose" grep -q "at the ready pose" "$tmp/err"
check "home holds for --seconds" grep -q "holding the ready pose for 1 s" "$tmp/err"
check "home moves to the home pose" grep -q "at the home pose" "$tmp/err"
check "home ends with torque off" grep -q "torque off; stopped" "$tmp/err"
"$gk" servo read --port "$pty" --id 2 torque_enable "${t[@]}" >"$tmp/out" 2>/dev/null
check "the elbow is limp after home" grep -qx "torque_enable = 0" "$tmp/out"
"$gk" servo read --port "$pty" --id 2 present_position "${t[@]}" >"$tmp/out" 2>/dev/null
# Within the 1 degree (11 ticks) that `home` counts as arrived: how far it has settled
# beyond that by the time of the read depends on the machine's load.
check "the elbow is at joint zero (tick 2048 +- 11)" awk '$1 == "present_position" { found = 1; ok = ($3 >= 2037 && $3 <= 2059) } END { exit !(found && ok) }' "$tmp/out"

# Ctrl-C (SIGINT) while holding: home, torque off, exit 0.
"$gk" servo home --port "$pty" "${t[@]}" >"$tmp/out" 2>"$tmp/err" &
home_pid=$!
for _ in $(seq 200); do grep -q "holding the ready pose" "$tmp/err" && break; sleep 0.05; done
check "home holds until Ctrl-C" grep -q "holding the ready pose; Ctrl-C" "$tmp/err"
kill -INT "$home_pid"
wait "$home_pid"
check "home exits 0 after SIGINT" test $? -eq 0
check "SIGINT is named" grep -q "SIGINT: homing, then torque off" "$tmp/err"
check "SIGINT ends with torque off at home" grep -q "torque off; stopped" "$tmp/err"
"$gk" servo read --port "$pty" --id 1 torque_enable "${t[@]}" >"$tmp/out" 2>/dev/null
check "the shoulder is limp after SIGINT" grep -qx "torque_enable = 0" "$tmp/out"

# A servo overloading while the arm holds: stop, torque off, the servo and error named, exit 1.
start_emu "${arm[@]}" --fault 2:overload@2.5
"$gk" servo home --port "$pty" --seconds 60 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "an overload exits 1" test $? -eq 1
check "the overload names the servo" grep -q "elbow (id 2, MX-28).*overload" "$tmp/err"
check "the overload is followed by torque off" grep -q "switching torque off\|torque off on every joint" "$tmp/err"
check "no homing after the overload" test "$(grep -c "at the home pose" "$tmp/err")" -eq 0

# Faults present at bring-up: input voltage on the wrist, a shoulder that never answers.
start_emu "${arm[@]}" --fault 3:voltage
"$gk" servo home --port "$pty" --seconds 1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "a voltage error exits 1" test $? -eq 1
check "the voltage error names the wrist" grep -q "wrist (id 3, AX-12A).*input_voltage" "$tmp/err"
start_emu "${arm[@]}" --fault 1:noreply
"$gk" servo home --port "$pty" --seconds 1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "a silent servo exits 1" test $? -eq 1
check "the silent servo is named" grep -q "shoulder (id 1, MX-28): no servo answers" "$tmp/err"

# Bad configuration or usage: exit 2 before the bus is touched.
"$gk" servo home --port "$pty" --set arm.ready.x=0.5 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "an unreachable ready pose exits 2" test $? -eq 2
check "the ready pose is named" grep -q "arm.ready" "$tmp/err"
"$gk" servo home --port "$pty" --set arm.home.shoulder_deg=110 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "a home pose in a keep-out zone exits 2" test $? -eq 2
check "the keep-out is explained" grep -q "arm.home .* is in a keep-out zone: elbow at x = -0.034 m" "$tmp/err"
"$gk" servo home --port "$pty" --set arm.nope=1 "${t[@]}" >"$tmp/out" 2>"$tmp/err"
check "an unknown key exits 2" test $? -eq 2
"$gk" servo emulate "${arm[@]}" --fault 7:overload --seconds 1 >"$tmp/out" 2>"$tmp/err"
check "a fault on a missing id exits 2" test $? -eq 2
# Every reply fault of the emulator is chosen from the command line (issue 18 item 17), and
# a client reading through it is told which.
for fault in "badchecksum:corrupt reply" "dropbyte:corrupt reply"; do
  kind=${fault%%:*}
  said=${fault#*:}
  "$gk" servo emulate --models mx28:1 --fault "1:$kind" --seconds 5 >"$tmp/emu_f.out" 2>"$tmp/emu_f.err" &
  femu=$!
  for _ in $(seq 50); do [ -s "$tmp/emu_f.out" ] && break; sleep 0.1; done
  fpty=$(head -1 "$tmp/emu_f.out")
  "$gk" servo read --port "$fpty" --id 1 --protocol 1 present_position >"$tmp/out" 2>"$tmp/err"
  check "--fault 1:$kind: a read through it fails" test $? -ne 0
  check "--fault 1:$kind: the failure says why" grep -qi "$said" "$tmp/err"
  kill "$femu" 2>/dev/null
  wait "$femu" 2>/dev/null
done

# The client-side control cycle against the wire time (issue 18 item 16): it runs and says both.
"$gk" bench servo --cycles 50 --protocol 2 >"$tmp/bs.out" 2>"$tmp/bs.err"
check "bench servo exits 0" test $? -eq 0
check "bench servo gives the wire time" grep -q "wire time of one cycle" "$tmp/bs.out"
check "bench servo gives the client-side cycle" grep -q "client-side cycle, ms: median" "$tmp/bs.out"
"$gk" bench servo --cycles 5 >/dev/null 2>"$tmp/bs.err"
check "bench servo refuses too few cycles" grep -q "fewer than 10" "$tmp/bs.err"

echo "servo_cli_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
