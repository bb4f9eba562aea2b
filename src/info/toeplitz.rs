//! Toeplitz (non-repeating) transfer matrices and the Szego / Avram-Parter theorem (thesis 3.14).
//!
//! A non-repeating mask of length `2n - 1` gives the `n x n` Toeplitz matrix
//! `T_ij = a[i - j + n - 1]` (`A = T / n`). Avram-Parter: for a *fixed* symbol
//! `a(f) = sum_k t_k e^{ikf}` with `sum |t_k| < inf` and continuous `F`,
//! `(1/n) sum_j F(s_j(T_n)) -> (1/2 pi) int_0^{2 pi} F(|a(f)|) df`.
//! Singular values come from nalgebra's SVD (backward stable: absolute error about
//! `n eps ||T||_2`); the limit integral from the two-rule quadrature wrapper.

use super::dense::{mi_dense_matrix, scene_covariance};
use super::model::Model;
use super::quad::{integrate, Integral};
use super::InfoError;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Largest `n` for the SVD path (an `n x n` SVD costs about `10 n^3` flops).
pub const MAX_SVD_N: usize = 4096;

/// The `n x n` Toeplitz matrix of a mask of length `2n - 1`: `T_ij = a[i - j + n - 1]`
/// (entry `a[n - 1]` on the diagonal; `A = T / n` in the model).
pub fn toeplitz_from_mask(a: &[f64]) -> Result<DMatrix<f64>, InfoError> {
    if a.len() % 2 == 0 || a.len() < 3 {
        return Err(InfoError::Size(format!(
            "a non-repeating mask has odd length 2n - 1 >= 3; got {}",
            a.len()
        )));
    }
    let n = a.len().div_ceil(2);
    check(n)?;
    Ok(DMatrix::from_fn(n, n, |i, j| a[i + n - 1 - j]))
}

/// The `n x n` Toeplitz matrix of a fixed symbol given by its coefficients `(k, t_k)`:
/// `T_ij = t_{i - j}` (coefficients with `|k| >= n` fall outside the matrix).
pub fn toeplitz_from_symbol(coeffs: &[(i64, f64)], n: usize) -> Result<DMatrix<f64>, InfoError> {
    check(n)?;
    let mut t = DMatrix::zeros(n, n);
    for &(k, c) in coeffs {
        for i in 0..n as i64 {
            let j = i - k;
            if (0..n as i64).contains(&j) {
                t[(i as usize, j as usize)] += c;
            }
        }
    }
    Ok(t)
}

fn check(n: usize) -> Result<(), InfoError> {
    if n > MAX_SVD_N {
        return Err(InfoError::Size(format!(
            "n = {n}: the SVD path needs {} MB and O(n^3) time; at most n = {MAX_SVD_N}",
            3 * n * n * 8 / 1_000_000
        )));
    }
    Ok(())
}

/// Singular values of `t` (nalgebra SVD), in no particular order.
pub fn singular_values(t: &DMatrix<f64>) -> Vec<f64> {
    t.clone().singular_values().iter().copied().collect()
}

/// `(1/n) sum_j F(s_j)`, the left side of (3.29).
pub fn szego_mean(sv: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    super::accurate_sum(sv.iter().map(|&s| f(s))) / sv.len() as f64
}

/// `|a(f)|` for the symbol with coefficients `(k, t_k)`.
pub fn symbol_abs(coeffs: &[(i64, f64)], f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for &(k, c) in coeffs {
        re += c * (k as f64 * f).cos();
        im += c * (k as f64 * f).sin();
    }
    re.hypot(im)
}

/// The right side of (3.29), `(1/2 pi) int_0^{2 pi} F(|a(f)|) df`, by the quadrature wrapper
/// (error: the two-rule difference, divided by `2 pi`).
pub fn parter_limit(coeffs: &[(i64, f64)], f: impl Fn(f64) -> f64, tol: f64) -> Result<Integral, InfoError> {
    let r = integrate(|x| f(symbol_abs(coeffs, x)), 0.0, 2.0 * PI, tol)?;
    Ok(Integral {
        value: r.value / (2.0 * PI),
        error: r.error / (2.0 * PI),
        evaluations: r.evaluations,
    })
}

/// The same mean by the periodic trapezoid rule on `m` points (FFT of the zero-padded
/// coefficients): exact for trigonometric polynomials of degree `< m`, and spectrally
/// accurate for smooth `F`; compare `m` and `2m` to bound its error. For symbols whose degree
/// grows with `n` (the thesis' mask families), where adaptive quadrature would need thousands
/// of oscillations resolved.
pub fn parter_trapezoid(coeffs: &[(i64, f64)], f: impl Fn(f64) -> f64, m: usize) -> f64 {
    use rustfft::{num_complex::Complex, FftPlanner};
    let mut buf = vec![Complex::new(0.0, 0.0); m];
    for &(k, c) in coeffs {
        buf[k.rem_euclid(m as i64) as usize] += Complex::new(c, 0.0);
    }
    FftPlanner::new().plan_fft_forward(m).process(&mut buf);
    super::accurate_sum(buf.iter().map(|z| f(z.norm()))) / m as f64
}

/// Thesis-convention MI (bits) of the non-repeating mask `a` of length `2n - 1`:
/// `log2 det(I + A Q A^T / sigma^2)` with `A = T / n`, `sigma^2 = (W + pJ)/n` and `p` the
/// mean of `a`. Dense Cholesky (relative error about `n eps cond`).
pub fn mi_toeplitz(a: &[f64], model: &Model) -> Result<f64, InfoError> {
    let t = toeplitz_from_mask(a)?;
    let n = t.nrows();
    let p = a.iter().sum::<f64>() / a.len() as f64;
    mi_dense_matrix(
        &(t / n as f64),
        &scene_covariance(model, n)?,
        model.noise.power(p) / n as f64,
    )
}

/// The same for an IID scene from singular values: `sum_j log2(1 + d s_j(T)^2 / (n (W + pJ)))`.
pub fn mi_toeplitz_svd(t: &DMatrix<f64>, p: f64, model: &Model) -> Result<f64, InfoError> {
    let n = t.nrows();
    let d = model.scene_spectrum(n)?;
    if d.iter().any(|&x| x != d[0]) {
        return Err(InfoError::Domain {
            name: "prior",
            value: f64::NAN,
            accepted: "IID for the SVD path (a correlated prior is not diagonalised by the SVD; use mi_toeplitz)",
        });
    }
    let denom = n as f64 * model.noise.power(p);
    Ok(singular_values(t)
        .iter()
        .map(|s| (d[0] * s * s / denom).ln_1p())
        .sum::<f64>()
        / std::f64::consts::LN_2)
}

/// The Toeplitz coefficients `(k, 1)` of a non-repeating box of `width` open cells starting at
/// offset 0 (thesis 3.14's wide pinhole; `A = T / n` has entries 0 or `1/n`).
pub fn box_coefficients(width: usize) -> Vec<(i64, f64)> {
    (0..width.max(1) as i64).map(|k| (k, 1.0)).collect()
}

/// The Toeplitz coefficients of a non-repeating random on-off mask of `2n - 1` cells, each
/// open with probability `p`, from stream `n` of the ChaCha8 generator seeded with `seed`.
pub fn random_coefficients(n: usize, p: f64, seed: u64) -> Vec<(i64, f64)> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(n as u64);
    (-(n as i64) + 1..n as i64)
        .filter(|_| rng.random::<f64>() < p)
        .map(|k| (k, 1.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::info::model::{Noise, Normalisation, Prior};

    #[test]
    fn svd_mi_equals_fft_mi_for_circulants() {
        // A circulant is the Toeplitz matrix of its periodic extension.
        let model = Model::new(50.0, Noise::new(1.0, 0.5).unwrap(), Prior::Iid, Normalisation::PerPixel).unwrap();
        let c = crate::families::Family::PaleyZero.construct(43).unwrap().seq;
        let n = c.len();
        let row: Vec<f64> = c.iter().map(|&x| x as f64).collect();
        let ext: Vec<f64> = (0..2 * n - 1).map(|i| row[(2 * n - 1 - i) % n]).collect();
        let t = toeplitz_from_mask(&ext).unwrap();
        let dense_c = crate::info::dense::transfer_matrix(&row) * n as f64;
        assert!(
            (&t - &dense_c).abs().max() < 1e-12,
            "the periodic extension is the circulant"
        );
        let fft = crate::info::mi::mi_circulant(&row, &model).unwrap().mi_bits;
        let svd = mi_toeplitz_svd(&t, row.iter().sum::<f64>() / n as f64, &model).unwrap();
        assert!((fft - svd).abs() < 1e-9 * fft, "{fft} vs {svd}");
    }

    #[test]
    fn parter_limit_matches_closed_form() {
        // Symbol 1 - rho e^{if}: |a|^2 = 1 + rho^2 - 2 rho cos f, and
        // (1/2pi) int ln(A - B cos f) = ln((A + sqrt(A^2 - B^2)) / 2).
        for (rho, g) in [(0.5, 3.0), (0.9, 100.0), (0.99, 1e4)] {
            let co = [(0, 1.0), (1, -rho)];
            let f = |s: f64| (g * s * s).ln_1p();
            let (a, b) = (1.0 + g * (1.0 + rho * rho), 2.0 * g * rho);
            let exact = ((a + (a * a - b * b).sqrt()) / 2.0).ln();
            let q = parter_limit(&co, f, 1e-12).unwrap();
            assert!((q.value - exact).abs() < 1e-10 && q.error < 1e-6, "{q:?} vs {exact}");
            let tr = parter_trapezoid(&co, f, 4096);
            assert!((tr - exact).abs() < 1e-9, "{tr} vs {exact}");
        }
    }

    #[test]
    fn bad_shapes_are_refused() {
        assert!(toeplitz_from_mask(&[1.0, 0.0]).is_err());
        assert!(toeplitz_from_symbol(&[(0, 1.0)], MAX_SVD_N + 1).is_err());
    }
}
