#!/usr/bin/env python3
"""Exact circulant determinants: umbra (multimodular) against FLINT (python-flint), in one run
on this machine, for Paley rows (quadratic residues plus 0, prime n = 3 mod 4) and seeded random
0/1 rows (where no closed form exists).

FLINT's peer is the resultant a mathematician would run, det circ(a) = +-Res(a(x), x^n - 1)
(fmpz_poly.resultant, multimodular inside FLINT); its general matrix determinant
(fmpz_mat.det) is timed too, up to n = 499 by default, for reference. Both sides are timed as library
calls: umbra's figure is the determinant call's own time inside `umbra det` (its JSON
"seconds", a fresh process, thread-pool start included), FLINT's the call in this interpreter.
Each figure is the median of --reps calls. Every pair must agree exactly, sign included:
Res(a, x^n - 1) = (-1)^(n deg a) det circ(a).

Run: pip install python-flint && cargo build --release && python3 benches/flint_compare.py
Prints a Markdown table for docs/performance.md.
"""
import argparse
import json
import random
import statistics
import subprocess
import sys
import time

import flint

UMBRA = "target/release/umbra"
sys.set_int_max_str_digits(0)


def paley_zero(p):
    return [1 if i == 0 or pow(i, (p - 1) // 2, p) == 1 else 0 for i in range(p)]


def random_row(n, seed):
    rng = random.Random(seed)
    return [rng.randint(0, 1) for _ in range(n)]


def umbra_det(row):
    out = subprocess.run(
        [UMBRA, "det", "--row", ",".join(map(str, row)), "--method", "multimodular", "--json", "--full"],
        check=True, capture_output=True, text=True,
    ).stdout
    d = json.loads(out)
    return int(d["det"]["value"]), d["seconds"]


def flint_resultant(row):
    n = len(row)
    a = flint.fmpz_poly(row)
    x_n = flint.fmpz_poly([-1] + [0] * (n - 1) + [1])
    t = time.perf_counter()
    r = a.resultant(x_n)
    secs = time.perf_counter() - t
    sign = -1 if (n * a.degree()) % 2 else 1
    return sign * int(r), secs


def flint_matrix(row):
    n = len(row)
    m = flint.fmpz_mat([[row[(j - i) % n] for j in range(n)] for i in range(n)])
    t = time.perf_counter()
    d = m.det()
    return int(d), time.perf_counter() - t


def median_of(f, row, reps):
    values, times = set(), []
    for _ in range(reps):
        v, t = f(row)
        values.add(v)
        times.append(t)
    assert len(values) == 1, "a method gave two different values"
    return values.pop(), statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sizes", nargs="*", type=int, default=[101, 499, 1019, 2003, 4001, 10007])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--matrix-up-to", type=int, default=499)
    args = ap.parse_args()
    print("| n | row | umbra multimodular (s) | FLINT resultant (s) | resultant / umbra | FLINT fmpz_mat.det (s) | equal |")
    print("|---|---|---|---|---|---|---|")
    for n in args.sizes:
        for kind, row in (("Paley", paley_zero(n)), ("random (seed 1)", random_row(n, 1))):
            du, tu = median_of(umbra_det, row, args.reps)
            dr, tr = median_of(flint_resultant, row, args.reps)
            equal = du == dr
            tm = "-"
            if n <= args.matrix_up_to:
                dm, t = median_of(flint_matrix, row, 1)
                equal = equal and dm == du
                tm = f"{t:.4f}"
            print(f"| {n} | {kind} | {tu:.4f} | {tr:.4f} | {tr / tu:.1f} | {tm} | {equal} |", flush=True)
            if not equal:
                sys.exit(f"disagreement at n = {n} ({kind})")


if __name__ == "__main__":
    main()
