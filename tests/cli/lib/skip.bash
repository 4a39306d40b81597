# Sourced by the CLI tests (tests/cli/*.sh). A test that cannot run on this machine exits
# with 77, which ctest reports as "Skipped" (SKIP_RETURN_CODE in tests/CMakeLists.txt), so
# a skip is never counted as a pass; scripts/check-skips.sh then fails CI for every skip
# not listed in tests/allowed_skips.txt.
#
# skip REASON: the whole test cannot run; prints "SKIP: REASON" and exits 77.
# require_python WHAT: skip unless Debian's /usr/bin/python3 is there (WHAT: what for).
# skip_part REASON: one part cannot run; the rest goes on and skip_finish exits 77.
# skip_finish: at the end of a test that may have skipped parts.
TACTILE_SKIP_CODE=77
tactile_skipped_parts=()

skip() {
  echo "SKIP: $*"
  exit "$TACTILE_SKIP_CODE"
}

require_python() {
  [ -x /usr/bin/python3 ] || skip "Debian's /usr/bin/python3 is needed to $*"
}

skip_part() {
  echo "SKIP (part): $*"
  tactile_skipped_parts+=("$*")
}

skip_finish() {
  if [ "${#tactile_skipped_parts[@]}" -gt 0 ]; then
    skip "${#tactile_skipped_parts[@]} part(s) skipped, the others passed: ${tactile_skipped_parts[*]}"
  fi
}
