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
