"""drillkit.fit from Python on a DataFrame of N observations against the C++ call alone on
the same table already converted (drillkit._drillkit.fit), in one run: the cost of the
crossing (issue 17's bar: at most 10 % over the C++ call). The observations are fit_bench's
formula, term for term. Usage: PYTHONPATH=build/python python3 bench/python_fit_bench.py
[observations=1e5] [repeats=5]"""
import sys
import time

import numpy as np
import pandas as pd

import drillkit
from drillkit import _drillkit


def frame(count):
    i = np.arange(count, dtype=np.int64)
    w = 500.0 + (i * 7919 % 2000)
    n = 30.0 + (i * 104729 % 90)
    r = 0.01 * w ** 0.8 * n ** 1.1 * np.exp(0.05 * np.sin(0.7 * i))
    return pd.DataFrame({"log": "bench", "test": 0, "stepped": "", "start_s": 0.0, "end_s": 0.0,
                         "rock": "rock", "feed_psi": w, "rpm": n, "rpm_setpoint": np.nan,
                         "dist_psi": 3.0 * w ** 0.75, "rate_ft_per_hr": r,
                         "rn_in_per_rev": r / (5.0 * n), "valid_fraction": 1.0})


def interleaved(repeats, calls):
    """The best time of each call, the calls taking turns so that both see the same machine."""
    times = [[] for _ in calls]
    results = [None for _ in calls]
    for _ in range(repeats):
        for k, call in enumerate(calls):
            start = time.perf_counter()
            results[k] = call()
            times[k].append(time.perf_counter() - start)
    return [(min(t), result) for t, result in zip(times, results)]


def main():
    count = int(float(sys.argv[1])) if len(sys.argv) > 1 else 100_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    observations = frame(count)
    converted = drillkit._observed(observations)
    (cpp_s, cpp), (python_s, python), (convert_s, _) = interleaved(
        repeats, [lambda: _drillkit.fit(converted), lambda: drillkit.fit(observations),
                  lambda: drillkit._observed(observations)])
    same = [(e.name, e.value) for e in cpp.rocks[0].rate.parameters] == \
        [(e.name, e.value) for e in python.rocks[0].rate.parameters]
    print(f"python_fit_bench: {count} observations, best of {repeats} runs each")
    print(f"{'call':58s} {'seconds':>10s}")
    print(f"{'C++ FitSteadyState on the converted table':58s} {cpp_s:10.4f}")
    print(f"{'drillkit.fit(DataFrame), conversion included':58s} {python_s:10.4f}")
    print(f"{'  of which the DataFrame to table conversion':58s} {convert_s:10.4f}")
    print(f"overhead over the C++ call: {100.0 * (python_s / cpp_s - 1.0):.1f} %; "
          f"same fit: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
