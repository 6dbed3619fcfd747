# Sourced by the end-to-end scripts: a temporary folder and a counted `check NAME COMMAND...`.
# The caller sets gk (the binary) and may add to the EXIT trap through cleanup_extra.
tmp=$(mktemp -d)
cleanup_extra() { :; }
trap 'cleanup_extra; rm -rf "$tmp"' EXIT
passed=0
failed=0
unjudged=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}

# --- Real-time phases and the CPU they were given.
# A real-time test assumes the machine's other work leaves it the CPU it needs: it judges
# its timing checks only when the rest of the machine took at most rt_others_allowed cores
# on average over the phase. cpu_begin and cpu_end bracket a phase whose processes have all
# been waited for by cpu_end (`times` counts only waited-for children). cpu_end prints what
# the test's own processes used, what everything else used (/proc/stat's busy time less
# ours: other programs, and the kernel's own work such as loopback traffic), and the
# headroom left, and sets rt_busy when the machine could not give the test its CPU.
rt_others_allowed=${GK_RT_OTHERS_ALLOWED:-0.35}  # cores
rt_busy=
_children_cpu() {  # _children_cpu VAR: seconds of CPU this shell and its waited-for children used
  # Not in $(...): a subshell starts with no children's times of its own. C locale: a
  # decimal comma would read as 0.
  local LC_ALL=C
  times >"$tmp/.times"
  printf -v "$1" '%s' "$(awk '{ for (i = 1; i <= 2; ++i) { split($i, a, /[ms]/); s += a[1] * 60 + a[2] } } END { printf "%.3f", s }' "$tmp/.times")"
}
_machine_cpu() {  # "busy_jiffies interrupt_jiffies" of all cores (busy: user, nice, system, irq, softirq, steal)
  # %.0f: mawk prints integers past 2^31 as %.6g, which would quantise the differences.
  awk '/^cpu / { printf "%.0f %.0f\n", $2 + $3 + $4 + $7 + $8 + $9, $7 + $8 }' /proc/stat
}
cpu_begin() {
  _rt_t0=$(date +%s.%N)
  _children_cpu _rt_ours0
  _rt_machine0=$(_machine_cpu)
}
cpu_end() {  # cpu_end PHASE-NAME
  local t1 ours1 machine1 hz cores
  t1=$(date +%s.%N)
  _children_cpu ours1
  machine1=$(_machine_cpu)
  hz=$(getconf CLK_TCK)
  cores=$(nproc)
  local verdict
  verdict=$(awk -v t0="$_rt_t0" -v t1="$t1" -v o0="$_rt_ours0" -v o1="$ours1" -v m0="$_rt_machine0" -v m1="$machine1" \
    -v hz="$hz" -v n="$cores" -v allowed="$rt_others_allowed" -v phase="$1" 'BEGIN {
      split(m0, a, " "); split(m1, b, " ")
      wall = t1 - t0; if (wall <= 0) wall = 1e-3
      busy = (b[1] - a[1]) / hz / wall; irq = (b[2] - a[2]) / hz / wall; ours = (o1 - o0) / wall
      # Without IRQ time accounting a softirq tick is charged to the interrupted task too,
      # so the test'"'"'s own loopback traffic is in ours already: irq is shown, not subtracted.
      others = busy - ours
      if (others < 0) others = 0
      printf "CPU (%s, %.1f s): this machine has %d cores; the test'"'"'s processes used %.2f, other work %.2f (interrupts %.2f of all), headroom %.2f cores ", \
        phase, wall, n, ours, others, irq, n - busy
      if (others > allowed) printf "BUSY (the test assumes the rest of the machine takes at most %.2f cores)\n", allowed
      else printf "(the test assumes at most %.2f for the rest: met)\n", allowed
    }')
  echo "$verdict"
  case $verdict in *BUSY*) rt_busy=yes ;; *) rt_busy= ;; esac
}
# check_rt NAME CONDITION-COMMAND...: a check of timing (frames kept, saves in real time).
# Judged like check when the last phase had its CPU; on a busy machine its result is
# reported and not counted, since a busy machine is not a defect of the product.
check_rt() {
  if [ -z "$rt_busy" ]; then check "$@"; return; fi
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else unjudged=$((unjudged + 1)); echo "NOT JUDGED (busy machine): $name"; fi
}

# The closing line and exit status: 0 when every check passed; 77 (CTest: skipped, with
# SKIP_RETURN_CODE 77) when only timing checks failed, on a machine that could not give the
# test its CPU, so that it says "not judged" rather than "passed"; 1 on any failure.
finish() {
  echo "$passed passed, $failed failed"
  if [ "$failed" -gt 0 ]; then return 1; fi
  if [ "$unjudged" -gt 0 ]; then
    echo "SKIP: $unjudged timing checks failed on a machine busier than the test assumes (see the CPU lines): not judged"
    return 77
  fi
  return 0
}
