//! Grey (non-binary) circulants of maximal determinant (thesis 3.7.3): maximise
//! `ln |det C(a)| = sum_k ln |a_hat_k|` over `a in [0, 1]^n` by coordinate ascent.
//!
//! Unlike a general matrix, whose determinant is affine in each entry (so its maximum over a
//! box sits at a vertex), a circulant's determinant has degree `n` in each `a_j`, so interior
//! maxima can exist. Each coordinate step maximises exactly along that coordinate on a grid of
//! 201 points refined by golden section (to about `1e-10` in `a_j`); restarts from random grey
//! rows and from the best binary row. A numerical search: a local optimum, not a proof.

use super::SearchError;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex;
use serde::Serialize;
use std::f64::consts::PI;

/// The best grey row found.
#[derive(Debug, Clone, Serialize)]
pub struct GreyOptimum {
    /// First row, entries in `[0, 1]`.
    pub row: Vec<f64>,
    /// `ln |det C(row)|`.
    pub ln_det: f64,
    /// `ln |det|` of the best binary row (exhaustive over `2^n` rows).
    pub binary_ln_det: f64,
    /// Entries farther than `1e-6` from both 0 and 1.
    pub non_binary: usize,
}

fn spectrum(a: &[f64]) -> Vec<Complex<f64>> {
    crate::info::spectrum::dft(a)
}

fn ln_det(s: &[Complex<f64>]) -> f64 {
    s.iter().map(|z| z.norm().ln()).sum()
}

/// Coordinate ascent from `a`; returns the improved row and its `ln |det|`.
fn ascend(mut a: Vec<f64>) -> (Vec<f64>, f64) {
    let n = a.len();
    let w: Vec<Vec<Complex<f64>>> = (0..n)
        .map(|j| {
            (0..n)
                .map(|k| Complex::from_polar(1.0, -2.0 * PI * (j * k % n) as f64 / n as f64))
                .collect()
        })
        .collect();
    let mut s = spectrum(&a);
    let mut cur = ln_det(&s);
    for _sweep in 0..200 {
        let before = cur;
        for j in 0..n {
            let base: Vec<Complex<f64>> = (0..n).map(|k| s[k] - w[j][k] * a[j]).collect();
            let f = |x: f64| (0..n).map(|k| (base[k] + w[j][k] * x).norm().ln()).sum::<f64>();
            let mut best = (a[j], f(a[j]));
            for i in 0..=200 {
                let x = i as f64 / 200.0;
                let v = f(x);
                if v > best.1 {
                    best = (x, v);
                }
            }
            let x = crate::stats::golden_max(
                |x| Ok::<f64, std::convert::Infallible>(f(x)),
                (best.0 - 0.005).max(0.0),
                (best.0 + 0.005).min(1.0),
                50,
            )
            .unwrap_or(best.0);
            let x = if f(x) > best.1 { x } else { best.0 };
            if f(x) >= cur {
                a[j] = x;
                for k in 0..n {
                    s[k] = base[k] + w[j][k] * x;
                }
                cur = ln_det(&s);
            }
        }
        if cur - before <= 1e-13 * cur.abs().max(1.0) {
            break;
        }
    }
    (a, cur)
}

/// The grey maximum at length `2 <= n <= 20` over `restarts` random starts plus the best
/// binary row, with the binary maximum for comparison.
pub fn grey_optimum(n: usize, restarts: usize, seed: u64) -> Result<GreyOptimum, SearchError> {
    if !(2..=20).contains(&n) {
        return Err(SearchError::BadN {
            n,
            reason: ": the grey search runs for 2 <= n <= 20 (it scans all 2^n binary rows)".into(),
        });
    }
    let mut best_bin = (vec![0.0; n], f64::NEG_INFINITY);
    for m in 1u32..(1 << n) {
        let a: Vec<f64> = (0..n).map(|j| ((m >> j) & 1) as f64).collect();
        let v = ln_det(&spectrum(&a));
        if v > best_bin.1 + 1e-9 {
            best_bin = (a, v);
        }
    }
    let mut best = ascend(best_bin.0.clone());
    for r in 0..restarts {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(r as u64 + 1);
        let start: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
        let c = ascend(start);
        if c.1 > best.1 {
            best = c;
        }
    }
    // Snap entries to 0 or 1 where that loses nothing (flat directions, as at n = 5).
    for j in 0..n {
        if best.0[j] > 1e-6 && best.0[j] < 1.0 - 1e-6 {
            for v in [0.0, 1.0] {
                let mut t = best.0.clone();
                t[j] = v;
                let l = ln_det(&spectrum(&t));
                if l >= best.1 - 1e-12 * best.1.abs().max(1.0) {
                    best = (t, l.max(best.1));
                    break;
                }
            }
        }
    }
    let non_binary = best.0.iter().filter(|&&x| x > 1e-6 && x < 1.0 - 1e-6).count();
    Ok(GreyOptimum {
        row: best.0,
        ln_det: best.1,
        binary_ln_det: best_bin.1,
        non_binary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_search_never_loses_to_binary_and_finds_the_hadamard_rows() {
        for n in [3usize, 7] {
            let g = grey_optimum(n, 4, 1).unwrap();
            assert!(g.ln_det >= g.binary_ln_det - 1e-12);
            // At n = 3 and 7 the binary optimum attains the {0,1} Hadamard bound, which bounds
            // every [0,1] matrix too: no grey row can do better.
            let bound = (n as f64 + 1.0).ln() * (n as f64 + 1.0) / 2.0 - n as f64 * 2f64.ln();
            assert!(
                (g.binary_ln_det - bound).abs() < 1e-9 && g.ln_det <= bound + 1e-9,
                "{g:?}"
            );
        }
        assert!(grey_optimum(1, 1, 1).is_err() && grey_optimum(21, 1, 1).is_err());
    }
}
