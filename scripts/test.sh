#!/usr/bin/env bash
# The whole test suite: set up, check the formatting, build (normal and ASan/UBSan), run every
# test under ctest in both builds.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --sanitize
echo "== formatting"
bash scripts/check_format.sh
jobs=$(nproc)
echo "== tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests (AddressSanitizer + UndefinedBehaviorSanitizer)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"
