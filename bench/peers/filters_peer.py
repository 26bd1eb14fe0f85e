#!/usr/bin/python3
"""SciPy peer of bench/filters_bench.cc: the same signal chain, run by the bench in the same
run on the same data. Needs Debian's python3-scipy. Prints "wall_s peak_mb checksum".

    filters_peer.py chain SAMPLES CHANNELS   the chain on the bench's generated channels
    filters_peer.py derive WAV MAP           the chain over a synth recording's channels

The chain (section 5.1): 2-pole Butterworth anti-alias at 3.6 Hz, decimation (the output k
is the filtered input at k factor + factor - 1, as drillkit's Decimator), the 33-tap Hamming
depth FIR with a 0.5 Hz edge at 10 Hz, first difference in ft/hr; both filters started in
their steady state for the first sample (sosfilt_zi, lfilter_zi), as drillkit starts them.
"""
import json
import resource
import sys
import time

import numpy as np
from scipy import signal
from scipy.io import wavfile


def depth_fir():
    return signal.firwin(33, 0.5, fs=10.0)


def anti_alias_decimate(x, fs, factor):
    sos = signal.butter(2, 3.6, fs=fs, output="sos")
    y, _ = signal.sosfilt(sos, x, zi=signal.sosfilt_zi(sos) * x[0])
    return y[factor - 1::factor]


def smooth_and_rate(d, taps):
    z, _ = signal.lfilter(taps, [1.0], d, zi=signal.lfilter_zi(taps, [1.0]) * d[0])
    return z, np.diff(z) * 10.0 * 3600.0


def chain(samples, channels):
    """The chain's time alone (each channel's data made first, untimed), and the checksum."""
    taps = depth_fir()
    checksum = 0.0
    seconds = 0.0
    for c in range(channels):
        n = np.arange(samples, dtype=np.int64)
        x = (n * (2 * c + 3) % 1009) / 1009.0 + 0.5 * ((n % 97) / 97.0) + n / samples
        del n
        start = time.perf_counter()
        z, rate = smooth_and_rate(anti_alias_decimate(x, 100.0, 10), taps)
        checksum += rate.sum() + z.sum()
        seconds += time.perf_counter() - start
    return seconds, checksum


def derive(wav_path, map_path):
    with open(map_path) as f:
        channel_map = json.load(f)
    fs, data = wavfile.read(wav_path, mmap=True)
    full_scale = channel_map.get("full_scale_volts", 1.0)
    taps = depth_fir()
    factor = int(round(fs / 10.0))
    checksum = 0.0
    for spec in channel_map["channels"]:
        if "index" not in spec:
            continue
        volts = data[:, spec["index"]].astype(np.float64) * (full_scale / 32768.0)
        calibration = spec.get("calibration", {})
        values = calibration.get("gain", 1.0) * volts + calibration.get("offset", 0.0)
        d = anti_alias_decimate(values, float(fs), factor)
        if spec["quantity"] == "head_position":
            z, rate = smooth_and_rate(d, taps)
            checksum += rate.sum()
        checksum += d.sum()
    return checksum


def main():
    if sys.argv[1] == "chain":
        wall, checksum = chain(int(sys.argv[2]), int(sys.argv[3]))
    else:
        start = time.perf_counter()
        checksum = derive(sys.argv[2], sys.argv[3])
        wall = time.perf_counter() - start
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"{wall:.6f} {peak_mb:.3f} {checksum:.17g}")


if __name__ == "__main__":
    main()
