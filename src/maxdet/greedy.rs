//! Greedy bit-flip search and random rows for binary circulant determinants
//! (thesis 3.3, Fig 3-4).
//!
//! Greedy, as the thesis describes it: pick a bit uniformly at random; flip it if
//! that increases `|det circ(a)|`; stop after `3n` consecutive checks without an
//! improvement. "Increases" is decided on `ln |det|` in floating point (the
//! spectrum is updated in O(n) per check) with a relative margin of 1e-9, so a
//! flip between two rows of exactly equal determinant is never taken; this is a
//! heuristic, and every value it reports is recomputed exactly.

use super::result::{exact_p, objectives};
use crate::exact::det::{CirculantDet, Multimodular};
use num_bigint::BigInt;
use num_traits::Signed;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Spectrum {
    n: usize,
    cos: Vec<f64>,
    sin: Vec<f64>,
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Spectrum {
    fn new(row: &[u8]) -> Self {
        let n = row.len();
        let (sin, cos): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|m| (2.0 * std::f64::consts::PI * m as f64 / n as f64).sin_cos())
            .unzip();
        let mut s = Spectrum {
            n,
            cos,
            sin,
            re: vec![0.0; n],
            im: vec![0.0; n],
        };
        s.reset(row);
        s
    }

    fn reset(&mut self, row: &[u8]) {
        let n = self.n;
        for j in 0..n {
            let (mut r, mut i) = (0.0, 0.0);
            for (t, &b) in row.iter().enumerate() {
                if b == 1 {
                    let m = (t * j) % n;
                    r += self.cos[m];
                    i += self.sin[m];
                }
            }
            self.re[j] = r;
            self.im[j] = i;
        }
    }

    /// `ln |det|` after flipping bit `t` (to value `new_bit`), without applying it.
    fn ln_det_flipped(&self, t: usize, new_bit: u8) -> f64 {
        let sign = if new_bit == 1 { 1.0 } else { -1.0 };
        let mut acc = 0.0;
        for j in 0..self.n {
            let m = (t * j) % self.n;
            let (r, i) = (self.re[j] + sign * self.cos[m], self.im[j] + sign * self.sin[m]);
            acc += 0.5 * (r * r + i * i).ln();
        }
        acc
    }

    fn ln_det(&self) -> f64 {
        (0..self.n)
            .map(|j| 0.5 * (self.re[j] * self.re[j] + self.im[j] * self.im[j]).ln())
            .sum()
    }
}

/// What one greedy run did: the local optimum reached, the flips taken (its steps) and the
/// flipped determinants it evaluated (each `O(n)` from the running DFT; the run ends after `3n`
/// evaluations in a row fail to improve).
#[derive(Debug, Clone, PartialEq)]
pub struct GreedyRun {
    /// The local optimum.
    pub row: Vec<u8>,
    /// Improving flips taken.
    pub flips: usize,
    /// Flipped determinants evaluated.
    pub evaluations: usize,
}

/// One greedy run from `start`; returns the local optimum reached and the number of flips.
pub fn greedy_from(start: Vec<u8>, rng: &mut ChaCha8Rng) -> (Vec<u8>, usize) {
    let r = greedy_run(start, rng);
    (r.row, r.flips)
}

/// One greedy run from `start` (thesis 3.3: flip a random cell, keep it if `|det|` grows, stop
/// after `3n` failures in a row), with its counts.
pub fn greedy_run(start: Vec<u8>, rng: &mut ChaCha8Rng) -> GreedyRun {
    let n = start.len();
    let mut row = start;
    let mut spec = Spectrum::new(&row);
    let mut cur = spec.ln_det();
    let (mut fails, mut flips, mut evaluations) = (0usize, 0usize, 0usize);
    while fails < 3 * n {
        let t = rng.random_range(0..n);
        let nb = 1 - row[t];
        let cand = spec.ln_det_flipped(t, nb);
        let improves = if cur.is_finite() {
            cand > cur + 1e-9 * cur.abs().max(1.0)
        } else {
            cand.is_finite()
        };
        if improves {
            row[t] = nb;
            spec.reset(&row);
            cur = spec.ln_det();
            flips += 1;
            fails = 0;
        } else {
            fails += 1;
        }
        evaluations += 1;
    }
    GreedyRun {
        row,
        flips,
        evaluations,
    }
}

/// The mean counts of `runs` greedy runs from uniformly random rows of length `n` (thesis 3.3:
/// "greedy searches empirically take linear steps and quadratic time").
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GreedyCost {
    /// Row length.
    pub n: usize,
    /// Runs averaged.
    pub runs: usize,
    /// Mean improving flips per run (its steps).
    pub mean_flips: f64,
    /// Mean flipped determinants evaluated per run (each `O(n)`).
    pub mean_evaluations: f64,
}

/// Measure [`GreedyCost`] at `n` over `runs` seeded runs (in parallel; the same numbers for the
/// same seed).
pub fn greedy_cost(n: usize, runs: usize, seed: u64) -> GreedyCost {
    use rayon::prelude::*;
    let counts: Vec<(usize, usize)> = (0..runs)
        .into_par_iter()
        .map(|r| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (n as u64) << 24 ^ r as u64);
            let start = random_row(n, &mut rng);
            let g = greedy_run(start, &mut rng);
            (g.flips, g.evaluations)
        })
        .collect();
    let mean = |f: &dyn Fn(&(usize, usize)) -> usize| counts.iter().map(f).sum::<usize>() as f64 / runs.max(1) as f64;
    GreedyCost {
        n,
        runs,
        mean_flips: mean(&|c| c.0),
        mean_evaluations: mean(&|c| c.1),
    }
}

/// A uniformly random 0/1 row.
pub fn random_row(n: usize, rng: &mut ChaCha8Rng) -> Vec<u8> {
    (0..n).map(|_| rng.random_range(0..2u8)).collect()
}

/// One greedy run from a uniformly random row.
pub fn greedy(n: usize, rng: &mut ChaCha8Rng) -> Vec<u8> {
    let start = random_row(n, rng);
    greedy_from(start, rng).0
}

/// Exact `|det circ(row)|` of a non-empty 0/1 row (multimodular; it fails only for an empty
/// row or one beyond its size limit, and then this panics rather than return a wrong zero).
pub fn exact_abs_det(row: &[u8]) -> Result<BigInt, crate::exact::det::DetError> {
    Multimodular
        .det(&row.iter().map(|&b| b as i64).collect::<Vec<_>>())
        .map(|d| d.abs())
}

/// Exact lower bounds for the {0,1} and {+-1} maxima from `2n` seeded greedy runs
/// (values actually attained by rows, so valid lower bounds).
pub fn lower_bounds(n: usize, seed: u64) -> (BigInt, BigInt) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (n as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let (mut b01, mut bpm) = (BigInt::from(0), BigInt::from(0));
    for _ in 0..2 * n {
        let row = greedy(n, &mut rng);
        let k = row.iter().filter(|&&b| b == 1).count();
        // A failed determinant contributes nothing: 0 is always a valid lower bound.
        let p = exact_p(&row).unwrap_or_default();
        // (n - min(k, n-k)) P is the better of the row and its complement.
        let (v01, vpm) = objectives(n, k.min(n - k), &p);
        b01 = b01.max(v01);
        bpm = bpm.max(vpm);
    }
    (b01, bpm)
}

#[cfg(test)]
mod tests {

    // A run ends after 3n failures in a row, so it evaluates at least 3n flips beyond its
    // improving ones; the same seed gives the same means.
    #[test]
    fn greedy_cost_counts_flips_and_evaluations() {
        let a = greedy_cost(20, 8, 3);
        assert_eq!(a, greedy_cost(20, 8, 3));
        assert!(a.mean_evaluations >= 60.0 + a.mean_flips, "{a:?}");
        assert!(a.mean_flips >= 1.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let r = greedy_run(vec![0; 12], &mut rng);
        // From the all-zero row (det 0) the first improving flip is the first evaluation.
        assert!(r.flips >= 1 && r.evaluations >= 36 + r.flips);
        assert_eq!(greedy_from(vec![0; 12], &mut ChaCha8Rng::seed_from_u64(1)).0, r.row);
    }
    use super::*;

    #[test]
    fn greedy_ends_at_a_local_optimum() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [7usize, 12, 19] {
            let row = greedy(n, &mut rng);
            let d = exact_abs_det(&row).unwrap();
            for t in 0..n {
                let mut r = row.clone();
                r[t] ^= 1;
                assert!(exact_abs_det(&r).unwrap() <= d, "n={n}: flipping bit {t} improves");
            }
        }
    }
}
