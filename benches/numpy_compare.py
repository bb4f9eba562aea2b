#!/usr/bin/env python3
"""FFT MI of a 0/1 mask: umbra's `mi_circulant` against the same formula in NumPy,
sum_k log2(1 + d |a_hat_k|^2 / (n (W + pJ))), in one run on this machine.

Two NumPy peers: the complex FFT over all n frequencies, and the real FFT a NumPy user would
write (np.fft.rfft, k = 0..n/2, every frequency other than 0 and n/2 counted twice by the
symmetry |a_hat_(n-k)| = |a_hat_k|). The ratio quoted against NumPy is the one against rfft.

Run: pip install numpy && cargo build --release && python3 benches/numpy_compare.py
Both sides are timed on the formula only, in the same run, as the best of 15 calls:
umbra reports `mi_seconds` from `umbra mi --json --repeat 15`.
"""
import json
import os
import subprocess
import tempfile
import time

import numpy as np

REPEAT = 15


def numpy_mi(a, theta, w, j):
    n = a.size
    p = a.mean()
    s = np.abs(np.fft.fft(a)) ** 2
    return np.log1p(theta * s / (n * (w + p * j))).sum() / np.log(2)


def numpy_mi_rfft(a, theta, w, j):
    n = a.size
    p = a.mean()
    s = np.abs(np.fft.rfft(a)) ** 2
    terms = np.log1p(theta * s / (n * (w + p * j)))
    total = 2.0 * terms.sum() - terms[0] - (terms[-1] if n % 2 == 0 else 0.0)
    return total / np.log(2)


def best_of(f, *args):
    best, value = float("inf"), None
    for _ in range(REPEAT):
        t = time.perf_counter()
        value = f(*args)
        best = min(best, time.perf_counter() - t)
    return value, best


def main():
    theta, w, j = 10.0, 1.0, 1.0
    sizes = [1 << k for k in (16, 18, 20, 22)]
    print("| n | umbra mi_circulant, best of 15 (ms) | NumPy rfft formula (ms) | NumPy fft formula (ms) | rfft / umbra | fft / umbra | agree |")
    print("|---|---|---|---|---|---|---|")
    for n in sizes:
        # A seeded random 0/1 mask: no exact spectral zeros, every frequency carries signal.
        a = np.random.default_rng(n).integers(0, 2, n).astype(np.float64)
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("".join("1" if x else "0" for x in a.astype(int)))
            path = f.name
        out = subprocess.run(["target/release/umbra", "mi", path, "--theta", str(theta), "--w", str(w), "--j", str(j), "--json", "--repeat", str(REPEAT)],
                             check=True, capture_output=True, text=True).stdout
        os.unlink(path)
        d = json.loads(out)
        mu, tu = d["mi_bits"], d["mi_seconds"]
        mr, tr = best_of(numpy_mi_rfft, a, theta, w, j)
        mc, tc = best_of(numpy_mi, a, theta, w, j)
        agree = abs(mu - mr) / abs(mr) < 1e-10 and abs(mu - mc) / abs(mc) < 1e-10
        print(f"| {n} | {tu * 1e3:.3f} | {tr * 1e3:.3f} | {tc * 1e3:.3f} | {tr / tu:.2f} | {tc / tu:.2f} | {agree} |", flush=True)


if __name__ == "__main__":
    main()
