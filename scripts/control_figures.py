#!/usr/bin/env python3
"""Re-measures the tables of docs/control.md with drillkit's own commands.

Usage: scripts/control_figures.py [DRILLKIT]  (default build/cli/drillkit)

Prints, in Markdown: the chapter 8 runs' gain margins beside the simulator's judgement; the
controllers compared on the robustness grid (samples/scenarios/robust, in-sample for the
tuned gains); both controllers rock by rock and interface by interface on the grid; and the
ensemble figures (out-of-sample: plants drawn around the model that no tuning saw).
"""
import copy
import csv
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DRILLKIT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/cli/drillkit")
MODEL = os.path.join(ROOT, "samples/models/delta-mine-1990.json")
SCENARIOS = os.path.join(ROOT, "samples/scenarios")
GRID = sorted(glob.glob(os.path.join(SCENARIOS, "robust", "*.json")))
TUNED = "1705.8,536.6,323.1"  # samples/scenarios/fig8-3-scheduled.json
THESIS = "4000,500,50"        # section 8.2, figure 8.3
SHORT = {"bankston_fork_limestone": "BFL", "sandy_shale": "SS", "anvil_rock_sandstone": "ARS",
         "lawson_shale": "LS", "brereton_limestone": "BL"}
# "Every rock mislogged": the column the controller believes reads limestones as shales and back.
MISLOGGED = {"bankston_fork_limestone": "sandy_shale", "sandy_shale": "bankston_fork_limestone",
             "brereton_limestone": "lawson_shale", "lawson_shale": "brereton_limestone",
             "anvil_rock_sandstone": "anvil_rock_sandstone"}


def drillkit(*args):
    return subprocess.run([DRILLKIT, *args], capture_output=True, text=True, check=True).stdout


def summary_layers(text):
    layers = {}
    for line in text.splitlines():
        cells = line.split()
        if cells and cells[0] in SHORT:
            layers[cells[0]] = {"osc": cells[8], "first": cells[9], "last": cells[11]}
    return layers


def margins_table():
    print("| run | rock, N_ref | gain margin | simulator (feed, last third of the layer) |")
    print("| --- | --- | --- | --- |")
    rows = [("fig8-3", [("sandy_shale", 130), ("anvil_rock_sandstone", 130), ("lawson_shale", 130)]),
            ("fig8-4", [("sandy_shale", 130), ("anvil_rock_sandstone", 130), ("lawson_shale", 130)]),
            ("fig8-5", [("sandy_shale", 30), ("lawson_shale", 45)]),
            ("fig8-6", [("sandy_shale", 30), ("lawson_shale", 45)])]
    with tempfile.TemporaryDirectory() as folder:
        for figure, cases in rows:
            scenario = os.path.join(SCENARIOS, figure + ".json")
            layers = summary_layers(drillkit("simulate", "--model", MODEL, "--scenario", scenario))
            out = os.path.join(folder, "m.csv")
            rpms = ",".join(str(rpm) for rpm in sorted({rpm for _, rpm in cases}))
            drillkit("margins", "--model", MODEL, "--scenario", scenario, "--rpm", rpms, "-o", out)
            margins = {(r["rock"], float(r["rpm_setpoint"])): float(r["gain_margin_db"])
                       for r in csv.DictReader(open(out))}
            for rock, rpm in cases:
                layer = layers[rock]
                judged = ("settled" if layer["osc"] == "none" else
                          f"{layer['osc']}, {layer['first']} -> {layer['last']} psi"
                          if layer["osc"] == "decaying" else f"{layer['osc']}, {layer['last']} psi")
                name = rock.replace("_", " ").title()
                print(f"| fig {figure[3:].replace('-', '.')} | {name}, {rpm} | "
                      f"{margins[(rock, float(rpm))]:+.1f} dB | {judged} |")


def grid_copy(folder, edit):
    """The grid written to `folder` with `edit(scenario)` applied to each file."""
    os.makedirs(folder)
    for path in GRID:
        doc = json.load(open(path))
        edit(doc)
        with open(os.path.join(folder, os.path.basename(path)), "w") as out:
            json.dump(doc, out)
    return folder


def evaluate(grid, kind, gains, report):
    text = drillkit("tune", "--model", MODEL, "--scenarios", grid, "--kind", kind, "--gains",
                    gains, "--report", report)
    rows = list(csv.DictReader(open(report)))
    meeting = sum(r["meets_targets"] == "1" for r in rows)
    cost = float(re.search(r"^cost\s+([0-9.]+)", text, re.M).group(1))
    return rows, meeting, cost


def comparison_table(folder):
    def rock_unknown(doc):
        doc["controller"].setdefault("schedule", {})["rock_known"] = False

    def mislogged(doc):
        layers = copy.deepcopy(doc["strata"]["layers"])
        for layer in layers:
            layer["rock"] = MISLOGGED[layer["rock"]]
        doc["known_strata"] = {"schema": "drillkit.strata/1", "layers": layers}

    grids = {"plain": os.path.dirname(GRID[0]),
             "unknown": grid_copy(os.path.join(folder, "unknown"), rock_unknown),
             "mislogged": grid_copy(os.path.join(folder, "mislogged"), mislogged)}
    rows = [("thesis, figure 8.3's gains", "plain", "thesis", THESIS),
            ("scheduled, rock known", "plain", "scheduled", TUNED),
            ("scheduled, rock unknown (x = 0.75, b = 0.7 for every rock)", "unknown", "scheduled", TUNED),
            ("adaptive (RLS on x and b), rock unknown", "unknown", "adaptive", TUNED),
            ("scheduled, every rock mislogged (`known_strata`: limestones read as shales and back)",
             "mislogged", "scheduled", TUNED),
            ("adaptive, every rock mislogged", "mislogged", "adaptive", TUNED)]
    print("| controller | scenarios meeting the targets | mean cost | mean settled swing | "
          "worst settled R/N off the preset | mean rate lost |")
    print("| --- | --- | --- | --- | --- | --- |")
    reports = {}
    for label, grid, kind, gains in rows:
        report = os.path.join(folder, f"{len(reports)}.csv")
        costs, meeting, cost = evaluate(grids[grid], kind, gains, report)
        reports[label] = costs
        swing = sum(float(r["feed_ptp_psi"]) for r in costs) / len(costs)
        settled = max(float(r["settled_error_in_per_rev"]) for r in costs)
        rate = 100 * sum(float(r["rate_lost_fraction"]) for r in costs) / len(costs)
        print(f"| {label} | {meeting} of {len(costs)} | {cost:.3f} | {swing:.0f} psi | "
              f"{settled:.3f} in/rev | {rate:.2f} % |")
    return reports["thesis, figure 8.3's gains"], reports["scheduled, rock known"]


def grid_tables(thesis, scheduled):
    by_name = lambda rows: {r["scenario"]: r for r in rows}
    thesis, scheduled = by_name(thesis), by_name(scheduled)
    mark = lambda r: "" if r["meets_targets"] == "1" else " ✗"
    rocks = list(SHORT)
    print("\n| N_ref (rev/min) | " + " | ".join(SHORT[r] for r in rocks) + " |")
    print("| --- |" + " --- |" * len(rocks))
    for rpm in range(20, 131, 10):
        cells = []
        for rock in rocks:
            t, s = thesis[f"{rock}-{rpm}"], scheduled[f"{rock}-{rpm}"]
            cell = lambda r: f"{float(r['feed_ptp_psi']):.0f}/{float(r['settled_error_in_per_rev']):.3f}{mark(r)}"
            cells.append(f"{cell(t)} → {cell(s)}")
        print(f"| {rpm} | " + " | ".join(cells) + " |")
    print("\n| interface | N_ref | thesis: peak R/N, P_rot over max (s), swing (psi) | scheduled |")
    print("| --- | --- | --- | --- |")
    for name in sorted(n for n in thesis if "-to-" in n):
        upper, rest = name.split("-to-")
        lower, rpm = rest.rsplit("-", 1)
        cell = lambda r: (f"{0.5 + float(r['overshoot_in_per_rev']):.2f}, {float(r['prot_over_s']):.1f}, "
                          f"{float(r['feed_ptp_psi']):.0f}{mark(r)}")
        print(f"| {SHORT[upper]} → {SHORT[lower]} | {rpm} | {cell(thesis[name])} | {cell(scheduled[name])} |")


def ensemble_table():
    fig83 = os.path.join(SCENARIOS, "fig8-3.json")
    print("\n| seed | scheduled, shipped gains: runs meeting the targets (of 200) | thesis's controller |")
    print("| --- | --- | --- |")
    for seed in range(1, 7):
        text = drillkit("tune", "--model", MODEL, "--scenarios", fig83, "--ensemble", "1",
                        "--holdout", "200", "--perturb", "rpm=20:130", "--seed", str(seed),
                        "--gains", TUNED)
        met = dict(re.findall(r"^  (reporting|thesis): met in (\d+) of 200", text, re.M))
        print(f"| {seed} | {met['reporting']} | {met['thesis']} |")


def main():
    margins_table()
    with tempfile.TemporaryDirectory() as folder:
        print()
        thesis, scheduled = comparison_table(folder)
        grid_tables(thesis, scheduled)
    ensemble_table()


if __name__ == "__main__":
    main()
