//! The same MI and MSE from dense matrices (nalgebra), as an independent check of
//! the FFT path: `log2 det(I + A Q A^T / sigma^2)` by Cholesky, and the LMMSE error
//! `tr(Q - Q A^T (A Q A^T + sigma_t^2 I)^-1 A Q)` with `sigma_t^2 = (W + pJ)/(n t)`.
//! Accuracy: Cholesky is backward stable, so each eigenvalue of `I + A Q A^T / sigma^2` carries
//! an absolute error of about `n eps lambda_max`; the MI's absolute error is then at most about
//! `n eps max_k s_k / ln 2` bits. For ill-conditioned systems (huge SNR, nearly singular masks)
//! the FFT path, which is diagonal, is the accurate one.

use super::mi::check_mask;
use super::model::Model;
use super::InfoError;
use nalgebra::DMatrix;

/// Largest `n` for the dense path (memory and `O(n^3)` time).
pub const MAX_DENSE_N: usize = 4000;

/// The scene covariance `Q = F* D F` (real, circulant) for the model.
pub fn scene_covariance(model: &Model, n: usize) -> Result<DMatrix<f64>, InfoError> {
    Ok(circulant_from_spectrum(&model.scene_spectrum(n)?))
}

/// The real symmetric circulant `F* diag(d) F` with eigenvalues `d` (symmetric, `d_k = d_(n-k)`):
/// first column `c_m = (1/n) sum_k d_k cos(2 pi k m / n)`. O(n^2); entries exact to about
/// `n eps max d`.
pub fn circulant_from_spectrum(d: &[f64]) -> DMatrix<f64> {
    let n = d.len();
    let col: Vec<f64> = (0..n)
        .map(|m| {
            d.iter()
                .enumerate()
                .map(|(k, dk)| dk * (2.0 * std::f64::consts::PI * (k * m % n) as f64 / n as f64).cos())
                .sum::<f64>()
                / n as f64
        })
        .collect();
    DMatrix::from_fn(n, n, |i, j| col[(i + n - j) % n])
}

/// `A = C(a)/n` with `C[i][j] = a[(j - i) mod n]`.
pub fn transfer_matrix(a: &[f64]) -> DMatrix<f64> {
    let n = a.len();
    DMatrix::from_fn(n, n, |i, j| a[(j + n - i) % n] / n as f64)
}

fn check_size(n: usize) -> Result<(), InfoError> {
    if n > MAX_DENSE_N {
        return Err(InfoError::Size(format!(
            "n = {n}: the dense path needs {} MB; at most n = {MAX_DENSE_N}",
            3 * n * n * 8 / 1_000_000
        )));
    }
    Ok(())
}

/// Thesis-convention MI (bits) of a general transfer matrix `A` with covariance `Q` and noise `sigma2`.
pub fn mi_dense_matrix(a: &DMatrix<f64>, q: &DMatrix<f64>, sigma2: f64) -> Result<f64, InfoError> {
    let n = a.nrows();
    let m = DMatrix::identity(n, n) + a * q * a.transpose() / sigma2;
    let chol = nalgebra::Cholesky::new(m).ok_or_else(|| {
        InfoError::Accuracy("I + A Q A^T / sigma^2 is not positive definite to working precision".into())
    })?;
    Ok(2.0 * chol.l().diagonal().iter().map(|x| x.ln()).sum::<f64>() / std::f64::consts::LN_2)
}

/// Thesis-convention MI (bits) of the circulant mask by the dense path.
pub fn mi_dense(a: &[f64], model: &Model) -> Result<f64, InfoError> {
    let p = check_mask(a)?;
    check_size(a.len())?;
    let n = a.len();
    mi_dense_matrix(
        &transfer_matrix(a),
        &scene_covariance(model, n)?,
        model.noise.power(p) / n as f64,
    )
}

/// LMMSE error of the circulant mask by the dense path, exposure `t`.
pub fn mse_dense(a: &[f64], model: &Model, t: f64) -> Result<f64, InfoError> {
    let p = check_mask(a)?;
    check_size(a.len())?;
    let n = a.len();
    mse_dense_matrix(
        &transfer_matrix(a),
        &scene_covariance(model, n)?,
        model.noise.power(p) / (n as f64 * t),
    )
}

/// LMMSE error (posterior trace) of a general transfer matrix `A` with prior covariance `Q` and
/// noise variance `sigma2`: `tr Q - tr(Q A^T (A Q A^T + sigma2 I)^{-1} A Q)`, by Cholesky
/// (relative error about `n eps cond`).
pub fn mse_dense_matrix(a: &DMatrix<f64>, q: &DMatrix<f64>, sigma2: f64) -> Result<f64, InfoError> {
    let aq = a * q;
    let s = &aq * a.transpose() + DMatrix::identity(a.nrows(), a.nrows()) * sigma2;
    let chol = nalgebra::Cholesky::new(s)
        .ok_or_else(|| InfoError::Accuracy("A Q A^T + sigma^2 I is not positive definite".into()))?;
    Ok(q.trace() - (aq.transpose() * chol.solve(&aq)).trace())
}

/// Modes an observation resolves above the noise: the eigenvalues of `A Q A^T / sigma^2` that
/// are at least `threshold` (at 1, each such mode carries at least one bit in the thesis'
/// convention). Dense symmetric eigen-decomposition, `O(m^3)` for `m` observations.
pub fn resolved_modes_dense(a: &DMatrix<f64>, q: &DMatrix<f64>, sigma2: f64, threshold: f64) -> usize {
    let g = a * q * a.transpose() / sigma2;
    nalgebra::SymmetricEigen::new(g)
        .eigenvalues
        .iter()
        .filter(|&&l| l >= threshold)
        .count()
}
