#!/usr/bin/env python3
"""Re-measures the strata feed-forward figures of docs/control.md with drillkit simulate.

Usage: scripts/feed_forward_figures.py [DRILLKIT]  (default build/cli/drillkit)

Prints, for figure 8.3's five layers: the time through them and the R/N peak after the
Bankston Fork to Sandy Shale interface, for feedback alone, each feed-forward lead, the
thesis's controller with and without the feed-forward, and the known column shifted against
the plant's with each depth margin; the rate lost is 1 - t(feedback) / t(run).
"""
import copy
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
STRATA = json.load(open(os.path.join(ROOT, "samples/strata/chapter8-five-layers.json")))


def scenario(name):
    doc = json.load(open(os.path.join(SCENARIOS, name + ".json")))
    doc["strata"] = STRATA  # inline, so the copy runs from any folder
    return doc


def run(doc, folder):
    path = os.path.join(folder, "scenario.json")
    with open(path, "w") as out:
        json.dump(doc, out)
    text = subprocess.run([DRILLKIT, "simulate", "--model", MODEL, "--scenario", path],
                          capture_output=True, text=True, check=True).stdout
    seconds = float(re.search(r"reached [0-9.]+ ft in ([0-9.]+) s", text).group(1))
    sandy = next(line.split() for line in text.splitlines() if line.startswith("sandy_shale"))
    return seconds, float(sandy[2])


def main():
    with tempfile.TemporaryDirectory() as folder:
        feedback_s, peak = run(scenario("fig8-3-scheduled"), folder)
        print(f"scheduled, feedback alone: {feedback_s:.1f} s, peak {peak:.3f} in/rev")
        ahead = scenario("fig8-3-feed-forward")
        for lead_s in (0.5, 0.8, 1.2):
            doc = copy.deepcopy(ahead)
            doc["controller"]["feed_forward"]["lead_s"] = lead_s
            seconds, peak = run(doc, folder)
            print(f"scheduled, lead {lead_s} s: {seconds:.1f} s, peak {peak:.3f} in/rev, "
                  f"rate lost {100 * (1 - feedback_s / seconds):.2f} %")
        thesis = scenario("fig8-3")
        thesis_s, peak = run(thesis, folder)
        print(f"thesis, feedback alone: {thesis_s:.1f} s, peak {peak:.3f} in/rev")
        thesis["controller"]["feed_forward"] = ahead["controller"]["feed_forward"]
        seconds, peak = run(thesis, folder)
        print(f"thesis, lead 0.8 s: {seconds:.1f} s, peak {peak:.3f} in/rev, "
              f"rate lost {100 * (1 - thesis_s / seconds):.2f} %")
        for margin_ft in (0.0, 0.03, 0.06):
            for offset_ft in (-0.05, -0.02, 0.02, 0.05):
                doc = copy.deepcopy(ahead)
                doc["controller"]["feed_forward"]["depth_margin_ft"] = margin_ft
                layers = copy.deepcopy(STRATA["layers"])
                for i, layer in enumerate(layers):
                    if i > 0:
                        layer["top_ft"] += offset_ft
                    if i + 1 < len(layers):
                        layer["bottom_ft"] += offset_ft
                doc["known_strata"] = {"schema": "drillkit.strata/1", "layers": layers}
                seconds, peak = run(doc, folder)
                print(f"margin {margin_ft} ft, column off {offset_ft:+} ft: {seconds:.1f} s, "
                      f"peak {peak:.3f} in/rev, rate lost {100 * (1 - feedback_s / seconds):.2f} %")


if __name__ == "__main__":
    main()
