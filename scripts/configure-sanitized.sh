#!/usr/bin/env bash
# Configures build-asan/: clang with AddressSanitizer and UndefinedBehaviorSanitizer, the
# tests and the libFuzzer targets in one tree (scripts/test.sh and scripts/fuzz.sh both build
# in it). A build-asan/ left by another compiler is configured afresh.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -f build-asan/CMakeCache.txt ] &&
  ! grep -q '^CMAKE_CXX_COMPILER:.*clang++' build-asan/CMakeCache.txt; then
  rm -rf build-asan
fi
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDRILLKIT_SANITIZE=ON -DDRILLKIT_FUZZ=ON -DDRILLKIT_BUILD_BENCH=OFF >/dev/null
