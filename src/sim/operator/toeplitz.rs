//! Rectangular Toeplitz `A_ij = scale c[j - i + rows - 1]`: a non-repeating 1D mask, or the
//! stretched operator off halfway (thesis 3.11). Products by one zero-padded FFT convolution.

use rustfft::num_complex::Complex64;

use crate::fft;

/// `y_i = scale * sum_j c[j - i + rows - 1] x_j` by one zero-padded FFT convolution:
/// `y_i = (c * reverse(x))[rows + cols - 2 - i]`.
pub(super) fn apply(rows: usize, cols: usize, c: &[f64], scale: f64, x: &[f64]) -> Vec<f64> {
    let len = (c.len() + cols - 1).next_power_of_two();
    let mut fc = vec![Complex64::new(0.0, 0.0); len];
    let mut fx = vec![Complex64::new(0.0, 0.0); len];
    for (k, &v) in c.iter().enumerate() {
        fc[k].re = v;
    }
    for (j, &v) in x.iter().enumerate() {
        fx[cols - 1 - j].re = v;
    }
    fft::forward(&mut fc);
    fft::forward(&mut fx);
    for (a, b) in fx.iter_mut().zip(&fc) {
        *a *= b;
    }
    fft::inverse(&mut fx);
    (0..rows).map(|i| scale * fx[rows + cols - 2 - i].re).collect()
}

/// Cost of one product: three FFTs of the padded length.
pub(super) fn cost(rows: usize, cols: usize) -> super::Cost {
    super::Cost::fft((rows + 2 * cols - 2).next_power_of_two(), 3)
}

/// The adjoint of `c -> A(c) x` applied to `y`: `g_k = scale sum_i y_i x[k - rows + 1 + i]`
/// over the `i` with `0 <= k - rows + 1 + i < cols`, for `k` in `0..rows + cols - 1`.
pub(super) fn occluder_adjoint(rows: usize, cols: usize, scale: f64, x: &[f64], y: &[f64]) -> Vec<f64> {
    // g = scale * (linear cross-correlation of x with y), by one padded FFT.
    let len = (rows + cols - 1).next_power_of_two() * 2;
    let mut fx = vec![Complex64::new(0.0, 0.0); len];
    let mut fy = vec![Complex64::new(0.0, 0.0); len];
    for (j, &v) in x.iter().enumerate() {
        fx[j].re = v;
    }
    // y reversed and placed so that index k of the result is g_k.
    for (i, &v) in y.iter().enumerate() {
        fy[rows - 1 - i].re = v;
    }
    fft::forward(&mut fx);
    fft::forward(&mut fy);
    for (a, b) in fx.iter_mut().zip(&fy) {
        *a *= b;
    }
    fft::inverse(&mut fx);
    (0..rows + cols - 1).map(|k| scale * fx[k].re).collect()
}

/// Rectangular Toeplitz `A_ij = scale * c[j - i + rows - 1]`, `c` of length `rows + cols - 1`: a
/// non-repeating mask (thesis 3.5), and off halfway the stretched operator of 3.11. Products by
/// the FFT of the linear correlation; `A^T` is Toeplitz with the diagonals reversed.
#[derive(Debug, Clone, PartialEq)]
pub struct Toeplitz {
    /// Observation pixels.
    pub rows: usize,
    /// Scene pixels.
    pub cols: usize,
    /// Diagonal values.
    pub c: Vec<f64>,
    /// Overall factor (`1/n_s`).
    pub scale: f64,
}

impl super::Representation for Toeplitz {
    fn rows(&self) -> usize {
        self.rows
    }
    fn cols(&self) -> usize {
        self.cols
    }
    fn kind(&self) -> &'static str {
        super::kind::TOEPLITZ
    }
    fn cost(&self) -> super::Cost {
        cost(self.rows, self.cols)
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(self.rows, self.cols, &self.c, self.scale, x)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        let rc: Vec<f64> = self.c.iter().rev().copied().collect();
        apply(self.cols, self.rows, &rc, self.scale, y)
    }
    fn occluder_len(&self) -> Option<usize> {
        Some(self.c.len())
    }
    fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        Some(apply(self.rows, self.cols, m, self.scale, x))
    }
    fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        Some(occluder_adjoint(self.rows, self.cols, self.scale, x, y))
    }
    fn closed_form_dense(&self) -> Option<nalgebra::DMatrix<f64>> {
        Some(nalgebra::DMatrix::from_fn(self.rows, self.cols, |i, j| {
            self.scale * self.c[j + self.rows - 1 - i]
        }))
    }
}
