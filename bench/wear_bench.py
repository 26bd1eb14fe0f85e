"""Bit wear found in whole synthetic logs, end to end: seeded sequences of production holes
drilled by `drillkit synth` (a shale over a sandstone, 7 ft a hole at 1200 psi and 80 rev/min),
each hole's K off the bit's level by a normal draw of `--hole-sd`'s 0.02 in ln K (the rock
from hole to hole), the first 20 holes unworn and then K 1 % less a hole (issue 19's wear),
and unworn sequences of 1000 holes beside them, all through `drillkit batch` (observe by
depth) and `drillkit track` with its defaults. Counts, per rock, the worn sequences whose
first alarm came within 10 holes of the wear's onset and those that alarmed before it, and
the unworn sequences that alarmed at all. docs/recognition.md holds the figures.
Usage: python3 bench/wear_bench.py [worn=20] [unworn=2] [drillkit=build/cli/drillkit]
[workdir] (a workdir of its own, removed after, unless one is given)"""
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODEL = os.path.join(SOURCE, "samples", "models", "delta-mine-1990.json")
UNWORN_HOLES = 20
WORN_HOLES = 10
UNWORN_SEQUENCE_HOLES = 1000
WEAR_PER_HOLE = 0.01
HOLE_SD_LN_K = 0.02


def run(args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"wear_bench: {' '.join(args[:2])} exited {done.returncode}: {done.stderr}")


def write(path, value):
    with open(path, "w", encoding="utf-8") as out:
        json.dump(value, out)


def main():
    sequences = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    unworn_sequences = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    drillkit = sys.argv[3] if len(sys.argv) > 3 else os.path.join(SOURCE, "build/cli/drillkit")
    own_workdir = len(sys.argv) <= 4
    workdir = tempfile.mkdtemp(prefix="wear_bench.") if own_workdir else sys.argv[4]
    write(os.path.join(workdir, "strata.json"),
          {"schema": "drillkit.strata/1", "layers": [
              {"top_ft": 0, "bottom_ft": 4, "rock": "lawson_shale"},
              {"top_ft": 4, "bottom_ft": 9, "rock": "anvil_rock_sandstone"}]})
    write(os.path.join(workdir, "drill.json"),
          {"schema": "drillkit.protocol/1", "sample_rate_hz": 100, "start_depth_ft": 1,
           "drilling": {"feed_psi": 1200, "rpm": 80}, "tests": [], "end_depth_ft": 8})
    start = time.perf_counter()
    holes = []

    def drill(bit, seed, count, wears):
        draws = random.Random(seed)
        for hole in range(1, count + 1):
            worn = max(0, hole - UNWORN_HOLES) if wears else 0
            scale = math.exp(draws.gauss(0.0, HOLE_SD_LN_K)) * (1.0 - WEAR_PER_HOLE) ** worn
            name = f"{bit}h{hole}"
            run([drillkit, "synth", "--model", MODEL, "--strata",
                 os.path.join(workdir, "strata.json"), "--protocol",
                 os.path.join(workdir, "drill.json"), "--seed", str(10000 * seed + hole),
                 "--k-scale", repr(scale), "-o", os.path.join(workdir, name + ".flac")])
            holes.append({"log": name + ".flac", "rig": "R1", "bit": bit})

    for sequence in range(1, sequences + 1):
        drill(f"worn{sequence}", sequence, UNWORN_HOLES + WORN_HOLES, True)
    for sequence in range(1, unworn_sequences + 1):
        drill(f"unworn{sequence}", 5000 + sequence, UNWORN_SEQUENCE_HOLES, False)
    write(os.path.join(workdir, "fleet.batch.json"),
          {"schema": "drillkit.batch/1", "output_dir": "out", "run": ["observe"],
           "observe_by": "depth", "strata": "strata.json", "holes": holes})
    run([drillkit, "batch", os.path.join(workdir, "fleet.batch.json")])
    run([drillkit, "track", os.path.join(workdir, "fleet.batch.json"), "--model", MODEL, "-o",
         os.path.join(workdir, "track.json")])
    with open(os.path.join(workdir, "track.json"), encoding="utf-8") as track_file:
        track = json.load(track_file)
    seconds = time.perf_counter() - start
    counts = {}
    unworn = {}
    for bit in track["bits"]:
        for rock in bit["rocks"]:
            alarms = [int(name.split("h")[1]) for name in rock["alarms"]]
            if bit["bit"].startswith("unworn"):
                tally = unworn.setdefault(rock["rock"], [0, 0])
                tally[0] += 1
                tally[1] += 1 if alarms else 0
                continue
            tally = counts.setdefault(rock["rock"], {"tracks": 0, "early": 0, "within": 0,
                                                     "delays": []})
            tally["tracks"] += 1
            if alarms and alarms[0] <= UNWORN_HOLES:
                tally["early"] += 1
            elif alarms and alarms[0] <= UNWORN_HOLES + WORN_HOLES:
                tally["within"] += 1
                tally["delays"].append(alarms[0] - UNWORN_HOLES)
    print(f"wear_bench: {sequences} sequences of {UNWORN_HOLES} unworn holes and {WORN_HOLES} "
          f"worn {100 * WEAR_PER_HOLE:.0f} % a hole, {unworn_sequences} of "
          f"{UNWORN_SEQUENCE_HOLES} unworn holes, hole spread {HOLE_SD_LN_K} in ln K, "
          f"{len(holes)} holes in {seconds:.1f} s")
    print(f"{'rock':24s} {'tracks':>7s} {'alarmed within 10 worn holes':>30s} "
          f"{'alarmed before the wear':>24s} {'median holes to alarm':>22s}")
    for name, tally in sorted(counts.items()):
        delays = sorted(tally["delays"])
        median = delays[len(delays) // 2] if delays else float("nan")
        print(f"{name:24s} {tally['tracks']:7d} "
              f"{tally['within']:10d} ({100.0 * tally['within'] / tally['tracks']:5.1f} %)"
              f"{'':11s} {tally['early']:6d} ({100.0 * tally['early'] / tally['tracks']:5.1f} %)"
              f"{'':6s} {median:>14}")
    for name, (tracks, alarmed) in sorted(unworn.items()):
        print(f"{name:24s} unworn, {UNWORN_SEQUENCE_HOLES} holes: {alarmed} of {tracks} "
              f"sequences alarmed")
    if own_workdir:
        shutil.rmtree(workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
