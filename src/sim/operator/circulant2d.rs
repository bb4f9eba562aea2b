//! A repeating 2D mask halfway: the 2D circulant (block circulant with circulant blocks,
//! thesis 3.17), products by 2D FFT.

use crate::fft;

pub(super) fn apply(rows: usize, cols: usize, mask: &[f64], x: &[f64], transpose: bool) -> Vec<f64> {
    let mut fm = fft::complex(mask);
    let mut fx = fft::complex(x);
    fft::forward_2d(&mut fm, rows, cols);
    fft::forward_2d(&mut fx, rows, cols);
    for (z, a) in fx.iter_mut().zip(&fm) {
        *z *= if transpose { *a } else { a.conj() };
    }
    fft::inverse_2d(&mut fx, rows, cols);
    let s = 1.0 / (rows * cols) as f64;
    fx.iter().map(|z| z.re * s).collect()
}

/// Cost of one product: three 2D FFTs of `rows x cols`.
pub(super) fn cost(rows: usize, cols: usize) -> super::Cost {
    super::Cost::fft(rows * cols, 3)
}

/// The adjoint of `M -> A(M) X` applied to `Y`: `G[k, l] = (1/(r c)) sum_ij Y[i, j] X[i + k, j + l]`.
pub(super) fn occluder_adjoint(rows: usize, cols: usize, x: &[f64], y: &[f64]) -> Vec<f64> {
    let mut fx = fft::complex(x);
    let mut fy = fft::complex(y);
    fft::forward_2d(&mut fx, rows, cols);
    fft::forward_2d(&mut fy, rows, cols);
    for (a, b) in fy.iter_mut().zip(&fx) {
        *a = a.conj() * b;
    }
    fft::inverse_2d(&mut fy, rows, cols);
    let s = 1.0 / (rows * cols) as f64;
    fy.iter().map(|z| z.re * s).collect()
}
