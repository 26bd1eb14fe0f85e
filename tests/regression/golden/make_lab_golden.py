#!/usr/bin/python3
"""Writes lab_pdc_rop.json: the independent least-squares solution the lab-sweep fit test
compares against. Run with Debian's python3-numpy (not needed to run the tests):
    /usr/bin/python3 tests/regression/golden/make_lab_golden.py

The data: ../shared/data/public/lab-pdc-rop/ROP_data_Akhtarmanesh_SWG.csv, read in place
(it is not copied into the repository). A test series is a bit (its `name` and number of
blades `NOB`); each is fitted as ln R = ln K + x ln W + y ln N with numpy.linalg.lstsq, W in
klbf (the file's WOB is lbf) and R in ft/hr, or ln R = ln K + x ln W where the series ran at
one speed. R^2 as eq 5.5 (in ln R).
"""
import csv
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "../../../../shared/data/public/lab-pdc-rop/ROP_data_Akhtarmanesh_SWG.csv")

series = {}
with open(DATA, encoding="utf-8-sig") as f:
    for row in csv.DictReader(f):
        row = {k.strip(): v.strip() for k, v in row.items()}
        key = row["name"] + "/" + row["NOB"]
        series.setdefault(key, []).append(
            (float(row["WOB"]) / 1000.0, float(row["RPM"]), float(row["ROP data"])))

out = {"what": "numpy.linalg.lstsq on ln R = ln K + x ln W (+ y ln N), per test series",
       "numpy_version": np.__version__, "series": {}}
for key, rows in sorted(series.items()):
    w, n, r = (np.array(c) for c in zip(*rows))
    one_speed = np.ptp(n) <= 0.02 * n.max()
    columns = [np.ones_like(w), np.log(w)] + ([] if one_speed else [np.log(n)])
    a = np.column_stack(columns)
    y = np.log(r)
    p, *_ = np.linalg.lstsq(a, y, rcond=None)
    residual = y - a @ p
    r2 = 1.0 - residual @ residual / ((y - y.mean()) @ (y - y.mean()))
    out["series"][key] = {"observations": len(rows), "one_speed": bool(one_speed),
                          "ln_K": p[0], "x": p[1], "y": None if one_speed else p[2], "r2": r2}
with open(os.path.join(HERE, "lab_pdc_rop.json"), "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
