#!/usr/bin/env python3
"""Algorithm 1 (thesis 4.5.5): `umbra blind estimate` against a straightforward NumPy
implementation of the same algorithm, whole process on both sides, in one run on this machine.

Run: pip install numpy && cargo build --release && python3 benches/blind_numpy.py
(with the Python package installed, also the library calls in one process).
The NumPy side is what a user would write: rfft2 cross-correlation zero-padded to 2H - 1, the
argmax converted to a shift about the centre, the shifted frame zero-filled, the running geometric
mean through logs. Both read the same .npy video of 101 frames of 128 x 128 and run 100
iterations with the same draws (frames 0, 1, ..., 99 of the difference video: --draws sequential),
so the estimates must agree to rounding. Whole process: each side timed as the median of 5 runs
(NumPy's share includes starting Python and importing NumPy, about 0.2 s here). In process: the
median of 5 calls of `umbra.blind_estimate` against the same NumPy function, both on the loaded
array.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

NUMPY_SIDE = r'''
import sys, numpy as np


def algorithm1(v, k_max):
    d = np.abs(np.diff(v, axis=0))
    h, w = d.shape[1:]
    ph, pw = 2 * h - 1, 2 * w - 1
    a = d[0].copy()
    for k in range(2, k_max + 1):
        b = d[k - 1]
        c = np.fft.irfft2(np.fft.rfft2(a, (ph, pw)) * np.conj(np.fft.rfft2(b, (ph, pw))), (ph, pw))
        c = np.roll(c, (h - 1, w - 1), axis=(0, 1))  # index h - 1 is the zero shift
        i, j = np.unravel_index(np.argmax(c), c.shape)
        dr, dc = i - (h - 1), j - (w - 1)
        s = np.zeros_like(b)
        s[max(dr, 0):h + min(dr, 0), max(dc, 0):w + min(dc, 0)] = b[max(-dr, 0):h - max(dr, 0), max(-dc, 0):w - max(dc, 0)]
        with np.errstate(divide="ignore"):
            a = np.exp((k - 1) / k * np.log(a) + np.log(s) / k)
    return a


if __name__ == "__main__":
    np.save(sys.argv[3], algorithm1(np.load(sys.argv[1]), int(sys.argv[2])))
'''


def med(cmd, runs=5):
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    umbra = os.environ.get("UMBRA_BIN", "target/release/umbra")
    with tempfile.TemporaryDirectory() as d:
        scene = os.path.join(d, "s.toml")
        with open(scene, "w") as f:
            f.write("scene = 65\noccluder = 64\ncorrelation_rounds = 10\nframes = 101\nsnr_db = 25.0\n"
                    "snr_on = \"difference\"\nseed = 1\n[motion.lights]\nper_frame = 2\n")
        video = os.path.join(d, "v.npy")
        subprocess.run([umbra, "blind", "simulate", scene, "--out", video], check=True, capture_output=True)
        script = os.path.join(d, "np_alg1.py")
        with open(script, "w") as f:
            f.write(NUMPY_SIDE)
        ue, ne = os.path.join(d, "u.npy"), os.path.join(d, "n.npy")
        ucmd = [umbra, "blind", "estimate", video, "--iterations", "100", "--draws", "sequential", "--out", ue]
        ncmd = [sys.executable, script, video, "100", ne]
        tu, tn = med(ucmd), med(ncmd)
        a, b = np.load(ue), np.load(ne)
        err = np.max(np.abs(a - b)) / np.max(np.abs(b))
        print("| case | umbra blind estimate (s) | NumPy (s) | NumPy / umbra | estimates agree (max rel. diff) |")
        print("|---|---|---|---|---|")
        print(f"| whole process: 100 iterations, 101 frames of 128 x 128 | {tu:.3f} | {tn:.3f} | {tn / tu:.2f}x | {err:.1e} |")
        try:
            import umbra as um
        except ImportError:
            print("(the Python package is not installed: no in-process row)")
            return
        sys.path.insert(0, d)
        import np_alg1

        v = np.load(video)

        def med_call(f, runs=5):
            ts = []
            for _ in range(runs):
                t0 = time.perf_counter()
                out = f()
                ts.append(time.perf_counter() - t0)
            return statistics.median(ts), out

        tu, (eu, _, _) = med_call(lambda: um.blind_estimate(v, iterations=100, draws="sequential"))
        tn, en = med_call(lambda: np_alg1.algorithm1(v, 100))
        err = np.max(np.abs(eu - en)) / np.max(np.abs(en))
        print(f"| in process: umbra.blind_estimate against the NumPy function | {tu:.3f} | {tn:.3f} | {tn / tu:.2f}x | {err:.1e} |")


if __name__ == "__main__":
    main()
