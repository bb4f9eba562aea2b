//! The edge camera (thesis 4.1.2): a non-repeating half-plane occluder.

use crate::info::dense::{mi_dense_matrix, mse_dense_matrix, scene_covariance};
use crate::info::model::Model;
use crate::info::InfoError;
use nalgebra::DMatrix;

/// Largest `n` evaluated on the dense path (an `n x n` Cholesky; 4096 takes a few seconds).
pub const MAX_EDGE_N: usize = 4096;

/// The edge camera's transfer matrix: integration of the scene, `A_ij = 1/n` for `j <= i`
/// (each observation pixel sees the scene on one side of the edge; `p = 1/2` on average).
pub fn edge_matrix(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| if j <= i { 1.0 / n as f64 } else { 0.0 })
}

fn check(n: usize) -> Result<(), InfoError> {
    if !(2..=MAX_EDGE_N).contains(&n) {
        return Err(InfoError::Size(format!(
            "the edge camera is evaluated densely for 2 <= n <= {MAX_EDGE_N}; got n = {n}"
        )));
    }
    Ok(())
}

/// Thesis-convention MI (bits) of the edge camera, `log2 det(I + A Q A^T / sigma^2)` with
/// `sigma^2 = (W + J/2)/n`. Dense Cholesky: relative error about `n eps cond`.
pub fn edge_mi(n: usize, model: &Model) -> Result<f64, InfoError> {
    check(n)?;
    let q = scene_covariance(model, n)?;
    mi_dense_matrix(&edge_matrix(n), &q, model.noise.power(0.5) / n as f64)
}

/// LMMSE error of the edge camera with exposure `t`:
/// `tr Q - tr(Q A^T (A Q A^T + sigma^2/t I)^{-1} A Q)`.
pub fn edge_mse(n: usize, model: &Model, t: f64) -> Result<f64, InfoError> {
    check(n)?;
    let sigma2 = model.noise.power(0.5) / (n as f64 * t);
    Ok(mse_dense_matrix(&edge_matrix(n), &scene_covariance(model, n)?, sigma2)?.max(0.0))
}
