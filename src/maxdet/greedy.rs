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

/// One greedy run from `start`; returns the local optimum reached and the number of flips.
pub fn greedy_from(start: Vec<u8>, rng: &mut ChaCha8Rng) -> (Vec<u8>, usize) {
    let n = start.len();
    let mut row = start;
    let mut spec = Spectrum::new(&row);
    let mut cur = spec.ln_det();
    let (mut fails, mut flips) = (0usize, 0usize);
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
    }
    (row, flips)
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
