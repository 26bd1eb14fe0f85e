#!/usr/bin/env bash
# Peak memory of derive, observe and validate against the length of the log: for each length
# in hours, a 16-channel 1 kHz W64 made by `drillkit synth` from back-to-back feed-step tests
# (bench/long_log.h's protocol: 6 feed steps a test, 50-80 rev/min, the bailing air dying at
# 40 % of the log, 40 layers of shales and sandstone) and each command's peak resident memory
# from /usr/bin/time. Usage: bench/memory_bench.sh [HOURS...] (default 2 5), from the source
# tree after `cmake --build build`; the logs go to a temporary folder, removed after.
set -euo pipefail
cd "$(dirname "$0")/.."
drillkit=build/cli/drillkit
model=samples/models/delta-mine-1990.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ $# -gt 0 ] || set -- 2 5
printf '%-8s %-10s %10s %10s\n' hours command "peak (MB)" "wall (s)"
for hours in "$@"; do
  /usr/bin/python3 - "$hours" "$work" <<'PY'
import json, sys
hours, work = float(sys.argv[1]), sys.argv[2]
# 192 s a test as synth lays them out (30 s states and the moves between them).
tests = max(1, round(hours * 3600 / 192))
rocks = ["sandy_shale", "lawson_shale", "anvil_rock_sandstone"]
json.dump({"schema": "drillkit.strata/1",
           "layers": [{"top_ft": 25.0 * i, "bottom_ft": 25.0 * (i + 1), "rock": rocks[i % 3]}
                      for i in range(40)]}, open(f"{work}/strata.json", "w"))
json.dump({"schema": "drillkit.protocol/1", "name": "long", "sample_rate_hz": 1000,
           "start_depth_ft": 1.0, "drilling": {"feed_psi": 800, "rpm": 60},
           "rock_margin_ft": 0.5, "bailing_air_dies_at_s": 0.4 * hours * 3600,
           "tests": [{"kind": "feed_steps", "rpm": 50 + 10 * (t % 4),
                      "steps": [250, 500, 750, 1000, 750, 500]} for t in range(tests)]},
          open(f"{work}/protocol.json", "w"))
PY
  "$drillkit" synth --model "$model" --strata "$work/strata.json" --protocol "$work/protocol.json" \
    --layout full -o "$work/log.w64" | head -1
  run() {
    local name=$1
    shift
    /usr/bin/time -f '%M %e' -o "$work/time" "$drillkit" "$@" > /dev/null
    read -r kb seconds < "$work/time"
    printf '%-8s %-10s %10.1f %10.2f\n' "$hours" "$name" "$(awk -v kb="$kb" 'BEGIN { print kb / 1024 }')" "$seconds"
  }
  run derive derive "$work/log.w64" -o "$work/series.csv"
  run observe observe "$work/log.w64" --strata "$work/strata.json" --model "$model" \
    -o "$work/observations.csv"
  run validate validate --model "$model" "$work/log.w64" --strata "$work/strata.json" \
    --output-dir "$work/validation"
  rm -f "$work"/log.* "$work"/series.csv "$work"/observations.csv
  rm -rf "$work/validation"
done
