#!/usr/bin/env python3
"""FFT MI of a 0/1 mask: umbra's `mi_circulant` against the same formula in NumPy,
sum_k log2(1 + d |a_hat_k|^2 / (n (W + pJ))), in one run on this machine.

Run: pip install numpy && cargo build --release && python3 benches/numpy_compare.py
Both sides are timed on the formula only, in the same run, as the best of 5 calls:
umbra reports `mi_seconds` from `umbra mi --json --repeat 5`.
"""
import json
import os
import subprocess
import tempfile
import time

import numpy as np


def numpy_mi(a, theta, w, j):
    n = a.size
    p = a.mean()
    s = np.abs(np.fft.fft(a)) ** 2
    return np.log1p(theta * s / (n * (w + p * j))).sum() / np.log(2)


def main():
    theta, w, j = 10.0, 1.0, 1.0
    print("| n | umbra mi_circulant, best of 5 (s) | NumPy formula, best of 5 (s) | NumPy / umbra | agree |")
    print("|---|---|---|---|---|")
    for n in [1 << 16, 1 << 20]:
        i = np.arange(n, dtype=np.uint64)
        a = ((i * np.uint64(2654435761)) >> np.uint64(7) & np.uint64(1)).astype(np.float64)
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("".join("1" if x else "0" for x in a.astype(int)))
            path = f.name
        out = subprocess.run(["target/release/umbra", "mi", path, "--theta", str(theta), "--w", str(w), "--j", str(j), "--json", "--repeat", "5"],
                             check=True, capture_output=True, text=True).stdout
        os.unlink(path)
        d = json.loads(out)
        mu, tu = d["mi"]["mi_bits"], d["mi_seconds"]
        tn = float("inf")
        for _ in range(5):
            t = time.perf_counter()
            mn = numpy_mi(a, theta, w, j)
            tn = min(tn, time.perf_counter() - t)
        print(f"| {n} | {tu:.4f} | {tn:.4f} | {tn / tu:.2f} | {abs(mu - mn) / abs(mn) < 1e-10} |", flush=True)


if __name__ == "__main__":
    main()
