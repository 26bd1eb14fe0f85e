#!/usr/bin/python3
"""drillkit's penetration-rate law on the Volve USROP depth logs against numpy.linalg.lstsq.

For each of F-7, F-9 and F-9A this script reads the log itself (csv module, no drillkit code;
the data stay in ../shared, and the columns are found by the quantities of the channel map
drillkit is given, whose units this script converts on its own), averages it per 10 ft
interval of measured depth ([k 10, (k + 1) 10) ft, weight on bit in klbf,
rotary speed in rev/min, rate of penetration in ft/hr, from the file's kkgf, rpm and m/h),
leaves out the intervals that drillkit's `fit --discards` names for the rate fit (its screens
are drillkit's own rules; the arithmetic after them is what is checked), and solves
ln R = ln K + x ln W + y ln N by numpy.linalg.lstsq. drillkit's K, x and y must equal the
solution to 1e-9 (relative for K): both are least squares on the same averages, drillkit's by
QR (Cholesky QR for a design of 64 rows and more, Householder's below), numpy's by LAPACK's
SVD, so they agree to rounding, far inside 1e-9.

Usage: volve_rate_law_lstsq.py DRILLKIT SOURCE_DIR SHARED_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

KLBF_PER_KKGF = 2.2046226218
FT_PER_M = 1.0 / 0.3048
INTERVAL_FT = 10.0
LOGS = ["USROP_A1_F-7_depth.csv", "USROP_A6_F-9_depth.csv", "USROP_A0_F-9A_depth.csv"]


def columns_of(map_path):
    """The log's column for each quantity, from the map, with the unit this script expects."""
    with open(map_path) as f:
        channel_map = json.load(f)
    expected = {"weight_on_bit": "kkgf", "rotary_speed": "rpm", "penetration_rate": "m/h"}
    columns = {"depth": channel_map["csv"]["index_column"]}
    if channel_map["csv"]["index_unit"] != "m":
        sys.exit(f"{map_path}: the index is converted from m here")
    for channel in channel_map["channels"]:
        unit = expected.get(channel["quantity"])
        if unit is not None:
            if channel["unit"] != unit:
                sys.exit(f"{map_path}: {channel['column']} is converted from {unit} here")
            columns[channel["quantity"]] = channel["column"]
    return columns


def interval_means(path, columns):
    sums = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            depth_ft = float(row[columns["depth"]]) * FT_PER_M
            values = (float(row[columns["weight_on_bit"]]) * KLBF_PER_KKGF,
                      float(row[columns["rotary_speed"]]),
                      float(row[columns["penetration_rate"]]) * FT_PER_M, depth_ft)
            if not all(math.isfinite(v) for v in values):
                continue
            k = math.floor(depth_ft / INTERVAL_FT)
            total = sums.setdefault(k, [0.0, 0.0, 0.0, 0.0, 0])
            for i, v in enumerate(values):
                total[i] += v
            total[4] += 1
    return [tuple(t[i] / t[4] for i in range(4)) for _, t in sorted(sums.items())]


def main():
    drillkit, source, shared = sys.argv[1:4]
    map_path = os.path.join(source, "tests/acquisition/maps/equinor-depth-log.channels.json")
    columns = columns_of(map_path)
    failures = 0
    with tempfile.TemporaryDirectory() as work:
        for log in LOGS:
            path = os.path.join(shared, "data/public/volve-usrop", log)
            model_path = os.path.join(work, log + ".model.json")
            discards_path = os.path.join(work, log + ".discards.csv")
            run = subprocess.run(
                [drillkit, "fit", path, "--channels", map_path, "--strata", os.path.join(source, "tests/regression/maps/one-unit-well.strata.json"),
                 "--interval", "10", "ft", "--base",
                 os.path.join(source, "samples/models/delta-mine-1990.json"), "-o", model_path,
                 "--discards", discards_path], capture_output=True, text=True)
            if run.returncode != 0:
                print(f"{log}: drillkit fit exited {run.returncode}: {run.stderr.strip()}")
                failures += 1
                continue
            with open(discards_path, newline="") as f:
                dropped = [float(r["depth_ft"]) for r in csv.DictReader(f)
                           if r["fit"] == "R = K W^x N^y"]
            kept = [m for m in interval_means(path, columns)
                    if not any(abs(m[3] - d) < 1e-3 for d in dropped)]
            a = np.array([[1.0, math.log(w), math.log(n)] for w, n, _, _ in kept])
            b = np.array([math.log(r) for _, _, r, _ in kept])
            (ln_k, x, y), *_ = np.linalg.lstsq(a, b, rcond=None)
            with open(model_path) as f:
                law = json.load(f)["rocks"]["volve_well"]["penetration_rate"]
            errors = {"K": abs(law["K"] / math.exp(ln_k) - 1.0), "x": abs(law["x"] - x),
                      "y": abs(law["y"] - y)}
            ok = all(e <= 1e-9 for e in errors.values()) and law["observations"] == len(kept)
            failures += not ok
            print(f"{log}: {len(kept)} intervals kept; numpy K {math.exp(ln_k):.10g} x {x:.10g} "
                  f"y {y:.10g}; drillkit K {law['K']:.10g} x {law['x']:.10g} y {law['y']:.10g} "
                  f"({law['observations']} observations); largest difference "
                  f"{max(errors.values()):.2e}: {'ok' if ok else 'FAILED'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
