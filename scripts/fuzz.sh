#!/usr/bin/env bash
# Builds the libFuzzer targets (the readers of user files, and the simulator on a fuzzed
# model and scenario) in the sanitized clang tree build-asan/ (which scripts/test.sh shares
# with the sanitized tests) and runs each for a bounded time
# (FUZZ_SECONDS, default 15), FUZZ_JOBS at once (default one per core), on its seed corpus in
# tests/fuzz/corpus/<target>/ (plus the matching third-party files in ../shared/data/public
# when present). A crash, a sanitizer report or an exception other than drillkit::InputError
# fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-15}
jobs=${FUZZ_JOBS:-$(nproc)}
targets=(channel_map strata model text_export las diggs survey scenario protocol observations simulate)
scripts/configure-sanitized.sh
# Only the fuzz targets and the libraries they link: the CLI is not fuzzed.
cmake --build build-asan -j "$(nproc)" --target "${targets[@]/%/_fuzz}"

fuzz_one() {
  local target=$1 seconds=$2 shared=../shared/data/public
  local work
  work=$(mktemp -d)
  local seeds=(tests/fuzz/corpus/$target)
  case $target in
    las) [ -d "$shared/lasio-las/standards_examples" ] && seeds+=("$shared/lasio-las/standards_examples") ;;
    text_export) [ -d "$shared/lab-pdc-rop" ] && seeds+=("$shared/lab-pdc-rop") ;;
    diggs) [ -d "$shared/diggs-geotech-mwd" ] && seeds+=("$shared/diggs-geotech-mwd") ;;
    survey) [ -d "$shared/volve-usrop" ] && seeds+=("$shared/volve-usrop" "$shared/diggs-geotech-mwd") ;;
  esac
  local status=0
  build-asan/tests/fuzz/${target}_fuzz -max_total_time="$seconds" -max_len=8192 -timeout=10 \
    -artifact_prefix="$work/" -print_final_stats=1 "$work" "${seeds[@]}" >"$work.log" 2>&1 || status=$?
  # One block a target, printed whole, so parallel targets do not interleave their lines.
  printf '== fuzz %s for %ss\n%s\n' "$target" "$seconds" \
    "$(grep -E "DONE|stat::number_of_executed_units" "$work.log" || true)"
  if [ "$status" -ne 0 ]; then
    tail -n 40 "$work.log" >&2
    echo "fuzz $target failed (exit $status); the input that failed is in $work" >&2
    return 1
  fi
  rm -rf "$work" "$work.log"
}
export -f fuzz_one

printf '%s\n' "${targets[@]}" |
  xargs -P "$jobs" -I{} bash -c 'fuzz_one "$1" "$2"' _ {} "$seconds"
