#!/usr/bin/env python3
"""Exact circulant determinants: umbra (multimodular) against FLINT's general
exact determinant (python-flint, fmpz_mat.det), on Paley circulants (quadratic
residues plus 0) of prime order n = 3 mod 4, in one run on this machine.

Run: pip install python-flint && cargo build --release && python3 benches/flint_compare.py
Prints a Markdown table for docs/performance.md. Both sides must agree exactly.
"""
import json
import subprocess
import sys
import time

import flint

UMBRA = "target/release/umbra"


def paley_zero(p):
    return [1 if i == 0 or pow(i, (p - 1) // 2, p) == 1 else 0 for i in range(p)]


def umbra_det(n):
    out = subprocess.run(
        [UMBRA, "det", "--family", "paley-zero", "--n", str(n), "--method", "multimodular", "--json", "--full"],
        check=True, capture_output=True, text=True,
    ).stdout
    d = json.loads(out)
    return int(d["det"]["value"]), d["seconds"]


def flint_det(n):
    a = paley_zero(n)
    m = flint.fmpz_mat([[a[(j - i) % n] for j in range(n)] for i in range(n)])
    t = time.perf_counter()
    d = m.det()
    return int(d), time.perf_counter() - t


def main():
    sizes = [int(x) for x in sys.argv[1:]] or [103, 199, 499, 1019, 2003]
    print("| n | umbra multimodular (s) | FLINT fmpz_mat.det (s) | FLINT / umbra | equal |")
    print("|---|---|---|---|---|")
    for n in sizes:
        du, tu = umbra_det(n)
        df, tf = flint_det(n)
        print(f"| {n} | {tu:.4f} | {tf:.4f} | {tf / tu:.1f} | {du == df} |", flush=True)


if __name__ == "__main__":
    main()
