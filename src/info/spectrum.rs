//! Floating-point spectra of masks by FFT (rustfft).
//!
//! `a_hat_k = sum_j a_j exp(-2 pi i j k / n)`: the **unnormalised** DFT (eigenvalues
//! of `C(a)`; those of `A = C(a)/n` are `a_hat_k / n`). Accuracy: each magnitude is
//! within about `1e-16 * sqrt(sum a_j^2) * log2 n` absolutely (FFT rounding).

use rustfft::num_complex::Complex64;

/// `|a_hat_k|` for `k = 0..n-1` (unnormalised DFT).
pub fn dft_magnitudes(a: &[f64]) -> Vec<f64> {
    dft(a).iter().map(|c| c.norm()).collect()
}

/// `a_hat_k` for `k = 0..n-1` (unnormalised DFT).
pub fn dft(a: &[f64]) -> Vec<Complex64> {
    let mut buf = crate::fft::complex(a);
    crate::fft::forward(&mut buf);
    buf
}

/// The covariance spectrum at `n = N / s` of a scene of `N` pixels with spectrum `fine`
/// (`d_0..d_(N-1)`, unnormalised DFT of the covariance's first row) after averaging each run of
/// `s` pixels into one (thesis 1.4.2: coarse-graining a fine scene):
/// `d_c(k) = (1/s) sum_(a < s) d_N(k + a n) |H(k + a n)|^2`, `H(v) = (1/s) sum_(t < s)
/// e^(2 pi i v t / N)` (the box filter, folded by the decimation). Exact up to rounding: the
/// same as the DFT of the first row of `B Q B^T` for the `n x N` averaging matrix `B`
/// (the test computes it that way).
pub fn coarse_grained(fine: &[f64], s: usize) -> Result<Vec<f64>, crate::info::InfoError> {
    let big = fine.len();
    if s == 0 || big % s != 0 || big / s < 2 {
        return Err(crate::info::InfoError::Size(format!(
            "coarse-graining {big} pixels by {s} needs s to divide it with at least 2 pixels left"
        )));
    }
    let n = big / s;
    let h2 = |v: usize| -> f64 {
        if v % big == 0 {
            return 1.0;
        }
        let x = std::f64::consts::PI * v as f64 / big as f64;
        let r = (s as f64 * x).sin() / (s as f64 * x.sin());
        r * r
    };
    Ok((0..n)
        .map(|k| (0..s).map(|a| fine[k + a * n] * h2(k + a * n)).sum::<f64>() / s as f64)
        .collect())
}

#[cfg(test)]
mod coarse_tests {
    use super::*;

    // Against the covariance matrix itself: Q_N circulant from the spectrum (inverse DFT of a
    // real symmetric spectrum), B averaging runs of s pixels, the DFT of B Q B^T's first row.
    #[test]
    fn coarse_graining_matches_the_averaged_covariance() {
        let (big, s) = (24usize, 3usize);
        let n = big / s;
        let fine: Vec<f64> = (0..big)
            .map(|k| 0.3f64.powf(2.0 * k.min(big - k) as f64 / big as f64))
            .collect();
        let q: Vec<f64> = (0..big)
            .map(|l| {
                (0..big)
                    .map(|v| fine[v] * (2.0 * std::f64::consts::PI * (v * l) as f64 / big as f64).cos())
                    .sum::<f64>()
                    / big as f64
            })
            .collect();
        let c0: Vec<f64> = (0..n)
            .map(|m| {
                let mut acc = 0.0;
                for t in 0..s {
                    for u in 0..s {
                        acc += q[(m * s + u + big - t) % big];
                    }
                }
                acc / (s * s) as f64
            })
            .collect();
        let direct: Vec<f64> = (0..n)
            .map(|k| {
                (0..n)
                    .map(|m| c0[m] * (2.0 * std::f64::consts::PI * (k * m) as f64 / n as f64).cos())
                    .sum()
            })
            .collect();
        let formula = coarse_grained(&fine, s).unwrap();
        for k in 0..n {
            assert!(
                (direct[k] - formula[k]).abs() < 1e-12,
                "k = {k}: {} against {}",
                direct[k],
                formula[k]
            );
        }
        assert!(coarse_grained(&fine, 5).is_err() && coarse_grained(&fine, 24).is_err());
    }
}
