#!/usr/bin/python3
"""SciPy peer of bench/fit_bench.cc, run by it in the same run on the same data (made by the
same formulas). Needs Debian's python3-numpy and python3-scipy.
    fit_peer.py OBSERVATIONS REPEATS
Prints "log_fit_s rock_fit_s step_fit_s x wn x_r b_warren": the best of REPEATS runs of
  - numpy.linalg.lstsq on ln R = ln K + x ln W + y ln N (with the standard errors),
  - the whole rock fit as drillkit does it (the Huber rule, the log fit, three forms in R
    space by least_squares and Maurer's in closed form, P_dist with its rule, Warren's
    torque model),
  - least_squares of eq 6.2's closed-form step response, delayed, for a 10 s step at 200 Hz
    (easier than drillkit's job, which simulates the response to any recorded set-point);
then the log fit's x, the step fit's wn, and the rock fit's R-space power-law x and Warren's
form's b, for the bench to print beside drillkit's.
"""
import sys
import time

import numpy as np
from scipy import signal
from scipy.optimize import least_squares


def observations(n):
    i = np.arange(n, dtype=np.int64)
    w = 500.0 + (i * 7919 % 2000)
    rpm = 30.0 + (i * 104729 % 90)
    r = 0.01 * w ** 0.8 * rpm ** 1.1 * np.exp(0.05 * np.sin(0.7 * i))
    return w, rpm, r


def log_fit(w, rpm, r):
    a = np.column_stack([np.ones_like(w), np.log(w), np.log(rpm)])
    y = np.log(r)
    p, res, *_ = np.linalg.lstsq(a, y, rcond=None)
    s2 = res[0] / (len(y) - 3)
    se = np.sqrt(np.diag(s2 * np.linalg.inv(a.T @ a)))
    return p, se


def huber_keep(a, y, k=1.345, sigmas=3.0, floor=0.02):
    """Huber IRLS with the MAD scale, then the observations within `sigmas` robust sigmas."""
    beta, *_ = np.linalg.lstsq(a, y, rcond=None)
    for _ in range(100):
        r = y - a @ beta
        scale = max(1.4826 * np.median(np.abs(r - np.median(r))), floor)
        root_w = np.sqrt(np.minimum(1.0, k * scale / np.maximum(np.abs(r), 1e-300)))
        nxt, *_ = np.linalg.lstsq(a * root_w[:, None], y * root_w, rcond=None)
        done = np.linalg.norm(nxt - beta) <= 1e-12 * (1 + np.linalg.norm(beta))
        beta = nxt
        if done:
            break
    return np.abs(y - a @ beta) / scale <= sigmas


def rock_fit(w, rpm, r, dist):
    """The same job as drillkit's rock fit: the Huber rule, the log fit, the power law and
    Cunningham's and Warren's forms in R space, Maurer's in closed form, P_dist = a W^b with
    its rule, and Warren's torque model."""
    a = np.column_stack([np.ones_like(w), np.log(w), np.log(rpm)])
    keep = huber_keep(a, np.log(r))
    w, rpm, r, dist = w[keep], rpm[keep], r[keep], dist[keep]
    p, _ = log_fit(w, rpm, r)
    power_law = least_squares(lambda q: r - np.exp(q[0] + q[1] * np.log(w) + q[2] * np.log(rpm)),
                              p, method="lm")
    f = w * w * rpm
    f @ r / (f @ f)
    least_squares(lambda q: r - np.exp(q[0] + q[1] * np.log(w)) * rpm, p[:2], method="lm")
    start, *_ = np.linalg.lstsq(np.column_stack([1 / (rpm * w * w), 1 / rpm]), 1 / r, rcond=None)
    warren = least_squares(
        lambda q: r - 1 / (np.exp(q[0]) / (rpm ** q[1] * w * w) + np.exp(q[2]) / rpm),
        [np.log(max(start[0], 1e-12)), 1.0, np.log(max(start[1], 1e-12))], method="lm")
    ad = np.column_stack([np.ones_like(w), np.log(w)])
    keep = huber_keep(ad, np.log(dist))
    np.linalg.lstsq(ad[keep], np.log(dist[keep]), rcond=None)
    rn = r / (5 * rpm)
    np.linalg.lstsq(np.column_stack([w, np.sqrt(rn) * w]), dist, rcond=None)
    return power_law.x[1], warren.x[1]


def step():
    t = np.arange(2400) / 200.0
    wn, zeta, delay, gain = 4.7, 0.65, 0.2, 0.99
    y = 40.0 * gain + 20.0 * gain * unit_step(t - 2.0 - delay, wn, zeta) + 0.05 * np.sin(37.0 * t)
    return t, y


def unit_step(tau, wn, zeta):
    """The closed-form step response the data are made with."""
    wd = wn * np.sqrt(1 - zeta * zeta)
    tp = np.maximum(tau, 0.0)
    out = 1 - np.exp(-zeta * wn * tp) * (np.cos(wd * tp) + zeta / np.sqrt(1 - zeta * zeta) * np.sin(wd * tp))
    return np.where(tau > 0, out, 0.0)


def step_fit(t, y):
    def residual(q):
        wn, zeta, delay, gain = q
        return y - (40.0 * gain + 20.0 * gain * unit_step(t - 2.0 - delay, wn, zeta))
    fit = least_squares(residual, [3.0, 0.5, 0.15, 1.0],
                        bounds=([0.05, 0.01, 0.0, 0.01], [200.0, 0.99, 2.0, 100.0]))
    return fit.x


def best(f, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    return min(times), out


def main():
    n, repeats = int(float(sys.argv[1])), int(sys.argv[2])
    w, rpm, r = observations(n)
    log_s, (p, _) = best(lambda: log_fit(w, rpm, r), repeats)
    rock_s, (x_r, b_warren) = best(lambda: rock_fit(w, rpm, r, 3.0 * w ** 0.75), repeats)
    t, y = step()
    step_s, q = best(lambda: step_fit(t, y), repeats)
    print(f"{log_s:.6f} {rock_s:.6f} {step_s:.6f} {p[1]:.9f} {q[0]:.6f} {x_r:.12f} {b_warren:.12f}")


if __name__ == "__main__":
    main()
