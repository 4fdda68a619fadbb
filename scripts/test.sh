#!/usr/bin/env bash
# The whole test suite: set up, check the formatting, build (normal and ASan/UBSan), run every
# test under ctest in both builds.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --sanitize
echo "== formatting"
bash scripts/check_format.sh
jobs=$(nproc)
# Tests clean up after themselves: what a run leaves in the temporary folder is a failure.
tmp="${TMPDIR:-/tmp}"
leftovers() {
  { find "$tmp" -maxdepth 1 \( -name 'airpilot*' -o -name 'SB3-*' -o -name '*.h5*' \)
    find "$tmp" -mindepth 2 -maxdepth 2 -path "$tmp/pytest-of-*/pytest-[0-9]*"; } | sort
}
before=$(leftovers)
echo "== tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests (AddressSanitizer + UndefinedBehaviorSanitizer)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"
left=$(comm -13 <(echo "$before") <(leftovers))
if [[ -n "$left" ]]; then
  echo "test.sh: the tests left these in $tmp:"
  echo "$left"
  exit 1
fi
