#!/usr/bin/env bash
# Installs the dependencies, builds with warnings as errors, and runs every test:
# the release build (preset "ci"), the AddressSanitizer/UBSan build (preset "debug"),
# and a short coverage-guided fuzzing run (preset "fuzz", clang): ~30 s of the Dynamixel packet parser, ~15 s of the LCM message decoders.
# Usage: bash scripts/test.sh [--fast]   (--fast: release build only, no fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
jobs=$(nproc)

# ctest's summary of each run, added up into one closing line for the whole script.
passed=0
failed=0
run_ctest() {
  local log
  log=$(mktemp)
  local status=0
  ctest "$@" 2>&1 | tee "$log" || status=$?
  local line
  line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1 || true)
  rm -f "$log"
  if [[ -n "$line" ]]; then
    local total fails
    fails=$(sed -E 's/.* ([0-9]+) tests? failed.*/\1/' <<<"$line")
    total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
    passed=$((passed + total - fails))
    failed=$((failed + fails))
  fi
  if ((status != 0)); then
    echo "tests: $passed passed, $failed failed"
    exit "$status"
  fi
}

presets=(ci debug)
[[ "${1:-}" == "--fast" ]] && presets=(ci)

for preset in "${presets[@]}"; do
  echo "== $preset: configure and build"
  cmake --preset "$preset" -DGK_WERROR=ON >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "== $preset: test"
  # Wall-clock tests (label realtime) run after the others, one at a time, so that no other
  # test takes the CPU they assume.
  run_ctest --preset "$preset" -j "$jobs" -LE realtime
  run_ctest --preset "$preset" -L realtime
done

if [[ "${1:-}" != "--fast" ]]; then
  # Builds only the fuzz targets; their smoke tests stop at 300 000 runs or 30 s (parser) / 15 s (decoders).
  echo "== fuzz: configure, build and a short libFuzzer run"
  cmake --preset fuzz -DGK_WERROR=ON >/dev/null
  cmake --build --preset fuzz -j "$jobs"
  run_ctest --preset fuzz
fi

echo "tests: $passed passed, $failed failed"

