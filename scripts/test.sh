#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds build/), runs every test with ctest and the
# Python module's with pytest, then builds the tests and the libFuzzer targets once, with
# clang, AddressSanitizer and UndefinedBehaviorSanitizer, in build-asan/ (one tree for both
# kinds: the libraries are compiled once), runs the tests there too, and fuzzes the readers of
# user files for a bounded time from the same tree. Ends with one line counting the tests of
# both ctest runs and pytest's.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
jobs=$(nproc)
log=$(mktemp)
trap 'rm -f "$log"' EXIT

echo "== tests (Release, build/)"
ctest --test-dir build --output-on-failure -j "$jobs" | tee -a "$log"

echo "== tests of the Python module (pytest, build/python/)"
PYTHONPATH=build/python DRILLKIT_BINARY=build/cli/drillkit MPLBACKEND=Agg \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests | tee -a "$log"

echo "== tests (AddressSanitizer + UndefinedBehaviorSanitizer, clang, build-asan/)"
scripts/configure-sanitized.sh
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" | tee -a "$log"

echo "== fuzzing the file readers (libFuzzer, build-asan/)"
scripts/fuzz.sh

# ctest's summaries read "100% tests passed, 0 tests failed out of 165", and list a test that
# skipped itself as "  412 - NAME (Skipped)" (ctest counts it as passed: here it is not);
# pytest's closing line "12 passed in 2.31s" (or "1 failed, 11 passed in 2.4s").
awk '/tests passed, [0-9]+ tests failed out of/ { failed += $4; total += $NF }
     /^[ \t]*[0-9]+ - .* \(Skipped\)$/ { skipped += 1 }
     /^[0-9]+ (passed|failed).* in [0-9.]+s/ {
       for (i = 1; i < NF; ++i) {
         if ($(i + 1) ~ /^passed/) { total += $i }
         if ($(i + 1) ~ /^failed/) { total += $i; failed += $i }
       }
     }
     END { printf "tests: %d passed, %d failed, %d skipped\n", total - failed - skipped, failed,
                 skipped }' "$log"
