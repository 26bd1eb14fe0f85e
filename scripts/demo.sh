#!/usr/bin/env bash
# The main job on the shipped samples, as it stands: set up; check and print the Delta Mine
# model (tables 5.1-5.4 of the thesis) and the strata; simulate thesis figure 8.3 with the
# two-mode feed controller and draw its figure; write a synthetic field-test log with known
# truth, inspect it and derive its 10 Hz analysis series; survey a third-party log without a
# map and draft its map, fit it as a weight-on-bit model and simulate it; a 1 Hz auger log in
# SI; observe, fit (and the same fit from Python), validate, report; the
# loop's margins, and a gain-scheduled controller tuned on the re-fitted plant; a production
# hole's rock column recognised from its log; a bit's wear tracked across holes. Outputs go
# to out/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh >/dev/null
drillkit=build/cli/drillkit
out=${1:-out}
mkdir -p "$out"

echo "== The drill model fitted at the AMAX Delta Mine, 1990"
"$drillkit" model check samples/models/delta-mine-1990.json
echo
echo "== The five one-foot layers of section 8.2"
"$drillkit" strata check samples/strata/chapter8-five-layers.json
echo
echo "== Thesis figure 8.3: the controller through the five layers at 130 rev/min"
"$drillkit" simulate --model samples/models/delta-mine-1990.json \
  --scenario samples/scenarios/fig8-3.json -o "$out/fig8-3.csv" --plot "$out/fig8-3.svg"
echo
echo "== A synthetic field-test log: feed steps in the five rocks, with its truth"
"$drillkit" synth --model samples/models/delta-mine-1990.json \
  --strata samples/strata/synthetic-test-bench.json \
  --protocol samples/protocols/feed-steps-five-rocks.json -o "$out/feed-steps.flac" --seed 1
echo
echo "== What the recording holds: channels, health, rod changes, depth"
"$drillkit" inspect "$out/feed-steps.flac"
echo
echo "== A log drillkit did not write (Volve F-7): surveyed without a map, its map drafted, read"
volve=../shared/data/public/volve-usrop/USROP_A1_F-7_depth.csv
if [ -f "$volve" ]; then
  "$drillkit" inspect "$volve"
  "$drillkit" map draft "$volve" -o "$out/volve-f7.channels.json" --force
  "$drillkit" inspect "$volve" --channels "$out/volve-f7.channels.json"
  echo
  echo "== Volve F-7 fitted as a weight-on-bit model: the rig's hydraulics (eqs 4.9, 4.12) read"
  echo "   its torque as rotation pressure; the friction line from the base; then simulated"
  /usr/bin/python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))
m["rig"]["hydraulics"] = {"feed_area_in2": 20.0, "torque_ft_lbf_per_psi": 2.5}
json.dump(m, open(sys.argv[2], "w"), indent=1)' "$out/volve-f7.channels.json" "$out/volve-f7-rig.channels.json"
  printf '%s\n' '{"schema": "drillkit.strata/1",' \
    ' "layers": [{"top_m": 0, "bottom_m": 4000, "rock": "volve_well"}]}' >"$out/volve.strata.json"
  "$drillkit" fit "$volve" --channels "$out/volve-f7-rig.channels.json" \
    --strata "$out/volve.strata.json" --interval 3 m --base samples/models/delta-mine-1990.json \
    -o "$out/volve-f7.model.json" | tail -n 4
  printf '%s\n' '{"schema": "drillkit.scenario/1", "name": "volve-f7",' \
    ' "strata": "volve.strata.json", "operator": {"rpm_setpoint": 100},' \
    ' "controller": {"period_s": 0.1, "rn_preset_in_per_rev": 0.2,' \
    '   "rn_hysteresis_in_per_rev": 0.05, "rot_max_psi": 3200, "rot_preset_psi": 2800,' \
    '   "feed_max_psi": 3000, "rn_loop": {"kp": 4000, "ki": 500, "kv": 50},' \
    '   "rot_loop": {"kp": 0.05, "ki": 0.1, "kv": 0}},' \
    ' "start_depth_ft": 1000, "stop": {"depth_ft": 1002, "time_s": 120}}' >"$out/volve.scenario.json"
  "$drillkit" simulate --model "$out/volve-f7.model.json" --scenario "$out/volve.scenario.json" \
    -o "$out/volve-f7.run.csv"
else
  echo "skipped: $volve is not here (the public data sit beside the checkout)"
fi
echo
echo "== A 1 Hz auger log (CME 550X .guh): no head position, depth in m negative downward;"
echo "   drafted, observed per 0.25 m from the logger's own depth, written and fitted in SI"
guh=../shared/data/public/diggs-geotech-mwd/BHID_B_8.guh
if [ -f "$guh" ]; then
  "$drillkit" map draft "$guh" -o "$out/guh.channels.json" --force >/dev/null
  printf '%s\n' '{"schema": "drillkit.strata/1",' \
    ' "layers": [{"top_m": 0, "bottom_m": 20, "rock": "soil"}]}' >"$out/guh.strata.json"
  "$drillkit" observe "$guh" --channels "$out/guh.channels.json" --strata "$out/guh.strata.json" \
    --by depth --interval 0.25 m -o "$out/guh.observations.csv" --units si
  head -c 160 "$out/guh.observations.csv" && echo " ..."
  "$drillkit" fit --observations "$out/guh.observations.csv" --units si
else
  echo "skipped: $guh is not here (the public data sit beside the checkout)"
fi
echo
echo "== The 10 Hz analysis series of section 5.1 from that log"
"$drillkit" derive "$out/feed-steps.flac" --model samples/models/delta-mine-1990.json \
  -o "$out/feed-steps.series.csv"
echo
echo "== Its states, one observation each (section 5.1)"
"$drillkit" observe "$out/feed-steps.flac" --strata samples/strata/synthetic-test-bench.json \
  --model samples/models/delta-mine-1990.json -o "$out/feed-steps.observations.csv"
echo
echo "== The friction line fitted from the actuator log's rotary steps in air, then P_dist"
"$drillkit" observe samples/logs/actuator-steps.flac "$out/feed-steps.flac" \
  --strata samples/strata/synthetic-test-bench.json -o "$out/fitted-friction.observations.csv"
echo
echo "== Observe and fit chained through a pipe (- is standard output, then standard input)"
"$drillkit" observe "$out/feed-steps.flac" --strata samples/strata/synthetic-test-bench.json \
  --model samples/models/delta-mine-1990.json -o - |
  "$drillkit" fit --observations - --base samples/models/delta-mine-1990.json -o - \
    >"$out/feed-steps.piped-model.json"
echo
echo "== The same log observed as a production log: 1 ft depth intervals"
"$drillkit" observe "$out/feed-steps.flac" --by depth --interval-ft 1 \
  --strata samples/strata/synthetic-test-bench.json -o "$out/feed-steps.by-depth.csv"
echo
echo "== Vibration spectra of the 1 kHz actuator log (Welch), RMS per band"
"$drillkit" spectrum samples/logs/actuator-steps.flac --band 10:50 --band 50:200 \
  --band 200:500 -o "$out/actuator-steps.psd.csv"
echo
echo "== The laws of chapter 5 re-fitted from the sample logs, and the fitted plant simulated"
"$drillkit" fit samples/logs/actuator-steps.flac samples/logs/feed-steps-five-rocks.flac \
  samples/logs/speed-steps-five-rocks.flac --strata samples/strata/synthetic-test-bench.json \
  --base samples/models/delta-mine-1990.json -o "$out/fitted-model.json"
"$drillkit" simulate --model "$out/fitted-model.json" --scenario samples/scenarios/fig8-3.json \
  -o "$out/fig8-3-fitted.csv"
echo
echo "== The same fit from Python (docs/python.md): the library the CLI calls, the same model"
PYTHONPATH=build/python /usr/bin/python3 - "$out/fitted-model.json" <<'PY'
import json, sys
import drillkit
samples = "samples/"
base = samples + "models/delta-mine-1990.json"
strata = samples + "strata/synthetic-test-bench.json"
logs = [samples + "logs/" + name + ".flac"
        for name in ("actuator-steps", "feed-steps-five-rocks", "speed-steps-five-rocks")]
observations = drillkit.observe(logs, strata, fallback_model=base)
fits = drillkit.fit(observations, base=base)
actuators = drillkit.identify_actuators(logs, assumed_feed_delay_s=0.2)
model = drillkit.fitted_model(base, fits, observations, actuators, strata=strata)["model"]
rate = fits["sandy_shale"].rate
print(f"{len(observations.frame)} observations; Sandy Shale R = {fits['sandy_shale'].k():.4g} "
      f"W^{rate['x'].value:.4f} N^{rate['y'].value:.4f}")
cli = json.load(open(sys.argv[1]))
same = all(model[key] == cli[key] for key in model if key != "provenance")
print("the model equals drillkit fit's:", "yes" if same else "NO")
sys.exit(0 if same else 1)
PY
echo
echo "== The re-fitted plant replayed against the feed-steps log (section 8.1)"
"$drillkit" validate --model "$out/fitted-model.json" samples/logs/feed-steps-five-rocks.flac \
  --strata samples/strata/synthetic-test-bench.json --output-dir "$out"
echo
echo "== The report: tables, the figures of chapters 5, 6 and 8, provenance"
"$drillkit" observe samples/logs/actuator-steps.flac samples/logs/feed-steps-five-rocks.flac \
  samples/logs/speed-steps-five-rocks.flac --strata samples/strata/synthetic-test-bench.json \
  -o "$out/sample-logs.observations.csv"
"$drillkit" report --model "$out/fitted-model.json" --observations "$out/sample-logs.observations.csv" \
  --actuator-log samples/logs/actuator-steps.flac \
  --validation "$out/feed-steps-five-rocks.validation.csv" -o "$out/report.html"
echo
echo "== Control beyond the thesis: the thesis's loop margins per rock and speed (fig 8.4 gains)"
"$drillkit" margins --model samples/models/delta-mine-1990.json \
  --scenario samples/scenarios/fig8-4.json -o "$out/fig8-4.margins.csv" --plot "$out/fig8-4.margins.svg"
echo
echo "== The gain-scheduled R/N loop tuned on the re-fitted plant over the robustness grid"
echo "   (the demo's tune is coarse: the 48-point grid and 8 Nelder-Mead steps, not 40)"
"$drillkit" tune --model "$out/fitted-model.json" --scenarios samples/scenarios/robust \
  --template samples/scenarios/fig8-3.json -o "$out/fig8-3-tuned.json" \
  --report "$out/tune.costs.csv" --refine 8 2>/dev/null
"$drillkit" margins --model "$out/fitted-model.json" --scenario "$out/fig8-3-tuned.json" \
  -o "$out/fig8-3-tuned.margins.csv" --plot "$out/fig8-3-tuned.margins.svg"
"$drillkit" simulate --model "$out/fitted-model.json" --scenario "$out/fig8-3-tuned.json" \
  -o "$out/fig8-3-tuned.csv" --plot "$out/fig8-3-tuned.svg"
echo
echo "== The tuned loop on 100 plants drawn around the re-fitted model that it was not tuned on"
gains=$(python3 -c 'import json, sys; loop = json.load(open(sys.argv[1]))["controller"]["rn_loop"]; print(",".join(str(loop[k]) for k in ("kp", "ki", "kv")))' "$out/fig8-3-tuned.json")
"$drillkit" tune --model "$out/fitted-model.json" --scenarios samples/scenarios/fig8-3.json \
  --gains "$gains" --ensemble 1 --holdout 100 --perturb rpm=20:130 \
  --report "$out/ensemble.costs.csv" --write-misses "$out/ensemble-misses" | grep -v "^  missed:"
echo
echo "== Figure 8.5's speeds with the tuned scheduled loop, and strata feed-forward on fig 8.3"
"$drillkit" simulate --model samples/models/delta-mine-1990.json \
  --scenario samples/scenarios/fig8-5-scheduled.json --plot "$out/fig8-5-scheduled.svg"
"$drillkit" simulate --model samples/models/delta-mine-1990.json \
  --scenario samples/scenarios/fig8-3-feed-forward.json --plot "$out/fig8-3-feed-forward.svg"
echo
echo "== The scheduled loop on figure 8.3's column, its rock recognised on line, not read"
"$drillkit" simulate --model samples/models/delta-mine-1990.json \
  --scenario samples/scenarios/fig8-3-recognized.json | sed -n '/recognised it/,/^$/p'
echo
echo "== Beyond the thesis: the rock column of a production hole recognised from its log"
echo "   (a random column the synth drilled; the model's laws, an HMM over depth; its truth beside)"
"$drillkit" synth --model samples/models/delta-mine-1990.json --random-strata 7 \
  --protocol samples/protocols/production-drilling.json -o "$out/random-column.flac"
"$drillkit" recognize "$out/random-column.flac" --model samples/models/delta-mine-1990.json \
  --interval 0.25 ft -o "$out/random-column.recognized.json" --table "$out/random-column.recognized.csv"
echo "   and again with a neighbour's column as the prior (here the synth's truth stands in for"
echo "   it): the last layer's shale, which the laws alone leave near even odds, is then sure:"
"$drillkit" recognize "$out/random-column.flac" --model samples/models/delta-mine-1990.json \
  --interval 0.25 ft --strata-prior "$out/random-column.strata.json" \
  -o "$out/random-column.recognized-with-prior.json"
echo
echo "== A bit that wears: six production holes, K falling 5 % a hole from the fourth, batch"
echo "   observes them by depth and recognises their rock, track follows each rock's K and"
echo "   alarms, and maps the bench by each hole's rock and drillability"
printf '%s\n' '{"schema": "drillkit.strata/1", "layers": [' \
  ' {"top_ft": 0, "bottom_ft": 4.5, "rock": "lawson_shale"},' \
  ' {"top_ft": 4.5, "bottom_ft": 9, "rock": "anvil_rock_sandstone"}]}' >"$out/bench.strata.json"
printf '%s\n' '{"schema": "drillkit.protocol/1", "sample_rate_hz": 100, "start_depth_ft": 1,' \
  ' "drilling": {"feed_psi": 1200, "rpm": 80}, "tests": [], "end_depth_ft": 8.5}' >"$out/bench.protocol.json"
holes=""
for h in 1 2 3 4 5 6; do
  scale=$(python3 -c "print(1.0 if $h <= 3 else 0.95 ** ($h - 3))")
  "$drillkit" synth --model samples/models/delta-mine-1990.json --strata "$out/bench.strata.json" \
    --protocol "$out/bench.protocol.json" --seed "$h" --k-scale "$scale" -o "$out/bench-h$h.flac" >/dev/null
  holes="$holes${holes:+,} {\"log\": \"bench-h$h.flac\", \"rig\": \"D75K-1\", \"bit\": \"Q2J-7\","
  holes="$holes \"bench\": \"1040\", \"collar_east_ft\": $((h % 3 * 25)), \"collar_north_ft\": $((h / 3 * 20))}"
done
printf '%s\n' '{"schema": "drillkit.batch/1", "output_dir": "fleet", "run": ["observe", "recognize"],' \
  ' "observe_by": "depth", "strata": "bench.strata.json", "model": "'"$PWD/samples/models/delta-mine-1990.json"'",' \
  ' "holes": ['"$holes"']}' >"$out/fleet.batch.json"
rm -f "$out/fleet.sqlite"  # a fresh store for the demo; a rerun of batch would resume into it
"$drillkit" batch "$out/fleet.batch.json" --jobs 2 --store "$out/fleet.sqlite" | tail -n 1
"$drillkit" track --store "$out/fleet.sqlite" --model samples/models/delta-mine-1990.json \
  -o "$out/track.json" --table "$out/track.csv" --plot-dir "$out/track-plots"
echo "   the fleet store, asked with SQL for the wear alarms (docs/store.md):"
sqlite3 -header -column "$out/fleet.sqlite" \
  "SELECT rig, bit, rock, hole, round(k, 4) AS k, round(k_level, 4) AS k_level FROM wear_alarms"
echo
echo "Wrote $out/fig8-3.csv (10 Hz time series), $out/fig8-3.svg (figure),"
echo "$out/feed-steps.flac with its channel map and truth file, and its analysis series"
echo "$out/feed-steps.series.csv, and its observations $out/feed-steps.observations.csv"
echo "(by state, with the fitted friction line, and by depth), and the actuator log's"
echo "spectra $out/actuator-steps.psd.csv, the re-fitted model $out/fitted-model.json and its"
echo "fig 8.3 run $out/fig8-3-fitted.csv, and its validation against the feed-steps log"
echo "$out/feed-steps-five-rocks.validation.csv, and the report $out/report.html;"
echo "the margins of figure 8.4's gains $out/fig8-4.margins.{csv,svg}, the tuned scheduled"
echo "controller $out/fig8-3-tuned.json with its costs, margins and run, its costs on 100"
echo "plants drawn around the model $out/ensemble.costs.csv (each miss in $out/ensemble-misses),"
echo "the scheduled fig 8.5 and feed-forward fig 8.3 figures, and a random column's log"
echo "$out/random-column.flac with its truth $out/random-column.strata.json and the column"
echo "recognised from it $out/random-column.recognized.{json,csv} (and with the prior"
echo "$out/random-column.recognized-with-prior.json), the worn bit's track"
echo "$out/track.{json,csv} with its plots and bench maps in $out/track-plots, and the fleet store"
echo "$out/fleet.sqlite that holds its holes, observations and track."
