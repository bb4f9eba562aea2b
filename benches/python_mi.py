"""MI of a 2^20-cell mask three ways, side by side in one run (docs/performance.md):

1. the Rust library call (`umbra mi FILE --repeat R --json` reports `mi_seconds`, the best of R
   calls of the library function inside the command, the mask already read);
2. the Python package, `umbra.mi(a, theta)` on a float64 numpy array (best of R);
3. the numpy formula a numpy user would write (best of R):
   np.sum(np.log1p(theta * abs(np.fft.fft(a))**2 / (n * (w + p j)))) / np.log(2).

Run from the repository root after `cargo build --release` and `pip install ./python`:
    python benches/python_mi.py [--n 1048576] [--repeat 15]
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
    ap.add_argument("--n", type=int, default=1 << 20)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--umbra", default=str(Path("target/release/umbra")))
    args = ap.parse_args()
    n, theta, w, j = args.n, 100.0, 1.0, 1.0
    rng = np.random.default_rng(7)
    a = (rng.random(n) < 0.5).astype(np.float64)
    p = a.mean()

    def numpy_formula():
        return np.sum(np.log1p(theta * np.abs(np.fft.fft(a)) ** 2 / (n * (w + p * j)))) / np.log(2)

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
    print(f"n = {n}, best of {args.repeat}")
    print(f"Rust library call      {t_rust * 1e3:9.2f} ms   MI {rust['mi_bits']:.10f}")
    print(f"umbra.mi from Python   {t_py * 1e3:9.2f} ms   MI {py_value:.10f}   ratio to Rust {t_py / t_rust:.3f}")
    print(f"numpy formula          {t_np * 1e3:9.2f} ms   MI {np_value:.10f}   umbra.mi is {t_np / t_py:.2f}x faster")
    print(f"|umbra - numpy| / MI = {abs(py_value - np_value) / abs(np_value):.1e}")


if __name__ == "__main__":
    main()
