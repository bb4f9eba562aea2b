"""MI of a mask of 2^16 to 2^22 cells three ways, side by side in one run (docs/performance.md):

1. the Rust library call (`umbra mi FILE --repeat R --json` reports `mi_seconds`, the best of R
   calls of the library function inside the command, the mask already read);
2. the Python package, `umbra.mi(a, theta)` on a float64 numpy array (best of R);
3. the numpy formula a numpy user would write (best of R), with the real FFT (k = 0..n/2, every
   frequency other than 0 and n/2 counted twice):
   t = np.log1p(theta * abs(np.fft.rfft(a))**2 / (n * (w + p j))); (2 t.sum() - t[0] - t[-1]) / ln 2.

Run from the repository root after `cargo build --release` and `pip install ./python`:
    python benches/python_mi.py [--n 65536 1048576 ...] [--repeat 15]
"""

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import umbra


def best(f, repeat):
    t = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[1 << k for k in (16, 18, 20, 22)])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--umbra", default=str(Path("target/release/umbra")))
    args = ap.parse_args()
    print(f"best of {args.repeat}")
    print("| n | Rust library call (ms) | umbra.mi from Python (ms) | NumPy rfft formula (ms) | NumPy / umbra.mi | rel. difference |")
    print("|---|---|---|---|---|---|")
    for n in args.n:
        row(n, args)


def row(n, args):
    theta, w, j = 100.0, 1.0, 1.0
    rng = np.random.default_rng(7)
    a = (rng.random(n) < 0.5).astype(np.float64)
    p = a.mean()

    def numpy_formula():
        t = np.log1p(theta * np.abs(np.fft.rfft(a)) ** 2 / (n * (w + p * j)))
        return (2.0 * t.sum() - t[0] - (t[-1] if n % 2 == 0 else 0.0)) / np.log(2)

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "mask.npy"
        np.save(path, a.astype(np.uint8))
        out = subprocess.run(
            [args.umbra, "mi", str(path), "--theta", str(theta), "--w", str(w), "--j", str(j),
             "--repeat", str(args.repeat), "--json"],
            capture_output=True, text=True, check=True,
        )
        rust = json.loads(out.stdout)
    py_value = umbra.mi(a, theta=theta, w=w, j=j)["mi_bits"]
    np_value = numpy_formula()
    t_py = best(lambda: umbra.mi(a, theta=theta, w=w, j=j), args.repeat)
    t_np = best(numpy_formula, args.repeat)
    t_rust = rust["mi_seconds"]
    diff = abs(py_value - np_value) / abs(np_value)
    print(f"| {n} | {t_rust * 1e3:.2f} | {t_py * 1e3:.2f} | {t_np * 1e3:.2f} | {t_np / t_py:.2f} | {diff:.1e} |", flush=True)


if __name__ == "__main__":
    main()
