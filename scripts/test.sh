#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds build/), runs every test with ctest, then
# builds the tests again with AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/
# and runs them too; then fuzzes the readers of user files for a bounded time. Ends with one
# line counting the tests of both ctest runs.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
jobs=$(nproc)
log=$(mktemp)
trap 'rm -f "$log"' EXIT

echo "== tests (Release, build/)"
ctest --test-dir build --output-on-failure -j "$jobs" | tee -a "$log"

echo "== tests (AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRILLKIT_SANITIZE=ON \
  -DDRILLKIT_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" | tee -a "$log"

echo "== fuzzing the file readers (libFuzzer, build-fuzz/)"
scripts/fuzz.sh

# ctest's summaries read "100% tests passed, 0 tests failed out of 165".
awk '/tests passed, [0-9]+ tests failed out of/ { failed += $4; total += $NF }
     END { printf "tests: %d passed, %d failed\n", total - failed, failed }' "$log"
