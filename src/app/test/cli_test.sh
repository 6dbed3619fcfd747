#!/usr/bin/env bash
# End-to-end checks of the goalkeeper executable: exit codes, error messages, JSON.
# Usage: cli_test.sh /path/to/goalkeeper
set -u
gk=$1
# shellcheck source=check.sh
. "$(dirname "$0")/check.sh"

# An unknown key in a file: exit 2, and the message names the file, line and key.
printf 'planner:\n  outer_radiuss: 0.2\n' >"$tmp/bad.yaml"
"$gk" sim --config "$tmp/bad.yaml" --shots 1 >"$tmp/out" 2>"$tmp/err"
code=$?
check "unknown key exits 2" test "$code" -eq 2
check "unknown key is named with file and line" grep -q "bad.yaml:2:3: planner.outer_radiuss: unknown key" "$tmp/err"

# An out-of-range --set: exit 2, naming the argument.
"$gk" sim --set planner.outer_radius=5 --shots 1 >"$tmp/out" 2>"$tmp/err"
code=$?
check "out of range exits 2" test "$code" -eq 2
check "out of range names the --set" grep -q -- "--set planner.outer_radius=5" "$tmp/err"

# A missing configuration file: exit 2, naming it.
"$gk" sim --config "$tmp/none.yaml" --shots 1 >"$tmp/out" 2>"$tmp/err"
code=$?
check "missing file exits 2" test "$code" -eq 2
check "missing file is named" grep -q "none.yaml" "$tmp/err"

# Counts beyond what fits in memory, or none at all, and files no configuration is: exit 2,
# never an abort (issue 18 item 3).
"$gk" sim --shots 2147483647 >"$tmp/out" 2>"$tmp/err"
check "absurd --shots exits 2" test $? -eq 2
check "absurd --shots is named" grep -q -- "--shots" "$tmp/err"
"$gk" calibrate --samples 600000000 >"$tmp/out" 2>"$tmp/err"
check "absurd --samples exits 2" test $? -eq 2
"$gk" sim --shots -5 >"$tmp/out" 2>"$tmp/err"
check "negative --shots exits 2" test $? -eq 2
if [[ -e /dev/zero ]]; then
  "$gk" sim --config /dev/zero --shots 1 >"$tmp/out" 2>"$tmp/err"
  check "/dev/zero as a configuration exits 2" test $? -eq 2
  check "/dev/zero is named" grep -q "/dev/zero: is larger than" "$tmp/err"
fi
if [[ -r /proc/self/mem ]]; then
  "$gk" sim --config /proc/self/mem --shots 1 >"$tmp/out" 2>"$tmp/err"
  check "an unreadable configuration exits 2" test $? -eq 2
  check "an unreadable configuration is named" grep -q "/proc/self/mem: error while reading" "$tmp/err"
fi

# Outputs are written whole or not at all: a temporary file renamed over the old one, so
# nothing is left behind, and a path that cannot be written is named with its option.
echo '{"old": true}' >"$tmp/keep.json"
"$gk" sim --shots 1 --quiet --json "$tmp/keep.json" >"$tmp/out" 2>"$tmp/err"
check "--json over an old file exits 0" test $? -eq 0
check "--json replaced the old file" grep -q '"shots"' "$tmp/keep.json"
check "--json leaves no temporary file" test -z "$(ls "$tmp" | grep '\.tmp\.')"
"$gk" sim --shots 1 --quiet --json "$tmp/no/such/dir/r.json" >"$tmp/out" 2>"$tmp/err"
check "--json into a missing folder exits 1" test $? -eq 1
check "--json into a missing folder is named" grep -q -- "--json $tmp/no/such/dir/r.json: cannot write" "$tmp/err"
: >"$tmp/empty.yaml"
"$gk" sim --shots 1 --config "$tmp/empty.yaml" >"$tmp/out" 2>"$tmp/err"
check "an empty configuration exits 2" test $? -eq 2
check "an empty configuration is named" grep -q "empty.yaml: the configuration file is empty" "$tmp/err"

# Values an option cannot use are refused, not ignored (issue 18 item 12).
for args in "--seed -5" "--jobs 0" "--json="; do
  # shellcheck disable=SC2086
  "$gk" sim --shots 1 --quiet $args >"$tmp/out" 2>"$tmp/err"
  check "sim $args exits 2" test $? -eq 2
done
"$gk" bench planner --shots 1 --jobs 0 >"$tmp/out" 2>"$tmp/err"
check "bench planner --jobs 0 exits 2" test $? -eq 2

# A malformed option: exit 2.
"$gk" sim --shots abc >"$tmp/out" 2>"$tmp/err"
check "bad option exits 2" test $? -eq 2

# The same seed gives byte-identical JSON, whatever the number of threads.
"$gk" sim --shots 20 --seed 4 --json "$tmp/a.json" --jobs 1 --quiet >"$tmp/out" 2>&1
check "sim runs" test $? -eq 0
"$gk" sim --shots 20 --seed 4 --json "$tmp/b.json" --jobs 2 --quiet >"$tmp/out" 2>&1
check "identical JSON" cmp -s "$tmp/a.json" "$tmp/b.json"
for key in '"seed": 4' '"shots": 20' '"on_target"' '"saves"' '"save_rate"' '"bands"' '"min_speed": 3.0'; do
  check "JSON has $key" grep -q "$key" "$tmp/a.json"
done
check "summary table printed" grep -q "1.0-1.5 m/s" "$tmp/out"
check "sim runs the realistic world by default" grep -q '"preset": "realistic"' "$tmp/a.json"

# sim.preset: --set and a file choose the world; the file's own keys win over its preset.
"$gk" sim --shots 2 --set sim.preset=ideal --quiet --json "$tmp/ideal.json" >/dev/null 2>&1
check "--set sim.preset=ideal runs the ideal world" grep -q '"preset": "ideal"' "$tmp/ideal.json"
printf 'sim:\n  preset: hard\n  shots:\n    speed_max: 3.0\n' >"$tmp/hard.yaml"
"$gk" config show --config "$tmp/hard.yaml" >"$tmp/hard.out" 2>&1
check "config show: the file's preset" grep -q "preset: hard" "$tmp/hard.out"
check "config show: the file's key wins over its preset" grep -q "speed_max: 3.0 " "$tmp/hard.out"
check "config show: the preset's other keys" grep -q "servo_speed: 0.2 " "$tmp/hard.out"
"$gk" sim --shots 1 --set sim.preset=kind >/dev/null 2>"$tmp/err"
check "an unknown preset exits 2" test $? -eq 2
check "an unknown preset lists the presets" grep -q "ideal, realistic" "$tmp/err"

# config defaults is the committed default.yaml, and loads back.
"$gk" config defaults >"$tmp/defaults.yaml"
check "config defaults exits 0" test $? -eq 0
"$gk" config show --config "$tmp/defaults.yaml" >/dev/null
check "defaults load back" test $? -eq 0

echo "$passed passed, $failed failed"
test "$failed" -eq 0
