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

/// A repeating 2D mask halfway (thesis 3.17): `Y = (1/(r c)) sum_kl M[k-i, l-j] X[k, l]`
/// (indices mod the shape), the 2D circulant with first "row" `M`. 2D FFT products.
#[derive(Debug, Clone, PartialEq)]
pub struct Circulant2D {
    /// Rows of the image.
    pub rows: usize,
    /// Columns of the image.
    pub cols: usize,
    /// Row-major mask, `rows x cols`.
    pub mask: Vec<f64>,
}

impl super::Representation for Circulant2D {
    fn rows(&self) -> usize {
        self.rows * self.cols
    }
    fn cols(&self) -> usize {
        self.rows * self.cols
    }
    fn kind(&self) -> &'static str {
        super::kind::CIRCULANT_2D
    }
    fn cost(&self) -> super::Cost {
        cost(self.rows, self.cols)
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(self.rows, self.cols, &self.mask, x, false)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        apply(self.rows, self.cols, &self.mask, y, true)
    }
    fn occluder_len(&self) -> Option<usize> {
        Some(self.mask.len())
    }
    fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        Some(apply(self.rows, self.cols, m, x, false))
    }
    fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        Some(occluder_adjoint(self.rows, self.cols, x, y))
    }
}
