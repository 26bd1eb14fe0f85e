#!/usr/bin/env python3
"""Runs the four chapter 8 scenarios under each reading of the thesis's open controller
details and prints a Markdown table of what each reading gives (docs/validation.md).

Usage: docs/validation/readings.py [path/to/drillkit]   (default build/cli/drillkit)
Needs only Python 3's standard library and a built drillkit.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DRILLKIT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/cli/drillkit")
MODEL = os.path.join(ROOT, "samples/models/delta-mine-1990.json")
STRATA = os.path.join(ROOT, "samples/strata/chapter8-five-layers.json")

# (label, controller overrides, plant overrides); the first row is drillkit's default.
READINGS = [
    ("default: Ki per sample, 1-sample computation delay, derivative minor loop, 1 Hz error filter, exact delay", {}, {}),
    ("Ki per second", {"integral_gain": "per_second"}, {}),
    ("no computation delay", {"computation_delay_samples": 0}, {}),
    ("Ki per second, no computation delay", {"integral_gain": "per_second", "computation_delay_samples": 0}, {}),
    ("minor loop as printed, Kv/(1+Tn s)", {"minor_loop": "lag"}, {}),
    ("error filter 50 Hz, as printed", {"error_filter_hz": 50.0}, {}),
    ("4th-order Pade delays", {}, {"delay": "pade4"}),
]

SHORT = {"bankston_fork_limestone": "BFL", "sandy_shale": "SS", "anvil_rock_sandstone": "ARS",
         "lawson_shale": "LS", "brereton_limestone": "BL"}


def run(figure, controller, plant):
    with open(os.path.join(ROOT, "samples/scenarios", figure + ".json")) as f:
        scenario = json.load(f)
    scenario["strata"] = STRATA
    for key, value in controller.items():
        if key == "error_filter_hz":
            scenario["controller"]["rn_loop"][key] = value
            scenario["controller"]["rot_loop"][key] = value
        else:
            scenario["controller"][key] = value
    scenario.setdefault("plant", {}).update(plant)
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(scenario, f)
        path = f.name
    try:
        out = subprocess.run([DRILLKIT, "simulate", "--model", MODEL, "--scenario", path],
                             check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(path)
    switches = [(float(t), float(d), to) for t, d, to in
                re.findall(r"^([\d.]+)\s+([\d.]+)\s+regulate (R/N|P_rot)$", out, re.M)]
    layers = {}
    for line in out.splitlines():
        cells = line.split()
        if cells and cells[0] in SHORT:
            layers[SHORT[cells[0]]] = {"peak": float(cells[2]), "settled": float(cells[4]),
                                       "osc": cells[8], "ptp": cells[-1]}
    return switches, layers


def osc(layers, rock):
    layer = layers[rock]
    return layer["osc"] if layer["osc"] == "none" else f"{layer['osc']} ({layer['ptp']} psi)"


def main():
    print("| reading | fig 8.3: to P_rot, back to R/N, to P_rot (ft) | 8.3: SS peak R/N; settled SS/ARS/LS | 8.3 oscillation SS/ARS/LS | 8.4 oscillation SS/ARS/LS | 8.5 oscillation SS/LS | 8.6 oscillation SS/LS |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for label, controller, plant in READINGS:
        s83, l83 = run("fig8-3", controller, plant)
        _, l84 = run("fig8-4", controller, plant)
        _, l85 = run("fig8-5", controller, plant)
        _, l86 = run("fig8-6", controller, plant)
        switches = ", ".join(f"{d:.2f} {'P' if to == 'P_rot' else 'R'}" for _, d, to in s83) or "none"
        settled = "/".join(f"{l83[r]['settled']:.2f}" for r in ("SS", "ARS", "LS"))
        print(f"| {label} | {switches} | {l83['SS']['peak']:.2f}; {settled} | "
              f"{' / '.join(osc(l83, r) for r in ('SS', 'ARS', 'LS'))} | "
              f"{' / '.join(osc(l84, r) for r in ('SS', 'ARS', 'LS'))} | "
              f"{' / '.join(osc(l85, r) for r in ('SS', 'LS'))} | "
              f"{' / '.join(osc(l86, r) for r in ('SS', 'LS'))} |")


if __name__ == "__main__":
    main()
