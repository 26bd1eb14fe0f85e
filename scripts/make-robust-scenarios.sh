#!/usr/bin/env bash
# Writes samples/scenarios/robust/: the grid that `drillkit tune` and docs/control.md judge a
# controller on. Every rock of the Delta Mine model alone at rotary speed set-points from 20
# to 130 rev/min (40 s from the collar), and the hard-to-soft and soft-to-hard interfaces of
# chapter 8 at 20, 75 and 130 rev/min (0.4 ft of the upper rock, 1 ft of the lower). The controller is the thesis's,
# figure 8.3's gains; tune replaces the kind and the R/N gains.
set -euo pipefail
cd "$(dirname "$0")/.."
out=samples/scenarios/robust
rm -rf "$out"
mkdir -p "$out"

controller='{
    "kind": "thesis",
    "period_s": 0.1,
    "rn_preset_in_per_rev": 0.5,
    "rn_hysteresis_in_per_rev": 0.1,
    "rot_max_psi": 3200,
    "rot_preset_psi": 2800,
    "feed_max_psi": 3000,
    "rn_loop": {"kp": 4000, "ki": 500, "kv": 50},
    "rot_loop": {"kp": 0.05, "ki": 0.1, "kv": 0},
    "integral_gain": "per_sample",
    "computation_delay_samples": 1,
    "minor_loop": "derivative"
  }'

rocks="bankston_fork_limestone sandy_shale anvil_rock_sandstone lawson_shale brereton_limestone"
for rock in $rocks; do
  for rpm in 20 30 40 50 60 70 80 90 100 110 120 130; do
    cat > "$out/$rock-$rpm.json" <<JSON
{
  "schema": "drillkit.scenario/1",
  "name": "$rock-$rpm",
  "description": "Robustness grid: $rock alone at $rpm rev/min from the collar, 40 s.",
  "strata": {"schema": "drillkit.strata/1", "layers": [{"top_ft": 0, "bottom_ft": 20, "rock": "$rock"}]},
  "operator": {"rpm_setpoint": $rpm},
  "controller": $controller,
  "plant": {"step_s": 0.001, "delay": "exact"},
  "start_depth_ft": 0.0,
  "stop": {"time_s": 40}
}
JSON
  done
done

transitions="bankston_fork_limestone:sandy_shale brereton_limestone:lawson_shale
anvil_rock_sandstone:lawson_shale sandy_shale:bankston_fork_limestone
lawson_shale:brereton_limestone sandy_shale:anvil_rock_sandstone"
for pair in $transitions; do
  upper=${pair%%:*}
  lower=${pair##*:}
  for rpm in 20 75 130; do
    cat > "$out/$upper-to-$lower-$rpm.json" <<JSON
{
  "schema": "drillkit.scenario/1",
  "name": "$upper-to-$lower-$rpm",
  "description": "Robustness grid: 0.4 ft of $upper over 1 ft of $lower at $rpm rev/min.",
  "strata": {"schema": "drillkit.strata/1", "layers": [
    {"top_ft": 0, "bottom_ft": 0.4, "rock": "$upper"},
    {"top_ft": 0.4, "bottom_ft": 1.4, "rock": "$lower"}]},
  "operator": {"rpm_setpoint": $rpm},
  "controller": $controller,
  "plant": {"step_s": 0.001, "delay": "exact"},
  "start_depth_ft": 0.0,
  "stop": {"depth_ft": 1.4, "time_s": 200}
}
JSON
  done
done
echo "wrote $(ls "$out" | wc -l) scenarios to $out"
