//! Apertures that redirect light instead of absorbing it (thesis 3.7.5 "Redirection techniques",
//! lines 2505-2530, and 3.21, lines 4016-4027): the transfer matrix is left-stochastic
//! (nonnegative, each column summing to 1) and the lens is the identity.
//!
//! MI `I(A) = log2 det(I + gamma A Q A^T)` with the scene covariance `Q = F* diag(d) F`
//! (`d` the prior's spectrum, per-pixel convention) and `gamma = theta / W`.
//!
//! - Circulant `A`: every eigenvalue has `|lambda_k| <= 1` (a column sum bounds it), and the MI
//!   `sum_k log2(1 + gamma |lambda_k|^2 d_k)` increases in each `|lambda_k|`, so the lens
//!   (`|lambda_k| = 1`) is optimal for every prior and SNR.
//! - General `A`: `tr(A Q A^T)` can exceed `tr Q` when `Q` has positive correlations and `A`
//!   merges correlated pixels ([`binning`]), so at low SNR, where `I ~ gamma tr(A Q A^T) / ln 2`,
//!   such an aperture beats the lens; at high SNR its rank deficiency loses. [`merge_crossover`]
//!   finds the SNR where the two are equal.

use super::InfoError;
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `log2 det(I + gamma A Q A^T)` by Cholesky (accuracy as `info::dense`).
pub fn mi(a: &DMatrix<f64>, q: &DMatrix<f64>, gamma: f64) -> Result<f64, InfoError> {
    super::dense::mi_dense_matrix(a, q, 1.0 / gamma)
}

/// The left-stochastic aperture that sends each block of `b` adjacent scene pixels
/// `{kb, ..., kb + b - 1}` to observation pixel `kb` (a lens that bins; the last block may be
/// shorter). Each column has a single 1, so the matrix is left-stochastic; `b = 1` is the lens.
pub fn binning(n: usize, b: usize) -> Result<DMatrix<f64>, InfoError> {
    if b == 0 || b > n {
        return Err(InfoError::Size(format!("a bin of {b} pixels: accepted 1..={n}")));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| u8::from((j / b) * b == i) as f64))
}

/// A random circulant left-stochastic matrix: first column of independent exponential
/// weights normalised to sum 1 (so every column sums to 1).
pub fn random_circulant_stochastic(n: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
    let w: Vec<f64> = (0..n).map(|_| -(1.0 - rng.random::<f64>()).ln()).collect();
    let s: f64 = w.iter().sum();
    DMatrix::from_fn(n, n, |i, j| w[(i + n - j) % n] / s)
}

/// The largest `I(A) - I(lens)` over `samples` random circulant left-stochastic `A` (seeded),
/// with the lens's MI.
pub fn circulant_margin(q: &DMatrix<f64>, gamma: f64, samples: usize, seed: u64) -> Result<(f64, f64), InfoError> {
    let n = q.nrows();
    let lens = mi(&DMatrix::identity(n, n), q, gamma)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut best = f64::NEG_INFINITY;
    for _ in 0..samples {
        best = best.max(mi(&random_circulant_stochastic(n, &mut rng), q, gamma)? - lens);
    }
    Ok((best, lens))
}

/// The SNR `gamma*` at which the binning aperture of `b` pixels and the lens have equal MI,
/// found by bisection in `log gamma` on `[lo, hi]` (60 halvings, so `gamma*` to a relative
/// `(hi/lo)^(2^-60)`); `None` when the difference does not change sign on the bracket (the lens
/// wins, or loses, throughout).
pub fn merge_crossover(q: &DMatrix<f64>, b: usize, lo: f64, hi: f64) -> Result<Option<f64>, InfoError> {
    let n = q.nrows();
    let (lens, bin) = (DMatrix::identity(n, n), binning(n, b)?);
    crate::stats::log_bisect(|g: f64| Ok(mi(&bin, q, g)? - mi(&lens, q, g)?), lo, hi, 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decay(n: usize, beta: f64) -> DMatrix<f64> {
        let p = crate::info::model::Prior::exp_decay(
            beta,
            crate::info::model::DecayExponent::TwoKOverN,
            crate::info::model::DecayNormaliser::One,
        )
        .unwrap();
        crate::info::dense::circulant_from_spectrum(&p.spectrum(n).unwrap())
    }

    #[test]
    fn binning_is_left_stochastic_and_b1_is_the_lens() {
        let b = binning(7, 3).unwrap();
        for j in 0..7 {
            assert_eq!(b.column(j).sum(), 1.0);
        }
        assert_eq!(binning(5, 1).unwrap(), DMatrix::identity(5, 5));
        assert!(binning(5, 0).is_err() && binning(5, 6).is_err());
    }

    #[test]
    fn two_pixels_merged_beat_the_lens_below_the_closed_form_crossover() {
        // n = 2, Q = [[1, r], [r, 1]]: lens (1 + g(1+r))(1 + g(1-r)), merge 1 + 2g(1+r): equal at
        // g* = 2r / (1 - r^2).
        let r = 0.6;
        let q = DMatrix::from_row_slice(2, 2, &[1.0, r, r, 1.0]);
        let g = merge_crossover(&q, 2, 1e-6, 1e6).unwrap().unwrap();
        assert!((g - 2.0 * r / (1.0 - r * r)).abs() < 1e-9 * g, "{g}");
        // IID: the lens wins at every SNR.
        assert_eq!(merge_crossover(&DMatrix::identity(8, 8), 2, 1e-6, 1e6).unwrap(), None);
    }

    #[test]
    fn no_circulant_redirection_beats_the_lens() {
        let q = decay(16, 0.1);
        for g in [1e-2, 1.0, 1e3] {
            let (margin, _) = circulant_margin(&q, g, 30, 4).unwrap();
            assert!(margin < 0.0, "{g}: {margin}");
        }
    }
}
