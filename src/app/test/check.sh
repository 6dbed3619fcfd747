# Sourced by the end-to-end scripts: a temporary folder and a counted `check NAME COMMAND...`.
# The caller sets gk (the binary) and may add to the EXIT trap through cleanup_extra.
tmp=$(mktemp -d)
cleanup_extra() { :; }
trap 'cleanup_extra; rm -rf "$tmp"' EXIT
passed=0
failed=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
# The closing line and exit status.
finish() {
  echo "$passed passed, $failed failed"
  test "$failed" -eq 0
}
