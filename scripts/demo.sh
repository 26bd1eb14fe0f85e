#!/usr/bin/env bash
# The main job on the shipped samples, as it stands: set up, then check and print the
# Delta Mine model (tables 5.1-5.4 of the thesis) and the strata columns.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh >/dev/null
drillkit=build/cli/drillkit

echo "== The drill model fitted at the AMAX Delta Mine, 1990"
"$drillkit" model check samples/models/delta-mine-1990.json
echo
echo "== The five one-foot layers of section 8.2"
"$drillkit" strata check samples/strata/chapter8-five-layers.json
echo
echo "== An approximate 140 ft test hole"
"$drillkit" strata check samples/strata/delta-mine-test-hole-140ft.json
