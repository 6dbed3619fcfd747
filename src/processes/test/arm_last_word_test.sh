#!/usr/bin/env bash
# The arm's last word (issue 18 item 1): `goalkeeper arm` holding the ready pose on emulated
# servos is killed, and every servo must be left with its torque off: SIGKILL of the arm
# process (its supervising parent speaks), SIGSEGV (its fatal-signal handler and the parent),
# and the hostile LCM datagram, which it must survive. The control: with the supervisor
# stopped, killing both leaves the torque on, which shows that the check reads the servos;
# on MX-28s with 2.0 firmware their bus watchdog then stops them within 100 ms (issue 18
# item 1), which the same kill on 1.0 servos, without one, cannot.
#   arm_last_word_test.sh GOALKEEPER LCM_INJECT
set -u
gk=$1
inject=$2
. "$(dirname "$0")/../../app/test/check.sh"
pids=()
cleanup_extra() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; wait 2>/dev/null; }
port=$((20000 + ($$ + 7) % 20000))
url="udpm://239.255.76.67:$port?ttl=0"
if ! "$gk" planner --lcm-url "$url" --seconds 0.1 2>"$tmp/probe.err"; then
  if grep -q "cannot open the LCM provider" "$tmp/probe.err"; then
    echo "SKIP: LCM multicast does not open on this machine:"; cat "$tmp/probe.err"; exit 77
  fi
fi
wait_for_line() { for _ in $(seq $(( $3 * 10 ))); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
torque() {  # torque PTY ID: the servo's torque_enable, or "?" if it does not answer
  "$gk" servo read --port "$1" --id "$2" torque_enable 2>/dev/null | sed -n 's/^torque_enable = \([0-9]*\)$/\1/p' | grep . || echo "?"
}
item() {  # item PTY ID NAME: a 2.0 servo's item, or "?"
  "$gk" servo read --port "$1" --id "$2" --protocol 2 "$3" 2>/dev/null | sed -n "s/^$3 = \(-\{0,1\}[0-9]*\).*/\1/p" | grep . || echo "?"
}

for case in KILL SEGV datagram both both2; do
  models=mx28:1,mx28:2,ax12:3
  protocol=1
  [ "$case" = both2 ] && models=mx28v2:1,mx28v2:2,ax12:3 && protocol=2
  "$gk" servo emulate --models "$models" >"$tmp/emu.out" 2>"$tmp/emu.err" &
  emu=$!
  pids+=("$emu")
  for _ in $(seq 100); do [ -s "$tmp/emu.out" ] && break; sleep 0.1; done
  pty=$(head -1 "$tmp/emu.out")
  "$gk" arm --lcm-url "$url" --port "$pty" --protocol "$protocol" >"$tmp/arm.out" 2>"$tmp/arm.err" &
  arm=$!
  pids+=("$arm")
  if ! wait_for_line "$tmp/arm.err" "^info: arm on" 30; then
    check "$case: the arm comes up" false
    cat "$tmp/arm.err"
    kill -KILL "$arm" "$emu" 2>/dev/null
    wait "$arm" "$emu" 2>/dev/null
    continue
  fi
  worker=$(pgrep -P "$arm" | head -1)
  check "$case: the arm runs under its supervisor" test -n "$worker"
  case $case in
    KILL | SEGV)
      kill "-$case" "$worker"
      wait "$arm"
      rc=$?
      sig=$([ "$case" = KILL ] && echo 9 || echo 11)
      check "$case: the supervisor exits as the arm died (128 + $sig)" test "$rc" -eq $((128 + sig))
      check "$case: the supervisor says torque went off" grep -q "died of .*torque off sent to every servo" "$tmp/arm.err"
      expect=0 ;;
    datagram)
      "$inject" "$url" "$url" >/dev/null
      sleep 1
      check "datagram: the arm survives the hostile LC03 fragment" kill -0 "$worker"
      kill "$arm"
      wait "$arm"
      check "datagram: then stops cleanly on SIGTERM" test $? -eq 0
      expect=0 ;;
    both | both2)
      # Stopped, the supervisor cannot speak: then both die (the worker first, so that it
      # does not take its parent's death for a stop and park the arm).
      kill -STOP "$arm"
      kill -KILL "$worker"
      sleep 0.3
      kill -KILL "$arm"
      wait "$arm" 2>/dev/null
      sleep 0.3
      expect=1 ;;
  esac
  if [ "$case" = both2 ]; then
    # Torque stays on (nobody said otherwise), but the MX-28s heard nothing and stopped:
    # without the driver arming it, Bus Watchdog would read 0.
    for id in 1 2; do
      check "both2: servo $id bus_watchdog tripped (-1)" test "$(item "$pty" "$id" bus_watchdog)" = "-1"
    done
  else
    for id in 1 2 3; do
      check "$case: servo $id torque_enable is $expect" test "$(torque "$pty" "$id")" = "$expect"
    done
  fi
  kill "$emu" 2>/dev/null
  wait "$emu" 2>/dev/null
done
echo "arm_last_word: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
