//! `A = C(a)/n`, the circulant of a repeating 1D mask halfway (thesis 3.6): products by FFT.

use crate::fft;

/// `(1/n) C(a) x` or its transpose. `C(a) x` is the circular correlation
/// `sum_j a[j - i] x_j`, i.e. `IFFT(conj(FFT a) FFT x)`; the transpose uses `FFT a`.
pub(super) fn apply(row: &[f64], x: &[f64], transpose: bool) -> Vec<f64> {
    let n = row.len();
    let mut fa = fft::complex(row);
    let mut fx = fft::complex(x);
    fft::forward(&mut fa);
    fft::forward(&mut fx);
    for (z, a) in fx.iter_mut().zip(&fa) {
        *z *= if transpose { *a } else { a.conj() };
    }
    fft::inverse(&mut fx);
    fx.iter().map(|z| z.re / n as f64).collect()
}

/// Cost of one product: three FFTs of length `n` and a pointwise product.
pub(super) fn cost(n: usize) -> super::Cost {
    super::Cost::fft(n, 3)
}

/// `(A(a) x)` as a function of the mask `a` is the circular cross-correlation
/// `y_i = (1/n) sum_k a_k x[i + k]`; its adjoint maps `y` to `g_k = (1/n) sum_i y_i x[i + k]`.
pub(super) fn occluder_adjoint(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut fx = fft::complex(x);
    let mut fy = fft::complex(y);
    fft::forward(&mut fx);
    fft::forward(&mut fy);
    for (a, b) in fy.iter_mut().zip(&fx) {
        *a = a.conj() * b;
    }
    fft::inverse(&mut fy);
    fy.iter().map(|z| z.re / n as f64).collect()
}

/// `A = C(a)/n`, `C_ij = a[(j - i) mod n]`: a repeating mask halfway, paraxial (thesis 3.6). FFT
/// products; the occluder products are the same circulant with the roles of mask and scene
/// exchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct Circulant {
    /// First row `a`.
    pub row: Vec<f64>,
}

impl super::Representation for Circulant {
    fn rows(&self) -> usize {
        self.row.len()
    }
    fn cols(&self) -> usize {
        self.row.len()
    }
    fn kind(&self) -> &'static str {
        super::kind::CIRCULANT
    }
    fn cost(&self) -> super::Cost {
        cost(self.row.len())
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(&self.row, x, false)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        apply(&self.row, y, true)
    }
    fn occluder_len(&self) -> Option<usize> {
        Some(self.row.len())
    }
    fn apply_occluder(&self, m: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        Some(apply(m, x, false))
    }
    fn occluder_adjoint(&self, x: &[f64], y: &[f64]) -> Option<Vec<f64>> {
        Some(occluder_adjoint(x, y))
    }
    fn closed_form_dense(&self) -> Option<nalgebra::DMatrix<f64>> {
        let n = self.row.len();
        Some(nalgebra::DMatrix::from_fn(n, n, |i, j| {
            self.row[(j + n - i) % n] / n as f64
        }))
    }
}
