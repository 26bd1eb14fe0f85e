#!/usr/bin/python3
"""Writes the SciPy golden vectors the filter tests compare against.

Run with Debian's python3-scipy (not needed to run the tests):
    /usr/bin/python3 tests/filters/golden/make_golden.py
Each file says what it holds: taps of scipy.signal.firwin, SOS of scipy.signal.butter and
the output of scipy.signal.sosfilt on a fixed test signal, zero-phase and long-FIR outputs and
Welch spectra, each with the call that made it.
"""
import json
import os

import numpy as np
import scipy
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))


def test_signal(n, fs):
    """A fixed signal: a step at 1/4 of the record, two sines and a ramp."""
    t = np.arange(n) / fs
    x = 0.3 * np.sin(2 * np.pi * 0.2 * t) + 0.1 * np.sin(2 * np.pi * 0.37 * fs * t) + 0.05 * t / t[-1]
    x[n // 4:] += 1.0
    return x


def write(name, payload):
    payload["scipy_version"] = scipy.__version__
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(payload, f, indent=1)
        f.write("\n")


firs = {
    "fir1_32_0.1_matlab_reading": dict(numtaps=33, cutoff=0.5, fs=10.0, window="hamming"),
    "fir_32_literal_0.1hz": dict(numtaps=33, cutoff=0.1, fs=10.0, window="hamming"),
    "hann_50": dict(numtaps=51, cutoff=50.0, fs=1000.0, window="hann"),
    "blackman_40": dict(numtaps=41, cutoff=2.0, fs=10.0, window="blackman"),
    "kaiser6_64": dict(numtaps=65, cutoff=100.0, fs=1000.0, window=("kaiser", 6.0)),
}
out = {"what": "scipy.signal.firwin(numtaps, cutoff, window=window, fs=fs) taps", "filters": {}}
for name, args in firs.items():
    taps = signal.firwin(args["numtaps"], args["cutoff"], window=args["window"], fs=args["fs"])
    window = args["window"]
    out["filters"][name] = {
        "numtaps": args["numtaps"], "cutoff_hz": args["cutoff"], "fs_hz": args["fs"],
        "window": window if isinstance(window, str) else window[0],
        "kaiser_beta": 0.0 if isinstance(window, str) else window[1],
        "taps": taps.tolist(),
        "filtered": signal.lfilter(taps, [1.0], test_signal(400, args["fs"])).tolist(),
    }
write("firwin.json", out)

iirs = {
    "anti_alias_2_3.6hz_at_10hz": (2, 3.6, 10.0),
    "dynamics_4_50hz_at_1khz": (4, 50.0, 1000.0),
    "odd_5_0.8hz_at_10hz": (5, 0.8, 10.0),
    "order_8_120hz_at_1khz": (8, 120.0, 1000.0),
}
out = {"what": "scipy.signal.butter(order, cutoff, fs=fs, output='sos') and sosfilt of the test signal",
       "filters": {}}
for name, (order, cutoff, fs) in iirs.items():
    sos = signal.butter(order, cutoff, fs=fs, output="sos")
    x = test_signal(600, fs)
    freqs = np.linspace(0, fs / 2, 9)[:-1]
    _, h = signal.sosfreqz(sos, worN=freqs, fs=fs)
    out["filters"][name] = {
        "order": order, "cutoff_hz": cutoff, "fs_hz": fs,
        "sos": sos.tolist(),
        "filtered": signal.sosfilt(sos, x).tolist(),
        "response_hz": freqs.tolist(),
        "response_abs": np.abs(h).tolist(),
    }
out["test_signal"] = "0.3 sin(2 pi 0.2 t) + 0.1 sin(2 pi 0.37 fs t) + 0.05 t / t_end, plus 1 from n/4 on"
write("butter_sos.json", out)

# Zero-phase filtering with SciPy's default odd padding, and Matlab's padlen.
out = {"what": "scipy.signal.sosfiltfilt / filtfilt of the test signal (odd padding)", "cases": {}}
x10 = test_signal(300, 10.0)
sos = signal.butter(2, 3.6, fs=10.0, output="sos")
out["cases"]["sosfiltfilt_butter2_3.6hz_default"] = {
    "order": 2, "cutoff_hz": 3.6, "fs_hz": 10.0, "padlen": None,
    "output": signal.sosfiltfilt(sos, x10).tolist()}
sos5 = signal.butter(5, 0.8, fs=10.0, output="sos")
out["cases"]["sosfiltfilt_butter5_0.8hz_default"] = {
    "order": 5, "cutoff_hz": 0.8, "fs_hz": 10.0, "padlen": None,
    "output": signal.sosfiltfilt(sos5, x10).tolist()}
taps = signal.firwin(33, 0.5, fs=10.0)
out["cases"]["filtfilt_fir32_0.5hz_default"] = {
    "fir_order": 32, "cutoff_hz": 0.5, "fs_hz": 10.0, "padlen": None,
    "output": signal.filtfilt(taps, [1.0], x10).tolist()}
out["cases"]["filtfilt_fir32_0.5hz_matlab_padlen"] = {
    "fir_order": 32, "cutoff_hz": 0.5, "fs_hz": 10.0, "padlen": 96,
    "output": signal.filtfilt(taps, [1.0], x10, padlen=96).tolist()}
write("filtfilt.json", out)

# A long FIR (401 taps), which drillkit runs by FFT overlap-save: causal and zero-phase.
out = {"what": "scipy.signal.lfilter / filtfilt with a 401-tap Kaiser FIR (FFT path)", "cases": {}}
long_taps = signal.firwin(401, 20.0, window=("kaiser", 8.0), fs=1000.0)
x1k = test_signal(3000, 1000.0)
out["taps"] = long_taps.tolist()
out["cases"]["lfilter"] = signal.lfilter(long_taps, [1.0], x1k).tolist()
out["cases"]["filtfilt_default"] = signal.filtfilt(long_taps, [1.0], x1k).tolist()
write("long_fir.json", out)

# Welch PSD of the test signal plus seeded noise (the noise stored, so no RNG is matched).
rng = np.random.default_rng(7)
xw = test_signal(4096, 1000.0) + 0.2 * rng.standard_normal(4096)
out = {"what": "scipy.signal.welch(x, fs, window, nperseg, noverlap) with scaling='density'",
       "fs_hz": 1000.0, "x": xw.tolist(), "cases": {}}
for name, (window, nperseg, noverlap) in {
        "hann_256_default_overlap": ("hann", 256, None),
        "hamming_500_overlap_100": ("hamming", 500, 100),
        "blackman_255_no_overlap": ("blackman", 255, 0)}.items():
    f, pxx = signal.welch(xw, fs=1000.0, window=window, nperseg=nperseg, noverlap=noverlap)
    out["cases"][name] = {"window": window, "nperseg": nperseg,
                          "noverlap": nperseg // 2 if noverlap is None else noverlap,
                          "frequency_hz": f.tolist(), "density": pxx.tolist()}
write("welch.json", out)
