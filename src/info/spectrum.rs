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
